// What the reports/ tests render: constructed CheckReports (falsified with a witness, proved,
// inconclusive with unanalysed rows, a coupled finding on three joints; each with the
// not_checked entry of validity between samples), the optional per-joint fields ("joint",
// "phase_plane"), two small case files that check in well under a second, and a helper that
// runs a command (python3) and captures its output.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "analyzer/verdict.h"
#include "reports/report_writer.h"

namespace ccert::reports::testing {

// The not_checked entry `ccert check` writes for every case with `execution: exact`
// (analyzer/check.cc), and the one it adds for `asb: max_deceleration`.
inline constexpr const char* kValidityNotChecked =
    "validity between samples (Def. 2, DESIGN.md §3.4): not analysed — no analysis yet bounds f "
    "inside a control period under the case's execution model (exact), nor the first-order "
    "error of F_O/F_C, nor sizes the envelopes e_j, e_c";
inline constexpr const char* kAsbNotChecked =
    "the configured ASB (max_deceleration): not verified (DESIGN.md §3.5): no verdict rests on "
    "it";

inline analyzer::CheckReport Falsified() {
  analyzer::CheckReport r;
  r.case_name = "one_joint";
  r.case_file = "cases/one_joint.yaml";
  r.case_hash = "0123456789abcdef";
  r.verdict = analyzer::Verdict::kIncompatible;
  r.reason = "a joint's constraints admit a reachable state with an empty admissible set";
  analyzer::AnalysisReport a;
  a.kind = analyzer::AnalysisKind::kJointCompatibility;
  a.name = "joint_compatibility(j0)";
  a.verdict = analyzer::Verdict::kIncompatible;
  a.evidence = analyzer::Evidence::kFalsified;
  a.reason = "after 2 admissible steps F_A(j0, lower) and F_P(j0, upper) admit no common control";
  a.constraints = {"F_P(j0, upper)", "F_A(j0, lower)"};
  a.metrics = {{"witness_steps", 2}, {"crossing_rad_per_s", 0.996}, {"max_overshoot_rad", 0.56}};
  analyzer::WitnessReport w;
  w.subject = "j0";
  w.states = {{"q_rad", {0.0, 0.1 + 0.2, 0.999}},
              {"qd_rad_per_s", {0.0, 1.5 - 1e-12, 1.5}},
              {"qdd_rad_per_s2", {0.0, 150.0, 0.0}}};
  w.annotations = {{"admissible_lower_rad_per_s", {-0.004, 1.46, 1.496}},
                   {"admissible_upper_rad_per_s", {0.004, 1.5, 0.5}}};
  w.controls = {{"u_rad_per_s", {1.5 - 1e-12, 1.5}}};
  w.conflict = {{"lower_bound", "F_A(j0, lower)", "cases/one_joint.yaml:16", ""},
                {"upper_bound", "F_P(j0, upper)", "cases/one_joint.yaml:14", ""}};
  w.crossing = {"crossing_rad_per_s", 0.996};
  w.best_effort = "brake at full rate within the velocity, acceleration and jerk limits";
  w.best_effort_metrics = {{"max_overshoot_rad", 0.56}, {"steps", 375}};
  w.strategy = "always the upper bound";
  a.witness = w;
  a.recommendations = {"replace F_P by F_P' (eq 26-29)"};
  a.warnings = {"the witness saturates F_V"};
  r.analyses.push_back(a);
  r.not_checked = {kValidityNotChecked};
  return r;
}

inline analyzer::CheckReport Proved() {
  analyzer::CheckReport r;
  r.case_name = "one_joint_ok";
  r.case_file = "cases/one_joint_ok.yaml";
  r.case_hash = "fedcba9876543210";
  r.verdict = analyzer::Verdict::kCertified;
  r.reason = "every joint's constraint set is proved compatible";
  r.certificate_file = "certificate.txt";
  analyzer::AnalysisReport a;
  a.kind = analyzer::AnalysisKind::kJointCompatibility;
  a.name = "joint_compatibility(j0)";
  a.verdict = analyzer::Verdict::kCertified;
  a.evidence = analyzer::Evidence::kProved;
  a.reason = "proved by 1-induction over the joint's e-state limits";
  a.constraints = {"F_P*(j0, upper)", "F_A(j0, lower)"};
  a.metrics = {{"k", 1}, {"min_margin_proved_lower_bound_rad_per_s", 1.07e-5}};
  a.warnings = {"F_P* is tight: a double-precision controller can find the set empty"};
  r.analyses.push_back(a);
  r.not_checked = {kValidityNotChecked};
  return r;
}

// Inconclusive: one analysis sampled, rows left unanalysed, a non-finite metric.
inline analyzer::CheckReport Incomplete() {
  analyzer::CheckReport r = Proved();
  r.case_name = "two_joints";
  r.verdict = analyzer::Verdict::kInconclusive;
  r.reason = "compatibility of some joint could be neither proved nor falsified";
  analyzer::AnalysisReport a;
  a.kind = analyzer::AnalysisKind::kJointCompatibility;
  a.name = "joint_compatibility(j1)";
  a.verdict = analyzer::Verdict::kInconclusive;
  a.evidence = analyzer::Evidence::kSampled;
  a.reason = "time budget of 1 s exhausted: no witness in 1316 control sequences";
  a.constraints = {"F_P'(j1, upper)"};
  a.metrics = {{"boxes", 20481},
               {"min_margin_sampled_rad_per_s", std::numeric_limits<double>::infinity()}};
  r.analyses.push_back(a);
  r.not_analysed = {"F_O(body1, block): reads geometry (distance or J_AB)"};
  return r;
}

// The per-joint fields of report.json ("joint" with no jerk limit, so two null limits, and
// "phase_plane" with a position where no velocity is admissible) on every analysis.
inline analyzer::CheckReport WithJointFields(analyzer::CheckReport r) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (analyzer::AnalysisReport& a : r.analyses) {
    analyzer::JointInfo info;
    info.name = "j0";
    info.dt = 0.01;
    info.lower = {-1.0, -1.5, -2.0, -kInf};
    info.upper = {1.0, 1.5, 2.0, kInf};
    a.joint = info;
    analyzer::PhasePlane plane;
    plane.q = {-1.0, 0.0, 1.0};
    plane.qd_range = {std::nullopt, std::pair{-1.5, 1.5}, std::pair{-1.5, 0.0}};
    a.phase_plane = plane;
  }
  return r;
}

