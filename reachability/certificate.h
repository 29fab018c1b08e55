// Proof certificates of the decoupled joint compatibility (DESIGN.md §3.2): for each proved
// joint, the k of the k-induction and the branch-and-bound proof tree of every obligation
// (base m = 0 … k − 1 over the initial set, step m = k over the domain D). This is the body
// of the joint analysis' section of the certificate file (analyzer/certificate_file.h, which
// binds it to the case by its content hash): line-based text, split points as hex floats so
// that they read back exactly. CheckCertificate re-checks it through CheckProofTree
// (reachability/joint_induction.h), trusting nothing the search computed.
// Standard library, constraints/ and reachability/ only.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "constraints/constraint_set.h"
#include "constraints/estate_schema.h"
#include "model/diagnostics.h"
#include "reachability/joint_induction.h"
#include "reachability/joint_system.h"

namespace ccert::reachability {

/// The proof of one joint: obligations[m] is the tree of obligation m (m = 0 … k).
struct JointCertificate {
  int joint = -1;
  std::string joint_name;
  int k = 0;
  std::vector<std::vector<ProofNode>> obligations;
};

/// The proof of a proved InductionResult, or nullopt when a tree was not kept completely.
std::optional<JointCertificate> CertificateOf(const JointSystem& system,
                                              const InductionResult& result);

/// The joints' proofs as text (a `joint` … `end` block each, after a comment on the format).
std::string FormatJointProofs(const std::vector<JointCertificate>& joints);

/// Parses FormatJointProofs's text; every error at FILE:LINE:COL, where `first_line` is the
/// line of `file` on which `text` starts (1 when it is the whole file). Empty text is no joint.
model::LoadResult<std::vector<JointCertificate>> ParseJointProofs(const std::string& text,
                                                                  const std::string& file,
                                                                  int first_line = 1);

/// The re-check of one joint's proof.
struct JointCertificateCheck {
  std::string joint_name;
  bool ok = false;
  std::string error;
  int k = 0;
  long leaves = 0;
  long exact_leaves = 0;    // of which decided again in exact arithmetic (margin 0)
  double min_margin = 0.0;  // re-computed lower bound of the admissible-interval width [rad/s]
};

/// Re-checks every joint of `joints` against the compiled case: the joint exists with
/// that name and a bounded domain, there is one tree per obligation m = 0 … k, and each tree
/// proves its obligation (CheckProofTree) from the initial box `initial(joint)` (base) or the
/// domain D (step). The caller compares the case hash.
std::vector<JointCertificateCheck> CheckCertificate(
    const std::vector<JointCertificate>& joints, const constraints::ConstraintSet& set,
    const constraints::EStateSchema& schema,
    const std::function<JointInitialBox(int joint)>& initial);

}  // namespace ccert::reachability
