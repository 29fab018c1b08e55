#include "reports/csv_traces.h"

#include <algorithm>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "reports/internal/report_view.h"

namespace ccert::reports {
namespace {

using internal::Array;
using internal::Exact;
using internal::Find;
using internal::Json;
using internal::Number;

std::string Cell(const std::optional<double>& v) { return v ? Exact(*v) : ""; }

// The columns of a witness trace, generically: the e-state (the keys of initial_state), then
// every control array "controls_<rest>" as the column "u_<rest>", then what the states list
// holds beside the e-state (e.g. the admissible interval).
struct Columns {
  std::vector<std::string> state, annotation;
  std::vector<std::pair<std::string, const Json*>> controls;  // column name, array
};

Columns ColumnsOf(const Json& witness) {
  Columns c;
  if (const Json* s0 = Find(witness, "initial_state"); s0 != nullptr && s0->is_object())
    for (const auto& item : s0->items()) c.state.push_back(item.key());
  for (const auto& item : witness.items())
    if (item.key().rfind("controls_", 0) == 0 && item.value().is_array())
      c.controls.emplace_back("u" + item.key().substr(8), &item.value());
  const Json& states = Array(witness, "states");
  if (!states.empty() && states[0].is_object())
    for (const auto& item : states[0].items())
      if (std::find(c.state.begin(), c.state.end(), item.key()) == c.state.end())
        c.annotation.push_back(item.key());
  return c;
}

// A pair's label "(body3, block)" as "body3_block": every run of bytes outside [A-Za-z0-9.-]
// becomes one '_', none at either end.
std::string PairStem(std::string_view pair) {
  std::string stem;
  bool gap = false;
  for (char c : pair) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '-';
    if (!keep) {
      gap = true;
      continue;
    }
    if (gap && !stem.empty()) stem += '_';
    gap = false;
    stem += c;
  }
  return stem;
}

std::string Trace(const Json& analysis, const Json& witness) {
  std::optional<double> dt;
  if (const Json* joint = Find(analysis, "joint")) dt = Number(*joint, "dt_s");
  const Json& states = Array(witness, "states");
  const Columns columns = ColumnsOf(witness);
  std::string out = "step,t_s";
  for (const std::string& key : columns.state) out += "," + key;
  for (const auto& control : columns.controls) out += "," + control.first;
  for (const std::string& key : columns.annotation) out += "," + key;
  out += '\n';
  for (size_t k = 0; k < states.size(); ++k) {
    const Json& s = states[k];
    out += std::to_string(k);
    out += ',' + Cell(dt ? std::optional(static_cast<double>(k) * *dt) : std::nullopt);
    for (const std::string& key : columns.state) out += ',' + Cell(Number(s, key));
    for (const auto& control : columns.controls) {
      const Json& values = *control.second;
      out += ',' + Cell(k < values.size() ? internal::NumberOf(values[k]) : std::nullopt);
    }
    for (const std::string& key : columns.annotation) out += ',' + Cell(Number(s, key));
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
  // The run that wrote the trace, as a comment line (pandas: read_csv(f, comment='#')).
  std::string stamp;
  if (const std::string run = internal::String(report, "run_id"); !run.empty())
    stamp = "# ccert " + internal::String(report, "ccert_version") + ", run " + run + ", started " +
            internal::String(report, "run_started_utc") + ", case " +
            internal::String(report, "case_hash") + "\n";
  const Json& analyses = Array(report, "analyses");
  for (size_t index = 0; index < analyses.size(); ++index) {
    const Json& a = analyses[index];
    const Json* w = Find(a, "witness");
    if (w == nullptr || !w->is_object()) continue;
    std::string text = stamp + Trace(a, *w);
    const auto same = std::find_if(traces.begin(), traces.end(),
                                   [&](const CsvTrace& t) { return t.text == text; });
    if (same != traces.end()) {
      same->analyses.push_back(index);
      continue;
    }
    std::string joint = internal::String(*w, "joint");
    if (const Json* j = Find(a, "joint"); joint.empty() && j != nullptr)
      joint = internal::String(*j, "name");
    if (joint.empty()) joint = PairStem(internal::String(*w, "pair"));
    const std::string base = WitnessCsvFileName(joint);
    std::string name = base;
    for (int n = 2; taken.count(name) != 0; ++n)
      name = base.substr(0, base.size() - 4) + "_" + std::to_string(n) + ".csv";
    taken.insert(name);
    traces.push_back({name, std::move(text), {index}});
  }
  return traces;
}

}  // namespace ccert::reports