// `text` with every whole-word "j0" replaced by `joint`.
inline std::string RenamedJoint(std::string text, const std::string& joint) {
  const auto name_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
  };
  for (size_t at = text.find("j0"); at != std::string::npos; at = text.find("j0", at + 1)) {
    if ((at > 0 && name_char(text[at - 1])) || (at + 2 < text.size() && name_char(text[at + 2])))
      continue;
    text.replace(at, 2, joint);
    at += joint.size() - 1;
  }
  return text;
}

// The analysis of joint j0 as if of `joint`: every name in it renamed, every number kept.
inline analyzer::AnalysisReport OnJoint(analyzer::AnalysisReport a, const std::string& joint) {
  const auto rename = [&](std::vector<std::string>* texts) {
    for (std::string& t : *texts) t = RenamedJoint(t, joint);
  };
  a.name = RenamedJoint(a.name, joint);
  a.reason = RenamedJoint(a.reason, joint);
  rename(&a.constraints);
  rename(&a.recommendations);
  rename(&a.warnings);
  if (a.witness) {
    a.witness->subject = RenamedJoint(a.witness->subject, joint);
    for (analyzer::ConflictRow& c : a.witness->conflict)
      c.constraint = RenamedJoint(c.constraint, joint);
  }
  if (a.joint) a.joint->name = joint;
  return a;
}

// Falsified() with its joint fields, its one analysis repeated for joints j0 … j<n−1>: n
// joints with the same problem and the same result.
inline analyzer::CheckReport SameProblemOnJoints(int n) {
  analyzer::CheckReport r = WithJointFields(Falsified());
  const analyzer::AnalysisReport j0 = r.analyses.front();
  r.analyses.clear();
  for (int k = 0; k < n; ++k) r.analyses.push_back(OnJoint(j0, "j" + std::to_string(k)));
  return r;
}

