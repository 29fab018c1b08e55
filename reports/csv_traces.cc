#include "reports/csv_traces.h"

#include <optional>
#include <set>
#include <string>

#include "reports/internal/report_view.h"

namespace ccert::reports {
namespace {

using internal::Array;
using internal::Exact;
using internal::Find;
using internal::Json;
using internal::Number;

std::string Cell(const std::optional<double>& v) { return v ? Exact(*v) : ""; }

std::string Trace(const Json& analysis, const Json& witness) {
  std::optional<double> dt;
  if (const Json* joint = Find(analysis, "joint")) dt = Number(*joint, "dt_s");
  const Json& states = Array(witness, "states");
  const Json& controls = Array(witness, "controls_rad_per_s");
  std::string out =
      "step,t_s,q_rad,qd_rad_per_s,qdd_rad_per_s2,u_rad_per_s,admissible_lower_rad_per_s,"
      "admissible_upper_rad_per_s\n";
  for (size_t k = 0; k < states.size(); ++k) {
    const Json& s = states[k];
    out += std::to_string(k);
    out += ',' + Cell(dt ? std::optional(static_cast<double>(k) * *dt) : std::nullopt);
    out += ',' + Cell(Number(s, "q_rad"));
    out += ',' + Cell(Number(s, "qd_rad_per_s"));
    out += ',' + Cell(Number(s, "qdd_rad_per_s2"));
    out += ',' + Cell(k < controls.size() ? internal::NumberOf(controls[k]) : std::nullopt);
    out += ',' + Cell(Number(s, "admissible_lower_rad_per_s"));
    out += ',' + Cell(Number(s, "admissible_upper_rad_per_s"));
    out += '\n';
  }
  return out;
}

}  // namespace

std::string WitnessCsvFileName(std::string_view joint) {
  std::string name = "witness_";
  for (char c : joint) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '-';
    name += keep ? c : '_';
  }
  return name + ".csv";
}

std::vector<CsvTrace> RenderWitnessCsvs(std::string_view report_json) {
  const Json report = internal::ParseReport(report_json);
  std::vector<CsvTrace> traces;
  std::set<std::string> taken;
  for (const Json& a : Array(report, "analyses")) {
    const Json* w = Find(a, "witness");
    if (w == nullptr || !w->is_object()) continue;
    std::string joint = internal::String(*w, "joint");
    if (const Json* j = Find(a, "joint"); joint.empty() && j != nullptr)
      joint = internal::String(*j, "name");
    const std::string base = WitnessCsvFileName(joint);
    std::string name = base;
    for (int n = 2; taken.count(name) != 0; ++n)
      name = base.substr(0, base.size() - 4) + "_" + std::to_string(n) + ".csv";
    taken.insert(name);
    traces.push_back({name, Trace(a, *w)});
  }
  return traces;
}

}  // namespace ccert::reports
