// The output of `ccert simulate`: the closed-loop time series of the reference controller as
// CSV, SVG figures (like the paper's Figs. 10, 11 and 13: joint positions against their
// limits, velocities, accelerations, distances against e_c, with the steps where an
// Alternative Safe Behaviour was sent shaded) and an HTML page that holds them. The trace is a
// plain struct filled by the caller (cli/), so that reports/ needs nothing of controller/.
// Standard library only here.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace ccert::reports {

/// One closed-loop run, one entry per control step k = 0 … N−1 in every per-step vector.
struct SimulationTrace {
  std::string case_name;
  std::string case_file;
  std::string stamp;      // "ccert 0.1.0, run …, started …, case …" (the run stamp)
  double dt = 0.0;        // control period [s]
  std::string execution;  // execution model of the simulation, e.g. "exact"
  std::string asb;        // the case's ASB kind, e.g. "max_deceleration"
  std::string task;       // one line describing the task, e.g. "point (body6, [0, 0, 0.1])"

  std::vector<double> time;  // t_k [s] at the start of step k

  struct Joint {
    std::string name;
    std::string unit;                 // "rad" or "m"
    double q_min = 0.0, q_max = 0.0;  // position limits (±∞ when none) [unit]
    std::vector<double> q;            // q(t_k) [unit]
    std::vector<double> qd;   // q̇ sent at step k (reached at t_k + dt under `exact`) [unit/s]
    std::vector<double> qdd;  // q̈ over step k [unit/s²]
  };
  std::vector<Joint> joints;

  struct Pair {
    std::string label;             // "(link, obstacle)"
    std::vector<double> distance;  // signed distance at t_k [m]
  };
  std::vector<Pair> pairs;
  double envelope_cartesian = 0.0;  // e_c [m]

  std::vector<std::string> behaviour;  // what was sent at step k: "task", "asb1", "asb2", …
  std::vector<std::string> qp_status;  // the QP's status at step k: "optimal", "infeasible", …

  /// Summary numbers, the unit in the key ("min_distance_m", "asb_triggers", …), in order.
  std::vector<std::pair<std::string, double>> metrics;
  /// Sentences for the summary (what was checked, what went wrong).
  std::vector<std::string> notes;
};

/// simulation.csv: a first comment line "# " + stamp, a header row, one row per step:
/// t_s, behaviour, qp_status, then q_<joint>_<unit>, qd_<joint>_<unit>_s, qdd_<joint>_<unit>_s2
/// for every joint, then d_<link>_<obstacle>_m for every pair. Numbers in shortest round-trip
/// form, so the file reads back bit for bit.
std::string RenderSimulationCsv(const SimulationTrace& trace);

/// The figures as standalone SVG files (name, text): positions.svg, velocities.svg,
/// accelerations.svg and, when the case has pairs, distances.svg.
std::vector<std::pair<std::string, std::string>> RenderSimulationFigures(
    const SimulationTrace& trace);

/// simulation.html: the summary (case, run, period, models, metrics, notes) and every figure
/// inline; self-contained (no script, no external file but the CSV it links to).
std::string RenderSimulationHtml(const SimulationTrace& trace);

}  // namespace ccert::reports
