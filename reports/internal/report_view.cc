#include "reports/internal/report_view.h"

#include <limits>
#include <stdexcept>

namespace ccert::reports::internal {

Json ParseReport(std::string_view report_json) {
  Json j = Json::parse(report_json.begin(), report_json.end(), nullptr,
                       /*allow_exceptions=*/false);
  if (j.is_discarded()) throw std::invalid_argument("report.json: not valid JSON");
  const Json* version = Find(j, "ccert_report");
  if (version == nullptr || !version->is_number_integer() || *version != 1)
    throw std::invalid_argument("report.json: not a ccert report (\"ccert_report\": 1 expected)");
  return j;
}

const Json* Find(const Json& j, std::string_view key) {
  if (!j.is_object()) return nullptr;
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

std::string String(const Json& j, std::string_view key, std::string_view fallback) {
  const Json* v = Find(j, key);
  return v != nullptr && v->is_string() ? v->get<std::string>() : std::string(fallback);
}

std::optional<double> NumberOf(const Json& value) {
  if (value.is_number()) return value.get<double>();
  if (value.is_string()) {
    const std::string& s = value.get_ref<const std::string&>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  }
  return std::nullopt;
}

std::optional<double> Number(const Json& j, std::string_view key) {
  const Json* v = Find(j, key);
  return v == nullptr ? std::nullopt : NumberOf(*v);
}

std::vector<std::string> Strings(const Json& j, std::string_view key) {
  std::vector<std::string> out;
  for (const Json& s : Array(j, key))
    if (s.is_string()) out.push_back(s.get<std::string>());
  return out;
}

const Json& Array(const Json& j, std::string_view key) {
  static const Json kEmpty = Json::array();
  const Json* v = Find(j, key);
  return v != nullptr && v->is_array() ? *v : kEmpty;
}

}  // namespace ccert::reports::internal
