// The decoupled joint-compatibility analysis (DESIGN.md §3.2) behind the Analysis seam: per
// joint, a witness search (reachability/joint_bmc.h) and k-induction
// (reachability/joint_induction.h), turned into an AnalysisReport with its evidence, metrics
// and recommendations; for F_P found incompatible, its reformulations (analyzer/
// reformulation.h) are re-analysed and their cost reported. Its certificate section holds
// every proved joint's proof trees (reachability/certificate.h). Depends on constraints/ and
// reachability/.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "analyzer/analysis.h"
#include "analyzer/verdict.h"
#include "constraints/case_file.h"
#include "reachability/joint_bmc.h"
#include "reachability/joint_induction.h"
#include "reachability/joint_system.h"
#include "reachability/proof_cache.h"

namespace ccert::analyzer {

/// The joint analysis, for the list in analyzer/analyses.cc.
std::unique_ptr<Analysis> MakeJointCompatibilityAnalysis();

/// The initial set of `joint` in a case, as a box (q, q̇, q̈).
reachability::JointInitialBox InitialBoxOf(const constraints::Case& c, int joint);

/// Result of one joint, with the proof for the certificate when proved.
struct JointAnalysis {
  AnalysisReport report;
  bool proved = false;
  bool falsified = false;
  reachability::InductionResult induction;
};

/// Analyses joint `system.joint` of the case. Sound: the report says `proved` only from a
/// completed k-induction, `falsified` only with a confirmed witness; everything else is
/// inconclusive with the reason. `cache` (may be null) shares proofs between joints with the
/// same problem; a shared proof is re-checked before use.
JointAnalysis AnalyzeJoint(const constraints::Case& loaded, const reachability::JointSystem& system,
                           const AnalysisContext& context, reachability::ProofCache* cache);

/// The generic trace of a joint witness: states q_rad, qd_rad_per_s, qdd_rad_per_s2, the
/// admissible interval beside them, controls u_rad_per_s, and the crossing rows.
WitnessReport JointWitnessTrace(const constraints::ConstraintSet& set,
                                const reachability::JointSystem& system,
                                const reachability::JointWitness& witness);

}  // namespace ccert::analyzer
