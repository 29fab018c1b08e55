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
/// entry into it, as the report gives them.
struct ContinuousIvsRegion {
  /// Closed polygons in (q, q̇): towards q_max (q̇ > 0) first when drawn, then towards q_min.
  std::vector<std::vector<PhasePoint>> polygons;
  /// The first witness state inside the region, if any.
  std::optional<size_t> witness_entry;
};

/// The region of phase_plane's ivs_towards_max and ivs_towards_min boundaries (computed by
/// the analysis): each closed along the position limit it starts at, (q_limit, 0) … boundary
/// … (q_limit, q̇_end); a boundary with a non-finite point is not drawn. No physics here.
ContinuousIvsRegion IvsRegionOf(const AnalysisView& a);

struct PhasePlaneFigure {
  std::string svg;
  std::string caption;  // plain text, escaped where it is placed
};

/// The figure of `a`; nullopt, with a note, when there is nothing to draw. Appends to `notes`
/// (plain text) what the report lacks for the figure.
std::optional<PhasePlaneFigure> PhasePlane(const AnalysisView& a, std::vector<std::string>* notes);

}  // namespace ccert::reports::internal
