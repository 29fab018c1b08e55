// The replay check of a proof tree (CheckProofTree, joint_induction.h): follows the tree from
// a root box it is given, checks every split and case split, and re-analyses every leaf from
// scratch. Trusts nothing the search computed and searches nothing. Private to reachability/.
#pragma once

#include <string>
#include <vector>

#include "reachability/internal/path_evaluator.h"
#include "reachability/joint_induction.h"
#include "reachability/joint_system.h"

namespace ccert::reachability::internal {

// Replays `tree` over the obligation of `engine` from `root` (m steps). True when every leaf
// was re-proved or re-pruned and the tree consumed exactly (the caller then marks `out`
// proved); otherwise false with out->status kUndecided and `*error` naming the node, or
// kBudget at the deadline.
bool ReplayProofTree(const JointSystem& system, Engine* engine, const Box& root, int m,
                     const InductionOptions& options, const std::vector<ProofNode>& tree,
                     BnbOutcome* out, std::string* error);

}  // namespace ccert::reachability::internal
