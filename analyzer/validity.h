// The validity analysis (Def. 2, DESIGN.md §3.4) behind the Analysis seam: for every joint
// e-state limit of the case (built-in f_P, f_V, f_A, f_J), how far the motion can pass it
// inside a control period while every control row holds, under the case's execution model
// (reachability/joint_validity.h), against the envelope the case allows (e_j for positions,
// nothing for the others). Verdict per joint: `certified` when every limit is kept (to the
// analysis' resolution), `invalid` when a concrete period from an instant-safe state passes
// it by more, `inconclusive` otherwise. It covers no compatibility rows (Claim is empty): it
// is about what the rows mean between samples, not whether they can be met. Its certificate
// section records the proved invariant box and bounds; verify-cert re-derives them.
#pragma once

#include <memory>

#include "analyzer/analysis.h"

namespace ccert::analyzer {

/// The validity analysis, for the list in analyzer/analyses.cc.
std::unique_ptr<Analysis> MakeValidityAnalysis();

}  // namespace ccert::analyzer
