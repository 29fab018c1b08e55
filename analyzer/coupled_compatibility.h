// The coupled-compatibility analysis (DESIGN.md §3.3, paper Sect. 4.2 and 4.4) behind the
// Analysis seam: the rows that read several joints or the geometry (F_O, F_C, user rows),
// analysed together with every joint row of the case. First the witness-control proof
// (u = 0 admissible on every e-state of the domain, Prop. 2; reachability/
// zero_control_proof.h), then falsification by approach strategies with a replayed path and
// an exact final emptiness (reachability/coupled_search.h); otherwise inconclusive with what
// was sampled. Its certificate section holds the zero-control proof trees.
#pragma once

#include <memory>

#include "analyzer/analysis.h"

namespace ccert::analyzer {

/// The coupled analysis, for the list in analyzer/analyses.cc.
std::unique_ptr<Analysis> MakeCoupledCompatibilityAnalysis();

}  // namespace ccert::analyzer
