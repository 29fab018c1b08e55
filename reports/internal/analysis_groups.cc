#include "reports/internal/analysis_groups.h"

#include <string>
#include <utility>
#include <vector>

#include "analyzer/result_groups.h"

namespace ccert::reports::internal {
namespace {

// `j` with the subject taken out of every string and key; numbers stay as they are (a joint
// named "1" must not make the number 1 equal to another joint's 2).
Json WithoutSubject(const Json& j, const std::string& subject) {
  if (j.is_string()) return analyzer::WithoutSubject(j.get<std::string>(), subject);
  if (j.is_array()) {
    Json out = Json::array();
    for (const Json& e : j) out.push_back(WithoutSubject(e, subject));
    return out;
  }
  if (j.is_object()) {
    Json out = Json::object();
    for (const auto& [key, value] : j.items())
      out[analyzer::WithoutSubject(key, subject)] = WithoutSubject(value, subject);
    return out;
  }
  return j;
}

// The grouping key of one analysis: the shared result key, then everything else the pages
// show, with the subject taken out; empty (never grouped) without a subject.
std::string PageKey(const Json& a) {
  if (!a.is_object()) return "";
  const std::string subject = analyzer::SubjectOf(String(a, "name"));
  const std::vector<std::string> warnings = Strings(a, "warnings");
  const std::vector<std::string> recommendations = Strings(a, "recommendations");
  const std::string kind = String(a, "kind"), verdict = String(a, "verdict"),
                    evidence = String(a, "evidence"), reason = String(a, "reason");
  const std::string key =
      analyzer::ResultKey({kind, verdict, evidence, reason, &warnings, &recommendations, subject});
  if (key.empty()) return "";
  Json shown = a;
  shown.erase("name");
  shown.erase("wall_time_s");  // how long it took is not a result
  return key + "|" + WithoutSubject(shown, subject).dump();
}

}  // namespace

std::vector<AnalysisGroup> GroupAnalyses(const Json& analyses) {
  std::vector<std::string> keys;
  if (analyses.is_array())
    for (const Json& a : analyses) keys.push_back(PageKey(a));
  std::vector<AnalysisGroup> groups;
  for (const analyzer::ResultGroup& g : analyzer::GroupConsecutive(keys)) {
    AnalysisGroup group{g.first, g.end, "", ""};
    std::vector<std::string> names;
    for (size_t k = g.first; k < g.end; ++k) names.push_back(String(analyses[k], "name"));
    const Json& first = analyses[g.first];
    group.label = analyzer::GroupLabel(names, Find(first, "joint") != nullptr);
    group.subject = analyzer::SubjectOf(names.front());
    groups.push_back(std::move(group));
  }
  return groups;
}

std::string SameResultNote(const AnalysisGroup& group) {
  if (group.size() < 2) return "";
  return "the same result for each; details for " + group.subject;
}

}  // namespace ccert::reports::internal