// How often `needle` occurs in `text`.
inline size_t Count(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// A coupled finding beside a proved joint analysis: three joints, three steps at δt = 0.01 s
// (q(k+1) = q(k) + u δt, q̇(k+1) = u, q̈(k+1) = (u − q̇(k))/δt) towards the pair (body3, block),
// where F_O and F_A(joint2, lower) admit no common control (Farkas multipliers 1/3 and 2/3).
inline analyzer::CheckReport Coupled() {
  analyzer::CheckReport r = Proved();
  r.case_name = "three_joints_block";
  r.case_file = "cases/coupled.yaml";
  r.verdict = analyzer::Verdict::kAsbRequired;
  r.reason = "a coupled conflict is falsified and no reformulation is known";
  r.certificate_file.clear();
  analyzer::AnalysisReport a;
  a.kind = analyzer::AnalysisKind::kCoupledCompatibility;
  a.name = "coupled_compatibility";
  a.verdict = analyzer::Verdict::kAsbRequired;
  a.evidence = analyzer::Evidence::kFalsified;
  a.reason =
      "after 3 admissible steps F_O(body3, block) and F_A(joint2, lower) admit no common "
      "control";
  a.constraints = {"F_V(joint1)", "F_A(joint2, lower)", "F_O(body3, block)"};
  a.metrics = {{"witness_steps", 3},
               {"margin_rad_per_s", -0.0121},
               {"distance_m", 0.0004},
               {"approach_speed_m_per_s", 0.61},
               {"absorbable_speed_m_per_s", 0.0043},
               {"allowed_approach_speed_m_per_s", 0.04}};
  constexpr double kDt = 0.01;
  const std::vector<std::string> joints = {"joint1", "joint2", "joint3"};
  const std::vector<double> q0 = {0.0, 0.3, -0.2};
  const std::vector<std::vector<double>> u = {
      {0.5, 1.0, 1.5}, {-0.25, -0.5, -0.75}, {0.0, 0.1, 0.2}};
  analyzer::WitnessReport w;
  w.subject = "(body3, block)";
  w.subject_kind = "pair";
  for (size_t j = 0; j < joints.size(); ++j) {
    std::vector<double> q = {q0[j]}, qd = {0.0}, qdd = {0.0};
    for (double uk : u[j]) {
      qdd.push_back((uk - qd.back()) / kDt);
      q.push_back(q.back() + uk * kDt);
      qd.push_back(uk);
    }
    w.states.push_back({"q_" + joints[j] + "_rad", q});
    w.states.push_back({"qd_" + joints[j] + "_rad_per_s", qd});
    w.states.push_back({"qdd_" + joints[j] + "_rad_per_s2", qdd});
    w.controls.push_back({"u_" + joints[j] + "_rad_per_s", u[j]});
  }
  w.annotations = {{"distance_m", {0.05, 0.035, 0.015, 0.0004}},
                   {"approach_speed_m_per_s", {0.0, 0.15, 0.3, 0.61}},
                   {"allowed_approach_speed_m_per_s", {5.0, 3.5, 1.5, 0.04}},
                   {"absorbable_speed_m_per_s", {0.004, 0.004, 0.0043, 0.0043}},
                   {"margin_rad_per_s", {0.2, 0.1, 0.02, -0.0121}}};
  w.conflict = {{"member", "F_O(body3, block)", "cases/coupled.yaml:33", "1/3"},
                {"member", "F_A(joint2, lower)", "cases/coupled.yaml:32", "2/3"}};
  w.crossing = {"margin_rad_per_s", -0.0121};
  w.strategy = "approach (body3, block) as fast as the constraints admit";
  w.best_effort = "brake every joint at full rate from the final state";
  w.best_effort_metrics = {{"min_distance_m", -0.003}, {"steps", 240}};
  a.witness = w;
  a.recommendations = {"configure and verify an ASB (ASB1: full joint deceleration)"};
  r.analyses.push_back(a);
  return r;
}

// One joint, ±1 rad, ±1.5 rad/s, ±2 rad/s², δt = 0.01 s. {F_P, F_V} is proved compatible
// (u = 0 is always admissible) in ~0.1 s; adding F_A makes it incompatible (the naive bound
// of eq 18-19 with a joint that cannot stop in one step), falsified in ~0.3 s.
inline constexpr const char* kCompatibleCase = R"(ccert: 1
name: one_joint_ok
robot:
  chain:
    name: one
    joints:
      - {name: j0, link: l0, type: revolute, axis: [0, 0, 1],
         limits: {lower: -1, upper: 1, velocity: 1.5}}
control: {level: velocity, dt: 0.01, execution: exact}
limits: {position: from_urdf, velocity: from_urdf, acceleration: 2.0}
estate_constraints:
  - builtin: f_P
  - builtin: f_V
control_constraints:
  - builtin: F_P
  - builtin: F_V
initial:
  q: [0]
asb: none
)";

inline constexpr const char* kIncompatibleCase = R"(ccert: 1
name: one_joint_naive
robot:
  chain:
    name: one
    joints:
      - {name: j0, link: l0, type: revolute, axis: [0, 0, 1],
         limits: {lower: -1, upper: 1, velocity: 1.5}}
control: {level: velocity, dt: 0.01, execution: exact}
limits: {position: from_urdf, velocity: from_urdf, acceleration: 2.0}
estate_constraints:
  - builtin: f_P
  - builtin: f_V
control_constraints:
  - builtin: F_P
  - builtin: F_V
  - builtin: F_A
initial:
  q: [0]
asb: none
)";

/// A fresh, empty directory under the build tree.
inline std::string FreshDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(CCERT_BINARY_DIR) / "reports_tests" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// The names of the files in `dir`, without the report store (kReportStoreName, where the
// report names link to; report_writer_test.cc looks into it).
inline std::set<std::string> Files(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename() != kReportStoreName) names.insert(e.path().filename().string());
  return names;
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream text;
  text << f.rdbuf();
  return text.str();
}

/// Runs `command` through the shell; returns its exit status (-1 if it did not exit) and
/// its standard output in `*output`.
inline int RunCommand(const std::string& command, std::string* output) {
  output->clear();
  std::FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) return -1;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) output->append(buf.data(), n);
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace ccert::reports::testing
