// The ASB analysis (DESIGN.md §3.5, the paper's Sect. 4.5) behind the Analysis seam: when a
// case configures an Alternative Safe Behaviour, it verifies the properties the safety of
// Algorithms 1 and 2 rests on, on the very code the reference controller runs
// (controller/braking.h, controller/online_controller.h):
//   1. the controller accepts the case (every joint has velocity and acceleration limits,
//      every e-state constraint is one its online check evaluates: f_P, f_V, f_A, f_O);
//   2. the braking profile (eq 32 at prediction_factor · q̈, and for ASB2 at α · that) from
//      every velocity within the limits stops within N steps and keeps f_V and f_A at every
//      step: checked on BrakingProfile at ±q̇_M, which bounds every |q̇_0| ≤ q̇_M since the
//      profile's stop index ⌈|q̇_0|/e⌉ and its per-step change e do not grow as |q̇_0| shrinks;
//   3. the initial state is static and ASB-safe (every e-state check holds, distances ≥ e_c),
//      so that the induction of Algorithm 1 starts: at every step a checked braking
//      trajectory from the current state exists (the one just checked for the task control,
//      or the tail of the previous one, which is the braking trajectory of the state it
//      reaches: the profile depends on the velocity only);
//   4. the positions and distances along each trajectory are checked online, over the
//      continuous motion, before a task control is sent (the controller's documented check).
// It reports N, the braking distance, a bound of the Cartesian sweep of each link during the
// stop (lever arms × braking distances) and the online cost per step. Verified: verdict
// `certified_with_asb` (proved); a property that fails: `inconclusive`, naming it (the
// overall verdict then stays what the compatibility analyses found). Covers no rows.
#pragma once

#include <memory>

#include "analyzer/analysis.h"

namespace ccert::analyzer {

/// The ASB analysis, for the list in analyzer/analyses.cc.
std::unique_ptr<Analysis> MakeAsbAnalysis();

}  // namespace ccert::analyzer
