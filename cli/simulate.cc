// `ccert simulate CASE --out DIR`: runs the reference online controller (controller/) in
// closed loop on the case's task and writes the time series (simulation.csv), the figures
// (positions.svg, velocities.svg, accelerations.svg, distances.svg) and simulation.html.
// One run, not a proof: the exit code says whether this run kept the limits.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <system_error>

#include "analyzer/check.h"
#include "cli/commands.h"
#include "constraints/case_file.h"
#include "controller/simulator.h"
#include "reports/simulation_report.h"

namespace ccert::cli {
namespace {

namespace fs = std::filesystem;

std::string Format(const char* format, double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}

std::string Vector(const Eigen::Vector3d& v) {
  return "[" + Format("%g", v.x()) + ", " + Format("%g", v.y()) + ", " + Format("%g", v.z()) + "]";
}

std::string TaskLine(const constraints::TaskSpec& task) {
  std::string line = "point " + Vector(task.point) + " on " + task.link + "; ";
  for (size_t i = 0; i < task.segments.size(); ++i) {
    const constraints::TaskSegment& s = task.segments[i];
    line += (i ? "; " : "") + std::string("until ") + Format("%g", s.until) + " s ";
    if (s.kind == constraints::TaskSegmentKind::kVelocity) {
      line += "velocity " + Vector(s.velocity) + " m/s";
    } else {
      line += "target " + Vector(s.target) + " m (gain " + Format("%g", s.gain) + "/s";
      if (std::isfinite(s.max_speed)) line += ", at most " + Format("%g", s.max_speed) + " m/s";
      line += ")";
    }
  }
  return line;
}

// The run stamp every file carries: "ccert V, started T, case H".
std::string Stamp(const constraints::Case& c, std::chrono::system_clock::time_point started) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(started);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return std::string("ccert ") + analyzer::CcertVersion() + " simulate, started " + when +
         ", case " + constraints::FormatContentHash(c.content_hash);
}

reports::SimulationTrace TraceOf(const constraints::Case& c, const controller::SimulationResult& r,
                                 const std::string& stamp) {
  reports::SimulationTrace t;
  t.case_name = c.name;
  t.case_file = c.file;
  t.stamp = stamp;
  t.dt = r.dt;
  t.execution = constraints::ExecutionModelName(r.execution);
  t.asb = constraints::AsbKindName(c.asb.kind);
  t.task = TaskLine(*c.task);
  t.envelope_cartesian = c.envelopes.cartesian;
  const size_t n = r.joint_names.size();
  t.joints.resize(n);
  for (size_t j = 0; j < n; ++j) {
    const constraints::JointParameters& limits = c.schema.joint_limits[j];
    t.joints[j].name = r.joint_names[j];
    const int joint = c.robot.active_joints()[j];
    t.joints[j].unit =
        c.robot.joints()[static_cast<size_t>(joint)].type == model::JointType::kPrismatic ? "m"
                                                                                          : "rad";
    t.joints[j].q_min = limits.q_min;
    t.joints[j].q_max = limits.q_max;
  }
  t.pairs.resize(r.pair_labels.size());
  for (size_t p = 0; p < r.pair_labels.size(); ++p) t.pairs[p].label = r.pair_labels[p];
  for (const controller::SimulationSample& s : r.samples) {
    t.time.push_back(s.t);
    for (size_t j = 0; j < n; ++j) {
      t.joints[j].q.push_back(s.q[j]);
      t.joints[j].qd.push_back(s.u[j]);
      t.joints[j].qdd.push_back(s.qdd[j]);
    }
    for (size_t p = 0; p < t.pairs.size(); ++p) t.pairs[p].distance.push_back(s.distance[p]);
    t.behaviour.push_back(controller::ToString(s.sent));
    t.qp_status.push_back(controller::ToString(s.qp));
  }
  const controller::SimulationSummary& m = r.summary;
  t.metrics = {{"steps", m.steps},
               {"asb_steps", m.asb_steps},
               {"asb_episodes", m.asb_episodes},
               {"unverified_brake_steps", m.brake_steps},
               {"qp_failures", m.qp_failures},
               {"damper_off_steps", m.damper_off_steps},
               {"max_overshoot_rad", m.max_overshoot},
               {"chattering_rad_per_s2", m.chattering},
               {"max_abs_qdd_rad_per_s2", m.max_abs_qdd}};
  if (!r.pair_labels.empty()) t.metrics.push_back({"min_distance_m", m.min_distance});
  if (m.qp_failures > 0) t.metrics.push_back({"first_qp_failure_s", m.first_qp_failure_time});
  return t;
}

// What the run shows, in sentences, and whether it kept every limit.
bool Judge(const constraints::Case& c, const controller::SimulationResult& r,
           std::vector<std::string>* notes) {
  const controller::SimulationSummary& m = r.summary;
  bool kept = true;
  constexpr double kTolerance = 1e-9;
  if (m.max_overshoot > kTolerance) {
    notes->push_back("a joint passed its position limit by " + Format("%.6g", m.max_overshoot) +
                     " rad");
    kept = false;
  } else {
    notes->push_back("no joint passed its position limit");
  }
  if (!r.pair_labels.empty()) {
    const std::string where =
        m.min_distance_pair >= 0 ? r.pair_labels[static_cast<size_t>(m.min_distance_pair)] : "";
    const std::string closest = "closest approach " + Format("%.6g", m.min_distance) + " m " +
                                where + " at t = " + Format("%.4g", m.min_distance_time) + " s";
    if (m.min_distance < c.envelopes.cartesian - kTolerance) {
      notes->push_back(closest +
                       ", inside the envelope e_c = " + Format("%g", c.envelopes.cartesian) + " m");
      kept = false;
    } else if (m.min_distance < 0.0) {
      notes->push_back(closest + ": a collision");
      kept = false;
    } else {
      notes->push_back(closest + ", never inside e_c = " + Format("%g", c.envelopes.cartesian) +
                       " m");
    }
  }
  if (m.qp_failures > 0)
    notes->push_back("the QP failed at " + std::to_string(m.qp_failures) +
                     " steps, first at t = " + Format("%.4g", m.first_qp_failure_time) + " s");
  if (m.asb_steps > 0)
    notes->push_back("the ASB was sent at " + std::to_string(m.asb_steps) + " steps in " +
                     std::to_string(m.asb_episodes) + " episodes");
  if (m.brake_steps > 0)
    notes->push_back(std::to_string(m.brake_steps) +
                     " steps sent an unverified full braking (no checked ASB was available)");
  return kept;
}

// Writes `text` to DIR/NAME through a temporary file and a rename, so that the file is never
// seen half written.
bool WriteFile(const fs::path& dir, const std::string& name, const std::string& text,
               std::string* error) {
  const fs::path target = dir / name;
  const fs::path temporary = dir / ("." + name + ".tmp");
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      *error = temporary.string() + ": write failed";
      return false;
    }
  }
  std::error_code ec;
  fs::rename(temporary, target, ec);
  if (ec) {
    *error = target.string() + ": " + ec.message();
    return false;
  }
  return true;
}

}  // namespace

