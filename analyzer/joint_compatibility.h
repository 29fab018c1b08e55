// The decoupled joint-compatibility analysis (DESIGN.md §3.2): per joint, a witness search
// (reachability/joint_bmc.h) and k-induction (reachability/joint_induction.h), turned into
// an AnalysisReport with its evidence, metrics and recommendations; for F_P found
// incompatible, the reformulations F_P' and F_P* are re-analysed and their cost reported.
// Depends on constraints/ and reachability/.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "analyzer/verdict.h"
#include "constraints/case_file.h"
#include "constraints/constraint_set.h"
#include "constraints/constraint_spec.h"
#include "constraints/estate_schema.h"
#include "reachability/joint_induction.h"
#include "reachability/joint_system.h"

namespace ccert::analyzer {

struct JointAnalysisOptions {
  int max_k = 2;
  long max_boxes = 4'000'000;  // per proof obligation
  int bmc_depth = 4000;
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Called with a progress line (no newline), e.g. "joint j0: induction k=1, 20480 boxes".
  std::function<void(const std::string&)> progress;
  /// Analyse the F_P → F_P' / F_P* reformulations when F_P is found incompatible.
  bool analyse_reformulations = true;
  /// Proofs shared between the joints of one case (re-checked before use), or null.
  reachability::ProofCache* proof_cache = nullptr;
};

/// Result of one joint, with the proof for the certificate when proved.
struct JointAnalysis {
  AnalysisReport report;
  bool proved = false;
  bool falsified = false;
  bool tight = false;
  reachability::InductionResult induction;
};

/// Analyses joint `system.joint` of `set`. `control_specs`/`estate_specs` are the case's
/// (for reformulations); they may be empty, which disables reformulations. Sound: the report
/// says `proved` only from a completed k-induction, `falsified` only with a confirmed
/// witness; everything else is inconclusive with the reason.
/// The initial set of `joint` in a case, as a box (q, q̇, q̈).
reachability::JointInitialBox InitialBoxOf(const constraints::Case& c, int joint);

JointAnalysis AnalyzeJoint(const constraints::ConstraintSet& set,
                           const constraints::EStateSchema& schema,
                           const reachability::JointSystem& system,
                           const reachability::JointInitialBox& initial,
                           const std::vector<constraints::ConstraintSpec>& control_specs,
                           const std::vector<constraints::ConstraintSpec>& estate_specs,
                           const JointAnalysisOptions& options);

}  // namespace ccert::analyzer
