#include "analyzer/analysis.h"

#include <map>
#include <set>

#include "model/diagnostics.h"

namespace ccert::analyzer {

std::string AnalysisContext::BudgetExhausted() const {
  return std::string(kTimeBudgetExhausted) + " (" + model::FormatShortest(options.time_budget_s) +
         " s)";
}

bool AnalysisOptions::IsValid(std::string* error) const {
  if (!(time_budget_s > 0.0)) {
    *error = "time_budget_s must be > 0, got " + model::FormatShortest(time_budget_s);
    return false;
  }
  if (max_k < 1 || max_k > kMaxK) {
    *error =
        "max_k must be between 1 and " + std::to_string(kMaxK) + ", got " + std::to_string(max_k);
    return false;
  }
  if (max_boxes < 1) {
    *error = "max_boxes must be >= 1, got " + std::to_string(max_boxes);
    return false;
  }
  if (bmc_depth < 0) {
    *error = "bmc_depth must be >= 0 (0: from the problem), got " + std::to_string(bmc_depth);
    return false;
  }
  return true;
}

Coverage CoverageOf(const constraints::Case& loaded) {
  std::set<int> claimed;
  std::map<int, std::string> declined;  // the first reason given for each row
  for (const auto& analysis : AllAnalyses()) {
    const RowClaims claims = analysis->Claim(loaded);
    claimed.insert(claims.rows.begin(), claims.rows.end());
    for (const auto& [row, reason] : claims.declined) declined.emplace(row, reason);
  }
  Coverage coverage;
  const auto& rows = loaded.constraints.rows();
  for (size_t r = 0; r < rows.size(); ++r) {
    if (claimed.count(static_cast<int>(r)) != 0) continue;
    const auto it = declined.find(static_cast<int>(r));
    coverage.not_analysed.push_back(rows[r].label + ": " +
                                    (it != declined.end() ? it->second : "no analysis covers it"));
  }
  return coverage;
}

}  // namespace ccert::analyzer