int RunSimulate(const SimulateCommand& command, std::ostream& out, std::ostream& err) {
  model::LoadResult<constraints::Case> loaded = constraints::LoadCaseFile(
      command.case_path, constraints::CaseLoadOptions{command.package_path});
  err << TerminalSafe(loaded.diagnostics.Format());
  if (!loaded.ok()) return analyzer::kExitBadInput;
  const constraints::Case& c = *loaded.value;
  if (!c.task) {
    err << TerminalSafe(c.file) << ": error: the case has no task: section; ccert simulate "
        << "needs one (the motion asked of the controller, cases/README.md)\n";
    return analyzer::kExitBadInput;
  }
  if (!c.initial.IsPoint()) {
    err << TerminalSafe(c.file) << ":" << c.initial.where.line << ":" << c.initial.where.column
        << ": error: ccert simulate starts from one state; the initial set is a box (give "
        << "points: q: [...])\n";
    return analyzer::kExitBadInput;
  }
  controller::SimulationOptions options;
  options.duration = command.duration.value_or(0.0);
  if (command.duration && !(*command.duration > 0.0)) {
    err << "ccert simulate: error: --duration must be > 0 [s]\n";
    return analyzer::kExitBadInput;
  }
  options.execution = command.execution;
  const double duration = options.duration > 0.0 ? options.duration : c.task->duration();
  const bool terminal = isatty(2) != 0;
  auto last = std::chrono::steady_clock::now();
  if (!command.quiet) {
    options.progress = [&](int done, int total) {
      const auto now = std::chrono::steady_clock::now();
      const double interval = terminal ? 0.5 : kProgressLogInterval;
      if (done < total && std::chrono::duration<double>(now - last).count() < interval) return;
      last = now;
      const std::string line = "simulate: t = " + Format("%.3f", done * c.control.dt) + " of " +
                               Format("%.3f", duration) + " s (" + std::to_string(done) + "/" +
                               std::to_string(total) + " steps)";
      if (terminal) {
        err << "\r" << line << "\x1b[K" << (done == total ? "\r\x1b[K" : "") << std::flush;
      } else if (done < total) {
        err << "ccert: " << line << "\n" << std::flush;
      }
    };
  }
  const auto started = std::chrono::system_clock::now();
  const controller::SimulationResult result = controller::Simulate(c, *c.task, options);
  reports::SimulationTrace trace = TraceOf(c, result, Stamp(c, started));
  const bool kept = Judge(c, result, &trace.notes);

  out << "case " << TerminalSafe(c.name) << ": simulated " << Format("%.6g", duration) << " s ("
      << result.summary.steps << " steps of " << Format("%g", result.dt) << " s, execution "
      << constraints::ExecutionModelName(result.execution) << ", ASB "
      << constraints::AsbKindName(c.asb.kind) << ")\n";
  for (const std::string& n : trace.notes) out << "  " << TerminalSafe(n) << "\n";
  out << "  chattering (sum of |Δq̈|) " << Format("%.6g", result.summary.chattering) << " rad/s²\n";

  if (!command.out_dir.empty()) {
    const fs::path dir(command.out_dir);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) {
      err << "ccert simulate: error: " << TerminalSafe(command.out_dir) << ": " << ec.message()
          << "\n";
      return analyzer::kExitInternalError;
    }
    std::vector<std::pair<std::string, std::string>> files = {
        {"simulation.csv", reports::RenderSimulationCsv(trace)},
        {"simulation.html", reports::RenderSimulationHtml(trace)}};
    for (auto& figure : reports::RenderSimulationFigures(trace)) files.push_back(std::move(figure));
    std::string names, error;
    for (const auto& [name, text] : files) {
      if (!WriteFile(dir, name, text, &error)) {
        err << "ccert simulate: error: " << TerminalSafe(error) << "\n";
        return analyzer::kExitInternalError;
      }
      names += (names.empty() ? "" : ", ") + name;
    }
    out << "written to " << TerminalSafe(command.out_dir) << ": " << names << "\n";
  } else {
    out << "nothing written (--out DIR writes simulation.csv, simulation.html and the figures)\n";
  }
  return kept ? 0 : 1;
}

}  // namespace ccert::cli
