// The NLopt margin search over the joint-limit box: it finds an instant-safe state with an
// exactly empty admissible set for the planar arm toward its wall (case 11: the obstacle row
// against the acceleration limits), and none where u = 0 is always admissible (case 12).
#include "reachability/coupled_optimise.h"

#include <gtest/gtest.h>

#include <string>

#include "constraints/case_file.h"
#include "tests/reachability/bundled_case.h"

namespace ccert::reachability {
namespace {

using testing::LoadBundledCase;

TEST(MarginSearch, FindsAnEmptySetNearTheWall) {
  const constraints::Case c = LoadBundledCase("11_planar_wall_conflict.yaml");
  auto e = constraints::RobotEvaluator::Create(c);
  ASSERT_TRUE(e.ok());
  const MarginSearchResult r = SearchMinimumMargin(&*e.value, MarginSearchOptions{});
  EXPECT_LT(r.min_margin, 0.0);
  ASSERT_TRUE(r.candidate.has_value());
  EXPECT_TRUE(r.candidate->empty);
  bool obstacle = false;
  for (int row : r.candidate->conflicting_rows)
    obstacle = obstacle || c.constraints.rows()[static_cast<size_t>(row)].builtin == "F_O";
  EXPECT_TRUE(obstacle);
  // The candidate is instant-safe: every distance non-negative.
  ASSERT_TRUE(e.value->Evaluate(r.best));
  for (int p = 0; p < e.value->num_pairs(); ++p) EXPECT_GE(e.value->distance(p), 0.0);
}

TEST(MarginSearch, FindsNoEmptySetWhereEveryJointStopsInOneStep) {
  const constraints::Case c = LoadBundledCase("12_planar_wall_slow.yaml");
  auto e = constraints::RobotEvaluator::Create(c);
  ASSERT_TRUE(e.ok());
  MarginSearchOptions options;
  options.global_evaluations = 5000;
  options.local_evaluations = 1000;
  const MarginSearchResult r = SearchMinimumMargin(&*e.value, options);
  EXPECT_GT(r.min_margin, 0.0);
  EXPECT_FALSE(r.candidate.has_value());
  EXPECT_GT(r.evaluations, 1000);
}

}  // namespace
}  // namespace ccert::reachability
