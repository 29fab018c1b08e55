// Reading report.json for the renderers that derive from it (Markdown, HTML, JUnit, CSV):
// parsing, the verdict groups, and accessors that tolerate absent or mistyped fields, so a
// renderer never depends on a field that a newer or older report may lack. Private to reports/
// (uses nlohmann-json).
#pragma once

#include <cstddef>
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

/// Parses any JSON text (for a renderer that shows whatever it can of a broken report);
/// nullopt when it is not JSON.
std::optional<Json> ParseJson(std::string_view text);

/// The member `key` of `j`, or nullptr when `j` is not an object or has no such member.
const Json* Find(const Json& j, std::string_view key);
/// Find in `*j`; nullptr also when `j` is nullptr, so look-ups chain.
const Json* Find(const Json* j, std::string_view key);
/// The member `key` when it is an object, else nullptr.
const Json* FindObject(const Json& j, std::string_view key);

/// The string member `key`, or `fallback` when absent or not a string.
std::string String(const Json& j, std::string_view key, std::string_view fallback = "");

/// A number as report.json writes it: a JSON number, or "inf", "-inf", "nan" for non-finite
/// values. nullopt for anything else (absent, null, another type).
std::optional<double> NumberOf(const Json& value);
/// NumberOf the member `key`; nullopt when absent.
std::optional<double> Number(const Json& j, std::string_view key);

/// The strings of the array member `key` (other elements are skipped).
std::vector<std::string> Strings(const Json& j, std::string_view key);

/// A value shown as text: a string as it is, another value as JSON text (objects with their
/// keys sorted); nullopt for null.
std::optional<std::string> TextOf(const Json& value);
/// TextOf the member `key`; nullopt when absent.
std::optional<std::string> Text(const Json& j, std::string_view key);
/// TextOf every non-null element of the array member `key` (unlike Strings, a number shows).
std::vector<std::string> Texts(const Json& j, std::string_view key);

/// The boolean member `key`; nullopt when absent or not a boolean.
std::optional<bool> Bool(const Json& j, std::string_view key);

/// NumberOf every element of the array member `key`, NaN where an element is no number.
std::vector<double> NumbersOrNaN(const Json& j, std::string_view key);

/// The verdicts of DESIGN.md §6 by what they tell a reader; kUnknown for any other text.
enum class VerdictGroup {
  kCertified,     // certified, certified_with_asb: exit 0 (within what was checked)
  kFinding,       // incompatible, asb_required, invalid: a finding, exit 1
  kInconclusive,  // inconclusive: not proved, exit 3
  kUnknown,       // not a verdict of this format version
};
VerdictGroup GroupOf(std::string_view verdict);

/// One of the two rows that cross at a witness's final state.
struct CrossingBound {
  std::string side;        // "lower" or "upper": the bound on u it sets
  std::string constraint;  // its label, e.g. "F_P(joint1, upper)"
  std::string where;       // "FILE:LINE" in the case file; empty when not given
};
/// The rows of witness.crossing `crossing`, lower bound first; a side whose label is absent or
/// empty is left out.
std::vector<CrossingBound> CrossingBounds(const Json& crossing);

/// The array member `key`, or an empty array.
const Json& Array(const Json& j, std::string_view key);

/// An analysis of kind "coupled_compatibility" (rows over several joints or the geometry):
/// its witness names a (link, obstacle) "pair", its states hold every joint's q, q̇, q̈ under
/// per-joint keys, and its conflict is a subset of rows with Farkas multipliers.
bool IsCoupled(const Json& analysis);

/// One row of a coupled witness's conflicting_subset.
struct SubsetMember {
  std::string constraint;  // its label, e.g. "F_O(body3, block)"
  std::string where;       // "FILE:LINE" in the case file; empty when not given
  std::string multiplier;  // the exact Farkas multiplier "p/q"; empty when not given
};
/// The members of witness.conflicting_subset; an entry without a constraint label is left out.
std::vector<SubsetMember> ConflictingSubset(const Json& witness);

/// The joints of a coupled witness, in the order of its initial_state keys "q_<joint>_rad"
/// (falling back to the first state's).
std::vector<std::string> CoupledJoints(const Json& witness);
/// The per-joint keys of a coupled witness: "q_<joint>_rad", "qd_<joint>_rad_per_s",
/// "qdd_<joint>_rad_per_s2" in a state, "controls_<joint>_rad_per_s" for the controls.
std::string JointPositionKey(std::string_view joint);
std::string JointVelocityKey(std::string_view joint);
std::string JointAccelerationKey(std::string_view joint);
std::string JointControlsKey(std::string_view joint);
/// The number of controls of a coupled witness: the length of its first joint's controls
/// array, or one less than its states when it has none.
size_t CoupledSteps(const Json& witness);

/// A place in the case file: line and column 0 when unknown.
struct Location {
  std::string file;
  int line = 0, column = 0;
};
/// "FILE:LINE" or "FILE:LINE:COL" (the report's `where` fields); the file alone otherwise.
Location ParseWhere(const std::string& where);
/// Where an analysis is in the case file: for a finding, the first conflicting row with a
/// location (GitHub annotations, JUnit); else its own `where` (its first constraint); else
/// `case_file` without a line.
Location LocationOf(const Json& analysis, const std::string& case_file);

}  // namespace ccert::reports::internal
