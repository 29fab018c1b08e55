// Reading report.json for the renderers that derive from it (Markdown, JUnit, CSV): parsing,
// and accessors that tolerate absent or mistyped fields, so a renderer never depends on a
// field that a newer or older report may lack. Private to reports/ (uses nlohmann-json).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "reports/internal/number_text.h"  // Short, Exact: how the renderers print numbers

namespace ccert::reports::internal {

using Json = nlohmann::ordered_json;

/// Parses report.json text. Throws std::invalid_argument when it is not JSON or not an object
/// with "ccert_report": 1.
Json ParseReport(std::string_view report_json);

/// The member `key` of `j`, or nullptr when `j` is not an object or has no such member.
const Json* Find(const Json& j, std::string_view key);

/// The string member `key`, or `fallback` when absent or not a string.
std::string String(const Json& j, std::string_view key, std::string_view fallback = "");

/// A number as report.json writes it: a JSON number, or "inf", "-inf", "nan" for non-finite
/// values. nullopt for anything else (absent, null, another type).
std::optional<double> NumberOf(const Json& value);
/// NumberOf the member `key`; nullopt when absent.
std::optional<double> Number(const Json& j, std::string_view key);

/// The strings of the array member `key` (other elements are skipped).
std::vector<std::string> Strings(const Json& j, std::string_view key);

/// The array member `key`, or an empty array.
const Json& Array(const Json& j, std::string_view key);

}  // namespace ccert::reports::internal
