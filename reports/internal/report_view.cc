#include "reports/internal/report_view.h"

#include <limits>
#include <stdexcept>
#include <utility>

namespace ccert::reports::internal {

std::optional<Json> ParseJson(std::string_view text) {
  Json j = Json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

Json ParseReport(std::string_view report_json) {
  std::optional<Json> parsed = ParseJson(report_json);
  if (!parsed) throw std::invalid_argument("report.json: not valid JSON");
  Json& j = *parsed;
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

const Json* Find(const Json* j, std::string_view key) {
  return j == nullptr ? nullptr : Find(*j, key);
}

const Json* FindObject(const Json& j, std::string_view key) {
  const Json* v = Find(j, key);
  return v != nullptr && v->is_object() ? v : nullptr;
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

std::optional<std::string> TextOf(const Json& value) {
  if (value.is_null()) return std::nullopt;
  if (value.is_string()) return value.get<std::string>();
  return nlohmann::json(value).dump();  // nlohmann::json sorts object keys
}

std::optional<std::string> Text(const Json& j, std::string_view key) {
  const Json* v = Find(j, key);
  return v == nullptr ? std::nullopt : TextOf(*v);
}

std::vector<std::string> Texts(const Json& j, std::string_view key) {
  std::vector<std::string> out;
  for (const Json& item : Array(j, key))
    if (std::optional<std::string> t = TextOf(item)) out.push_back(*t);
  return out;
}

std::optional<bool> Bool(const Json& j, std::string_view key) {
  const Json* v = Find(j, key);
  if (v == nullptr || !v->is_boolean()) return std::nullopt;
  return v->get<bool>();
}

std::vector<double> NumbersOrNaN(const Json& j, std::string_view key) {
  std::vector<double> out;
  for (const Json& item : Array(j, key))
    out.push_back(NumberOf(item).value_or(std::numeric_limits<double>::quiet_NaN()));
  return out;
}

VerdictGroup GroupOf(std::string_view verdict) {
  static constexpr std::pair<std::string_view, VerdictGroup> kGroups[] = {
      {"certified", VerdictGroup::kCertified},  {"certified_with_asb", VerdictGroup::kCertified},
      {"incompatible", VerdictGroup::kFinding}, {"asb_required", VerdictGroup::kFinding},
      {"invalid", VerdictGroup::kFinding},      {"inconclusive", VerdictGroup::kInconclusive},
  };
  for (const auto& [name, group] : kGroups)
    if (name == verdict) return group;
  return VerdictGroup::kUnknown;
}

std::vector<CrossingBound> CrossingBounds(const Json& crossing) {
  std::vector<CrossingBound> out;
  for (const char* side : {"lower", "upper"}) {
    std::string constraint = String(crossing, std::string(side) + "_bound_constraint");
    if (constraint.empty()) continue;
    out.push_back(
        {side, std::move(constraint), String(crossing, std::string(side) + "_bound_where")});
  }
  return out;
}

const Json& Array(const Json& j, std::string_view key) {
  static const Json kEmpty = Json::array();
  const Json* v = Find(j, key);
  return v != nullptr && v->is_array() ? *v : kEmpty;
}

bool IsCoupled(const Json& analysis) { return String(analysis, "kind") == "coupled_compatibility"; }

std::vector<SubsetMember> ConflictingSubset(const Json& witness) {
  std::vector<SubsetMember> out;
  for (const Json& m : Array(witness, "conflicting_subset")) {
    std::string constraint = String(m, "constraint");
    if (constraint.empty()) continue;
    out.push_back({std::move(constraint), String(m, "where"), String(m, "farkas_multiplier")});
  }
  return out;
}

std::vector<std::string> CoupledJoints(const Json& witness) {
  const Json* state = FindObject(witness, "initial_state");
  if (state == nullptr) {
    const Json& states = Array(witness, "states");
    if (!states.empty() && states.front().is_object()) state = &states.front();
  }
  std::vector<std::string> out;
  if (state == nullptr) return out;
  constexpr std::string_view kPrefix = "q_", kSuffix = "_rad";
  for (const auto& item : state->items()) {
    const std::string& key = item.key();
    if (key.size() > kPrefix.size() + kSuffix.size() && key.rfind(kPrefix, 0) == 0 &&
        key.compare(key.size() - kSuffix.size(), kSuffix.size(), kSuffix) == 0)
      out.push_back(key.substr(kPrefix.size(), key.size() - kPrefix.size() - kSuffix.size()));
  }
  return out;
}

std::string JointPositionKey(std::string_view joint) { return "q_" + std::string(joint) + "_rad"; }
std::string JointVelocityKey(std::string_view joint) {
  return "qd_" + std::string(joint) + "_rad_per_s";
}
std::string JointAccelerationKey(std::string_view joint) {
  return "qdd_" + std::string(joint) + "_rad_per_s2";
}
std::string JointControlsKey(std::string_view joint) {
  return "controls_" + std::string(joint) + "_rad_per_s";
}

size_t CoupledSteps(const Json& witness) {
  const std::vector<std::string> joints = CoupledJoints(witness);
  if (!joints.empty()) {
    const Json* controls = Find(witness, JointControlsKey(joints.front()));
    if (controls != nullptr && controls->is_array()) return controls->size();
  }
  const size_t states = Array(witness, "states").size();
  return states == 0 ? 0 : states - 1;
}

Location ParseWhere(const std::string& where) {
  Location at;
  std::string rest = where;
  int numbers[2] = {0, 0};
  int count = 0;
  while (count < 2) {
    const size_t colon = rest.rfind(':');
    if (colon == std::string::npos || colon + 1 == rest.size()) break;
    const std::string tail = rest.substr(colon + 1);
    if (tail.find_first_not_of("0123456789") != std::string::npos || tail.size() > 9) break;
    numbers[count++] = std::stoi(tail);
    rest.resize(colon);
  }
  at.file = rest;
  if (count == 1) at.line = numbers[0];
  if (count == 2) {
    at.line = numbers[1];
    at.column = numbers[0];
  }
  return at;
}

Location LocationOf(const Json& analysis, const std::string& case_file) {
  if (const Json* w = Find(analysis, "witness"); w != nullptr && w->is_object()) {
    if (IsCoupled(analysis)) {
      for (const SubsetMember& m : ConflictingSubset(*w))
        if (!m.where.empty()) return ParseWhere(m.where);
    } else if (const Json* c = Find(*w, "crossing")) {
      for (const CrossingBound& b : CrossingBounds(*c))
        if (!b.where.empty()) return ParseWhere(b.where);
    }
  }
  if (const std::string where = String(analysis, "where"); !where.empty()) {
    Location at = ParseWhere(where);
    if (at.line > 0) return at;
  }
  return {case_file, 0, 0};
}

}  // namespace ccert::reports::internal
