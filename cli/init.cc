// `ccert init URDF [--joint-limits FILE] [--tip LINK] [--out FILE]`: a commented starting case
// for a robot, its limits filled in from the URDF (and a MoveIt / ros2_control
// joint_limits.yaml), with the recommended constraint set. The text is loaded back before it
// is printed, so what init writes always lints.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "analyzer/check.h"
#include "analyzer/verdict.h"
#include "cli/commands.h"
#include "constraints/case_file.h"
#include "constraints/ros_joint_limits.h"
#include "model/diagnostics.h"
#include "model/package_path.h"
#include "model/robot_model.h"

namespace ccert::cli {
namespace {

namespace fs = std::filesystem;
using model::FormatShortest;

// Time in which the placeholder acceleration limit reaches the velocity limit [s].
constexpr double kPlaceholderRampTime = 0.2;
// Velocity limit written when neither the URDF nor the joint-limits file gives one [rad/s].
constexpr double kPlaceholderVelocity = 1.0;

// `name` as a YAML plain scalar when it is one, else double-quoted.
std::string YamlName(const std::string& name) {
  const bool plain = !name.empty() &&
                     name.find_first_not_of(
                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                         "0123456789_-./") == std::string::npos &&
                     name.front() != '-' && name != "true" && name != "false" && name != "null" &&
                     !std::isdigit(static_cast<unsigned char>(name.front()));
  if (plain) return name;
  std::string quoted = "\"";
  for (const char c : name) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

// `path` as written in a case file in `case_dir`: relative to it when both are relative or
// share a root, else absolute.
std::string PathFrom(const std::string& case_dir, const std::string& path) {
  std::error_code ec;
  const fs::path target = fs::absolute(path, ec).lexically_normal();
  const fs::path base = fs::absolute(case_dir.empty() ? "." : case_dir, ec).lexically_normal();
  // Only the root in common (/tmp/case.yaml and /work/robot.urdf): the absolute path reads
  // better than ../../work/robot.urdf.
  const auto t = target.begin(), b = base.begin();
  const bool share_more_than_root = std::distance(t, target.end()) > 1 &&
                                    std::distance(b, base.end()) > 1 &&
                                    *std::next(t) == *std::next(b);
  const fs::path relative = target.lexically_relative(base);
  return relative.empty() || !share_more_than_root ? target.string() : relative.string();
}

// A number rounded to three significant digits, for placeholders.
double ThreeDigits(double x) {
  if (!(x > 0) || !std::isfinite(x)) return x;
  const double scale = std::pow(10.0, std::floor(std::log10(x)) - 2);
  return std::round(x / scale) * scale;
}

// One active joint: what init writes for it, and where each limit came from.
struct JointPlan {
  std::string name;
  bool prismatic = false;
  bool continuous = false;
  constraints::JointParameters limits;
  std::string position_from, velocity_from, acceleration_from,
      jerk_from;  // "urdf", "file", "placeholder", ""
};

std::string Unit(const JointPlan& j, int derivative) {
  static const char* kRevolute[] = {"rad", "rad/s", "rad/s²", "rad/s³"};
  static const char* kPrismatic[] = {"m", "m/s", "m/s²", "m/s³"};
  return (j.prismatic ? kPrismatic : kRevolute)[derivative];
}

std::string Bound(double lo, double hi) {
  return lo == -hi ? "±" + FormatShortest(hi)
                   : "[" + FormatShortest(lo) + ", " + FormatShortest(hi) + "]";
}

}  // namespace

int RunInit(const InitCommand& command, std::ostream& out, std::ostream& err) {
  const model::PackageSearch packages = model::PackageSearch::FromEnvironment(command.package_path);
  model::ActiveJointSelection selection;
  selection.tip_link = command.tip;
  model::LoadResult<model::RobotModel> robot =
      model::RobotModel::FromUrdfFile(command.urdf, selection, &packages);
  err << TerminalSafe(robot.diagnostics.Format());
  if (!robot.ok()) {
    bool branches = false;
    for (const model::Diagnostic& d : robot.diagnostics.items())
      branches = branches || d.message.find("tip") != std::string::npos;
    err << "ccert init: " << TerminalSafe(command.urdf) << ": no case written"
        << (command.tip.empty() && branches ? " (pass --tip LINK)" : "") << "\n";
    return analyzer::kExitBadInput;
  }
  const model::RobotModel& model = *robot.value;
  std::vector<constraints::RosJointLimits> file_limits;
  if (!command.joint_limits.empty()) {
    model::LoadResult<std::vector<constraints::RosJointLimits>> loaded =
        constraints::LoadRosJointLimits(command.joint_limits);
    // Its warnings are printed once, when the generated case is loaded back.
    if (!loaded.ok()) {
      err << TerminalSafe(loaded.diagnostics.Format());
      err << "ccert init: " << TerminalSafe(command.joint_limits) << ": no case written\n";
      return analyzer::kExitBadInput;
    }
    file_limits = std::move(*loaded.value);
  }
  const bool from_file = !command.joint_limits.empty();

  // Every active joint's limits: the file's, else the URDF's, else a placeholder to check.
  std::vector<JointPlan> joints;
  for (int dof = 0; dof < model.num_dofs(); ++dof) {
    JointPlan j;
    j.name = model.dof_name(dof);
    const model::Joint& joint = model.joints()[model.active_joints()[dof]];
    j.prismatic = joint.type == model::JointType::kPrismatic;
    j.continuous = joint.type == model::JointType::kContinuous;
    const model::JointLimits& urdf = joint.limits;
    const auto in_file = std::find_if(file_limits.begin(), file_limits.end(),
                                      [&](const auto& f) { return f.name == j.name; });
    const constraints::JointParameters* file =
        in_file == file_limits.end() ? nullptr : &in_file->limits;
    if (file && file->has_position) {
      j.limits.q_min = file->q_min, j.limits.q_max = file->q_max, j.position_from = "file";
    } else if (urdf.has_position && !j.continuous) {
      j.limits.q_min = urdf.lower, j.limits.q_max = urdf.upper, j.position_from = "urdf";
    }
    j.limits.has_position = !j.position_from.empty();
    if (file && file->has_velocity) {
      j.limits.qd_max = file->qd_max, j.velocity_from = "file";
    } else if (urdf.has_velocity && urdf.velocity > 0) {
      j.limits.qd_max = urdf.velocity, j.velocity_from = "urdf";
    } else {
      j.limits.qd_max = kPlaceholderVelocity, j.velocity_from = "placeholder";
    }
    j.limits.qd_min = -j.limits.qd_max;
    if (file && file->has_acceleration) {
      j.limits.qdd_min = file->qdd_min, j.limits.qdd_max = file->qdd_max;
      j.acceleration_from = "file";
    } else {
      j.limits.qdd_max = ThreeDigits(j.limits.qd_max / kPlaceholderRampTime);
      j.limits.qdd_min = -j.limits.qdd_max;
      j.acceleration_from = "placeholder";
    }
    if (file && file->has_jerk) {
      j.limits.qddd_min = file->qddd_min, j.limits.qddd_max = file->qddd_max;
      j.jerk_from = "file";
    }
    joints.push_back(j);
  }
  const bool all_jerk =
      !joints.empty() && std::all_of(joints.begin(), joints.end(),
                                     [](const JointPlan& j) { return !j.jerk_from.empty(); });
  std::vector<std::string> bounded;
  for (const JointPlan& j : joints)
    if (j.limits.has_position) bounded.push_back(j.name);
  const bool some_unbounded = bounded.size() != joints.size();

  const std::string case_dir =
      command.out.empty() ? std::string() : fs::path(command.out).parent_path().string();
  std::ostringstream o;
  o << "# A starting case for the robot '" << model.name() << "', written by `ccert init` ("
    << "ccert " << analyzer::CcertVersion() << ").\n"
    << "# The format is described in cases/README.md; units are SI ([rad], [rad/s], [s]; [m] for\n"
    << "# prismatic joints). Every line marked CHECK is a default or a guess that only you can\n"
    << "# confirm. After each edit: `ccert lint THIS_FILE`; then `ccert check THIS_FILE`.\n"
    << "ccert: 1\n"
    << "name: " << YamlName(model.name()) << "\n"
    << "\n"
    << "# The robot and the joints that move (the active joints: the order of q and of every\n"
    << "# vector below).\n"
    << "robot:\n"
    << "  urdf: " << YamlName(PathFrom(case_dir, command.urdf)) << "\n"
    << "  active_joints: [";
  for (size_t i = 0; i < joints.size(); ++i) o << (i ? ", " : "") << YamlName(joints[i].name);
  o << "]";
  if (!command.tip.empty()) o << "   # the movable joints from the root to " << command.tip;
  o << "\n";
  // Movable joints that do not move stay at 0, which must be inside their limits.
  std::vector<std::pair<std::string, double>> locked;
  for (size_t k = 0; k < model.joints().size(); ++k) {
    const model::Joint& joint = model.joints()[k];
    if (joint.type == model::JointType::kFixed || model.dof_of_joint()[k] >= 0) continue;
    const model::JointLimits& l = joint.limits;
    if (l.has_position && joint.type != model::JointType::kContinuous &&
        !(l.lower <= 0.0 && 0.0 <= l.upper))
      locked.emplace_back(joint.name, 0.5 * (l.lower + l.upper));
  }
  if (!locked.empty()) {
    o << "  locked:            # CHECK: where the joints that do not move stand (mid-range here)\n";
    for (const auto& [name, value] : locked)
      o << "    " << YamlName(name) << ": " << FormatShortest(value) << "\n";
  }
  o << "\n"
    << "# The controller: at each period dt it applies u(k) = q̇(k+1), the velocity of the next\n"
    << "# period.\n"
    << "control:\n"
    << "  level: velocity\n"
    << "  dt: 0.001          # CHECK: your controller's period [s] (1 kHz here)\n"
    << "  execution: exact   # CHECK: how a drive executes a period: exact, zoh_velocity or\n"
    << "                     # linear_ramp (what the validity analysis assumes between samples)\n"
    << "\n"
    << "# The limits every constraint below uses (q_min, q_max, qd_max, qdd_max, … in "
       "expressions).\n"
    << "limits:\n";
  if (from_file) {
    o << "  # Read from the MoveIt / ros2_control joint limits; a joint the file gives no\n"
      << "  # position or velocity limit takes the URDF's (marked URDF). The limits this gives:\n";
    for (const JointPlan& j : joints) {
      std::vector<std::string> parts;
      const auto add = [&](const std::string& from, const char* what, double lo, double hi,
                           int derivative) {
        if (from.empty() || from == "placeholder") return;
        parts.push_back(std::string(what) + " " + Bound(lo, hi) + " " + Unit(j, derivative) +
                        (from == "urdf" ? " (URDF)" : ""));
      };
      add(j.position_from, "position", j.limits.q_min, j.limits.q_max, 0);
      add(j.velocity_from, "velocity", j.limits.qd_min, j.limits.qd_max, 1);
      add(j.acceleration_from, "acceleration", j.limits.qdd_min, j.limits.qdd_max, 2);
      add(j.jerk_from, "jerk", j.limits.qddd_min, j.limits.qddd_max, 3);
      if (j.continuous) parts.push_back("no position limit (continuous)");
      o << "  #   " << j.name << ":";
      for (size_t i = 0; i < parts.size(); ++i) o << (i ? ", " : " ") << parts[i];
      o << "\n";
    }
    o << "  from: " << YamlName(PathFrom(case_dir, command.joint_limits)) << "\n";
  } else {
    o << "  position:          # [min, max] from the URDF's <limit lower upper>\n";
    for (const JointPlan& j : joints) {
      o << "    " << YamlName(j.name) << ": ";
      if (j.limits.has_position)
        o << "{min: " << FormatShortest(j.limits.q_min)
          << ", max: " << FormatShortest(j.limits.q_max) << "}";
      else
        o << "from_urdf   # continuous: no position limit (F_P' and f_P leave it out)";
      o << "\n";
    }
  }
  // Velocity: written out unless the file (or the URDF behind it) gives it.
  const auto writes = [&](const std::string JointPlan::*from, bool file_or_urdf_implicit) {
    return std::any_of(joints.begin(), joints.end(), [&](const JointPlan& j) {
      const std::string& f = j.*from;
      return f == "placeholder" || (!file_or_urdf_implicit && !f.empty());
    });
  };
  if (writes(&JointPlan::velocity_from, from_file)) {
    o << "  velocity:          # ±[rad/s] from the URDF's <limit velocity>\n";
    for (const JointPlan& j : joints) {
      if (from_file && j.velocity_from != "placeholder") continue;
      o << "    " << YamlName(j.name) << ": " << FormatShortest(j.limits.qd_max);
      if (j.velocity_from == "placeholder")
        o << "   # CHECK: placeholder, the URDF gives no velocity limit";
      o << "\n";
    }
  }
  if (writes(&JointPlan::acceleration_from, from_file)) {
    o << "  # CHECK: a URDF has no acceleration limit. These are placeholders (the velocity limit\n"
      << "  # reached in " << FormatShortest(kPlaceholderRampTime)
      << " s): replace them by your drives' limits, or the analysis\n"
      << "  # certifies a robot you do not have.\n"
      << "  acceleration:      # ±[rad/s²]\n";
    for (const JointPlan& j : joints) {
      if (from_file && j.acceleration_from != "placeholder") continue;
      o << "    " << YamlName(j.name) << ": " << FormatShortest(j.limits.qdd_max) << "\n";
    }
  }
  o << "\n"
    << "# E-state constraints f: what must hold at every instant (eq 10–15): each joint's\n"
    << "# position, velocity and acceleration within its limits.\n"
    << "estate_constraints:\n";
  const auto joints_line = [&](std::ostringstream& s) {
    if (!some_unbounded) return;
    s << "    joints: [";
    for (size_t i = 0; i < bounded.size(); ++i) s << (i ? ", " : "") << YamlName(bounded[i]);
    s << "]   # the joints with a position limit\n";
  };
  if (!bounded.empty()) {
    o << "  - builtin: f_P\n";
    joints_line(o);
  }
  o << "  - builtin: f_V\n"
    << "  - builtin: f_A\n"
    << "\n"
    << "# Control constraints F: the rows the controller enforces on u at each period. F_P' is\n"
    << "# the braking-aware position bound (eq 26–29): with F_V and F_A it is compatible "
       "(cases/03),\n"
    << "# where the naive F_P is not (cases/02). Add your task's constraints (F_O for obstacles,\n"
    << "# user expressions) here.\n"
    << "control_constraints:\n";
  if (!bounded.empty()) {
    o << "  - builtin: \"F_P'\"\n";
    joints_line(o);
  }
  o << "  - builtin: F_V\n"
    << "  - builtin: F_A\n";
  if (all_jerk) o << "  - builtin: F_J       # the jerk limits of the joint-limits file\n";
  o << "\n"
    << "# The initial e-state σ0: a point, or a box {min: [...], max: [...]} that covers every "
       "state\n"
    << "# the controller may start from. qd and qdd absent: at rest.\n"
    << "initial:\n"
    << "  q: [";
  for (size_t i = 0; i < joints.size(); ++i) {
    const JointPlan& j = joints[i];
    const double q = j.limits.has_position ? 0.5 * (j.limits.q_min + j.limits.q_max) : 0.0;
    o << (i ? ", " : "") << FormatShortest(q);
  }
  o << "]   # CHECK: the middle of each range [rad]\n"
    << "\n"
    << "# The Alternative Safe Behaviour the controller falls back on: none, so the constraint "
       "set\n"
    << "# must be compatible on its own (max_deceleration or mixable: cases/README.md).\n"
    << "asb: none\n";
  const std::string text = o.str();

  // What init writes must load; its warnings are shown (e.g. a continuous joint).
  // Named "<stdout>" in diagnostics (its paths are relative to the working directory).
  const std::string shown = command.out.empty() ? "<stdout>" : command.out;
  model::LoadResult<constraints::Case> check =
      constraints::LoadCaseString(text, shown, constraints::CaseLoadOptions{command.package_path});
  if (!check.ok()) {
    err << TerminalSafe(check.diagnostics.Format())
        << "ccert init: internal error: the generated case does not load (shown above as "
        << TerminalSafe(shown) << ")\n";
    return analyzer::kExitInternalError;
  }
  for (const model::Diagnostic& d : check.diagnostics.items())
    err << TerminalSafe(model::FormatDiagnostic(d));
  if (command.out.empty()) {
    out << text;
    return analyzer::kExitCertified;
  }
  errno = 0;
  std::ofstream file(command.out, std::ios::binary | std::ios::trunc);
  file << text;
  file.close();
  if (!file) {
    err << TerminalSafe(command.out) << ": error: cannot write the case file"
        << (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string()) << "\n";
    return analyzer::kExitBadInput;
  }
  err << "ccert init: wrote " << TerminalSafe(command.out) << " (" << joints.size()
      << " joints); next: ccert lint " << TerminalSafe(command.out) << "\n";
  return analyzer::kExitCertified;
}

}  // namespace ccert::cli
