#include "reachability/joint_system.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace ccert::reachability {
namespace {

using constraints::OpCode;

int ProgramReadDims(const constraints::ProgramStore& store, const constraints::ProgramRef& p,
                    int depth) {
  int mask = 0;
  if (depth > 16) return 7;  // min_over nesting is bounded by kMaxLoopSlots; be safe
  for (int k = 0; k < p.size; ++k) {
    const constraints::Instruction& ins = store.code[static_cast<size_t>(p.begin + k)];
    switch (ins.op) {
      case OpCode::kQ:
        mask |= 1;
        break;
      case OpCode::kQd:
        mask |= 2;
        break;
      case OpCode::kQdd:
        mask |= 4;
        break;
      case OpCode::kMinOver:
        mask |= ProgramReadDims(store, store.programs[static_cast<size_t>(ins.a)], depth + 1);
        break;
      default:
        break;
    }
  }
  return mask;
}

}  // namespace

const char* StateDimName(int dim) {
  switch (dim) {
    case 0:
      return "q";
    case 1:
      return "qd";
    default:
      return "qdd";
  }
}

int JointSystem::num_tracked() const {
  return static_cast<int>(std::count(tracked.begin(), tracked.end(), true));
}

bool JointSystem::HasFiniteDomain() const {
  for (int d = 0; d < kNumStateDims; ++d) {
    if (!tracked[static_cast<size_t>(d)]) continue;
    const Interval& x = domain[static_cast<size_t>(d)];
    if (!std::isfinite(x.lower()) || !std::isfinite(x.upper())) return false;
  }
  return true;
}

int RowReadDims(const constraints::ConstraintSet& set, int row) {
  const constraints::RowProgram& p = set.row_programs()[static_cast<size_t>(row)];
  int mask = ProgramReadDims(set.store(), p.b, 0);
  if (p.guard.size > 0) mask |= ProgramReadDims(set.store(), p.guard, 0);
  for (int c = p.coefficient_begin; c < p.coefficient_end; ++c) {
    const constraints::RowCoefficient& co = set.coefficients()[static_cast<size_t>(c)];
    if (!co.is_constant) mask |= ProgramReadDims(set.store(), co.program, 0);
  }
  return mask;
}

JointExtraction ExtractJointSystems(const constraints::ConstraintSet& set,
                                    const constraints::EStateSchema& schema) {
  JointExtraction out;
  const int n = schema.num_joints();
  out.joints.resize(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    JointSystem& s = out.joints[static_cast<size_t>(j)];
    s.joint = j;
    s.joint_name = schema.joint_names[static_cast<size_t>(j)];
    s.dt = schema.dt;
    const constraints::JointParameters& lim = schema.joint_limits[static_cast<size_t>(j)];
    s.limit_lower = {lim.q_min, lim.qd_min, lim.qdd_min};
    s.limit_upper = {lim.q_max, lim.qd_max, lim.qdd_max};
    for (size_t d = 0; d < kNumStateDims; ++d) {
      const double lo = s.limit_lower[d], hi = s.limit_upper[d];
      if (std::isfinite(lo) && std::isfinite(hi) && lo <= hi) {
        const double slack = kDomainSlack * std::max(hi - lo, 1e-3);
        s.domain[d] = Interval(lo - slack, hi + slack);
      } else {
        s.domain[d] = Interval::Entire();
      }
    }
  }
  const auto& rows = set.rows();
  for (int r = 0; r < set.num_rows(); ++r) {
    const constraints::RowInfo& info = rows[static_cast<size_t>(r)];
    if (info.reads_geometry) {
      out.coupled.push_back({r, "reads geometry (distance or J_AB)"});
      continue;
    }
    std::set<int> joints(info.u_joints.begin(), info.u_joints.end());
    joints.insert(info.state_joints.begin(), info.state_joints.end());
    if (joints.size() > 1) {
      std::string reason = "couples joints";
      for (int j : joints) reason += " " + schema.joint_names[static_cast<size_t>(j)];
      out.coupled.push_back({r, reason});
      continue;
    }
    const int mask = RowReadDims(set, r);
    auto add = [&](JointSystem& s) {
      s.rows.push_back(r);
      for (int d = 0; d < kNumStateDims; ++d)
        if (mask & (1 << d)) s.tracked[static_cast<size_t>(d)] = true;
      if (s.tracked[2]) s.tracked[1] = true;
    };
    if (joints.empty()) {
      for (JointSystem& s : out.joints) add(s);
    } else {
      add(out.joints[static_cast<size_t>(*joints.begin())]);
    }
  }
  return out;
}

AdmissibleInterval PointAdmissibleInterval(const JointSystem& system,
                                           const std::vector<JointRowValue<double>>& rows) {
  AdmissibleInterval out;
  for (size_t k = 0; k < rows.size(); ++k) {
    const JointRowValue<double>& v = rows[k];
    if (v.active == constraints::Truth::kFalse) continue;
    const int r = system.rows[k];
    if (v.a > 0.0) {
      const double bound = v.b / v.a;
      if (bound < out.upper || out.upper_row < 0) {
        if (bound < out.upper) out.upper = bound;
        if (bound <= out.upper) out.upper_row = r;
      }
    } else if (v.a < 0.0) {
      const double bound = v.b / v.a;
      if (bound > out.lower || out.lower_row < 0) {
        if (bound > out.lower) out.lower = bound;
        if (bound >= out.lower) out.lower_row = r;
      }
    } else if (!(v.b >= 0.0)) {
      out.violated_constant_row = r;
    }
  }
  return out;
}

}  // namespace ccert::reachability
