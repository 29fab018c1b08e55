// The branch-and-bound search of one k-induction obligation (joint_induction.h): takes boxes
// from the box store, settles them by leaf analysis, probes the failing ones for a
// counterexample, and cuts them by a case split or the bisection choice. Replays no tree
// (replay_check.h). Private to reachability/.
#pragma once

#include "reachability/internal/path_evaluator.h"
#include "reachability/joint_induction.h"
#include "reachability/joint_system.h"

namespace ccert::reachability::internal {

// Searches the obligation of `engine` from `root` (m steps). True when every box was proved
// or pruned (the caller then marks `out` proved); false when the search stopped with
// out->status set (counterexample, tight, undecided, budget).
bool SearchObligation(const JointSystem& system, Engine* engine, const Box& root, int m,
                      const InductionOptions& options, BnbOutcome* out);

}  // namespace ccert::reachability::internal
