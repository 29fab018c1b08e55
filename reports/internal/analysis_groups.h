// The analyses of report.json that report.md and report.html show once: consecutive analyses
// with the same result by the rule of analyzer/result_groups.h (the one the terminal summary
// uses), and, because these pages also show metrics, witnesses, limits and config lines,
// only when every field of the analyses but its name and wall time is equal once the
// subject's name is taken out, so nothing shown for the first is wrong for the others.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "reports/internal/report_view.h"

namespace ccert::reports::internal {

/// Consecutive analyses [first, end) of report.json's "analyses" shown as one.
struct AnalysisGroup {
  size_t first = 0, end = 0;
  /// "joint_compatibility(j1 … j6: 6 joints)", "joint_compatibility(j1, j2)", or the name of
  /// a lone analysis (analyzer::GroupLabel).
  std::string label;
  std::string subject;  // the first analysis' subject ("j1"), whose details are shown
  size_t size() const { return end - first; }
};

/// The groups of `analyses` (report.json's array), in order; every index is in exactly one.
/// An element that is not an object, or whose name has no subject, is a group of its own.
std::vector<AnalysisGroup> GroupAnalyses(const Json& analyses);

/// "the same result for each; details for j1" for a group of several, else "".
std::string SameResultNote(const AnalysisGroup& group);

}  // namespace ccert::reports::internal
