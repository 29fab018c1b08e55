// The phase-plane figure of a joint analysis on the HTML page (reports/html_report.cc): the
// instant-safe box, the admissible region of report.json's phase_plane, the inevitable-violation
// region of the continuous braking bound, the limits and the witness, with a caption.
// Reads report.json through AnalysisView only.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "reports/internal/html_analysis.h"
#include "reports/internal/svg_plot.h"

namespace ccert::reports::internal {

/// A point of the phase plane (q [rad], q̇ [rad/s]); NaN where unknown.
struct PhasePoint {
  double q, qd;
  bool Finite() const;
};

/// The inevitable-violation (IVS) region of the continuous braking bound and the witness's
/// entry into it.
struct ContinuousIvsRegion {
  /// Closed polygons in (q, q̇): towards q_max (q̇ > 0) first when drawn, then towards q_min.
  std::vector<std::vector<PhasePoint>> polygons;
  /// The first witness state inside the region, if any.
  std::optional<size_t> witness_entry;
};

/// Physics in a renderer: to move into the analysis' phase-plane payload (report.json's
/// phase_plane), after which the page only draws what the report gives.
///
/// The states moving towards a position limit that cannot stop before it even braking at full
/// rate in continuous time: q + q̇²/(2|q̈_m|) > q_M for q̇ > 0, and the mirror
/// q − q̇²/(2 q̈_M) < q_m for q̇ < 0 (a sampled boundary: 120 segments from q̇ = 0 to the
/// velocity limit, or to the edge of `qd_extent` where the case gives none; q never beyond
/// the other position limit, or the edge of `q_extent`). Inputs: the joint's position,
/// velocity and acceleration limits [rad, rad/s, rad/s²], the drawn extents, and the witness
/// states (q, q̇) (empty when there is none). The jerk limits are not used (they enlarge it).
ContinuousIvsRegion ComputeContinuousIvsRegion(const JointLimits& limits, const Range& q_extent,
                                               const Range& qd_extent,
                                               const std::vector<double>& witness_q,
                                               const std::vector<double>& witness_qd);

struct PhasePlaneFigure {
  std::string svg;
  std::string caption;  // plain text, escaped where it is placed
};

/// The figure of `a`; nullopt, with a note, when there is nothing to draw. Appends to `notes`
/// (plain text) what the report lacks for the figure.
std::optional<PhasePlaneFigure> PhasePlane(const AnalysisView& a, std::vector<std::string>* notes);

}  // namespace ccert::reports::internal
