// `initial:` (the initial e-state box, checked against the limits) and `asb:` (the
// Alternative Safe Behaviour and the F_C damper) of a case file.
#include <cmath>

#include "constraints/internal/case_loader.h"

namespace ccert::constraints::internal {

using model::JoinNames;
using model::Quoted;

bool CaseLoader::ReadInitial(const Value& value, Case* out) {
  const MapReader map(source_, value, {"q", "qd", "qdd"});
  if (!map.ok()) return false;
  const int n = out->robot.num_dofs();
  InitialSet& initial = out->initial;
  initial.where = source_.Where(value.mark);
  const std::string reason = " (one per active joint: " + JoinNames(out->schema.joint_names) + ")";
  bool ok = true;
  auto read = [&](const char* key, Eigen::VectorXd* min, Eigen::VectorXd* max, bool required,
                  LimitKind kind) {
    const LimitKindInfo& limit = LimitInfo(kind);
    *min = Eigen::VectorXd::Zero(n);
    *max = Eigen::VectorXd::Zero(n);
    std::optional<Value> entry = required ? map.Required(key) : map.Optional(key);
    if (!entry) return !required;
    std::vector<double> lo, hi;
    std::vector<Value> lo_items, hi_items;
    if (entry->node.IsMap()) {
      const MapReader box(source_, *entry, {"min", "max"});
      std::optional<Value> min_value = box.Required("min");
      std::optional<Value> max_value = box.Required("max");
      auto a = min_value ? ReadNumbers(source_, *min_value, n, reason) : std::nullopt;
      auto b = max_value ? ReadNumbers(source_, *max_value, n, reason) : std::nullopt;
      if (!a || !b) return false;
      lo = *a;
      hi = *b;
      lo_items = *ReadSequence(source_, *min_value);
      hi_items = *ReadSequence(source_, *max_value);
    } else {
      auto a = ReadNumbers(source_, *entry, n, reason);
      if (!a) return false;
      lo = hi = *a;
      lo_items = hi_items = *ReadSequence(source_, *entry);
    }
    bool all = true;
    for (int i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(i);
      if (lo[k] > hi[k]) {
        Error(lo_items[k], lo_items[k].path + " = " + model::FormatShortest(lo[k]) + " is above " +
                               hi_items[k].path + " = " + model::FormatShortest(hi[k]));
        all = false;
        continue;
      }
      (*min)[i] = lo[k];
      (*max)[i] = hi[k];
      if (!limits_ok_) continue;
      const JointParameters& p = out->schema.joint_limits[k];
      const double l = p.*limit.min;
      const double u = p.*limit.max;
      for (const auto& [x, item] : {std::pair{lo[k], lo_items[k]}, std::pair{hi[k], hi_items[k]}}) {
        if (x < l || x > u) {
          Error(item, item.path + " = " + model::FormatShortest(x) + " is outside the " +
                          limit.key + " limits [" + model::FormatShortest(l) + ", " +
                          model::FormatShortest(u) + "] of joint " +
                          Quoted(out->schema.joint_names[k]));
          all = false;
          break;
        }
      }
    }
    return all;
  };
  ok = read("q", &initial.q_min, &initial.q_max, true, LimitKind::kPosition) && ok;
  ok = read("qd", &initial.qd_min, &initial.qd_max, false, LimitKind::kVelocity) && ok;
  ok = read("qdd", &initial.qdd_min, &initial.qdd_max, false, LimitKind::kAcceleration) && ok;
  if (ok && limits_ok_) WarnInevitableViolation(map, *out);
  return ok;
}

namespace {

// The least distance a joint moving at v > 0 travels before it stands still in the discrete
// model (q(k+1) = q(k) + u δt, u = q̇(k+1), |u − q̇(k)| <= a δt): the steps
// v − a δt, v − 2 a δt, … while they are positive [rad].
double DiscreteBrakingDistance(double v, double a, double dt) {
  const double step = a * dt;
  const double m = std::ceil(v / step) - 1.0;  // the positive steps
  if (!(m > 0.0)) return 0.0;
  return dt * (m * v - step * m * (m + 1.0) / 2.0);
}

}  // namespace

void CaseLoader::WarnInevitableViolation(const MapReader& initial, const Case& c) const {
  const std::optional<Value> qd = initial.Optional("qd");
  if (!qd || !(c.control.dt > 0.0)) return;
  const InitialSet& x = c.initial;
  for (int i = 0; i < c.robot.num_dofs(); ++i) {
    const JointParameters& p = c.schema.joint_limits[static_cast<size_t>(i)];
    if (!p.has_position || !p.has_acceleration) continue;
    // The worst corner of the box towards each limit.
    struct Side {
      double sign;  // +1 towards q_max, −1 towards q_min
      double v, room, a, q, limit;
      const char* name;
    };
    const Side sides[] = {
        {1.0, x.qd_max[i], p.q_max - x.q_max[i], -p.qdd_min, x.q_max[i], p.q_max, "q_max"},
        {-1.0, -x.qd_min[i], x.q_min[i] - p.q_min, p.qdd_max, x.q_min[i], p.q_min, "q_min"}};
    for (const Side& side : sides) {
      if (!(side.v > 0.0) || !(side.a > 0.0)) continue;
      const double needs = DiscreteBrakingDistance(side.v, side.a, c.control.dt);
      if (needs <= side.room) continue;
      source_.Warning(qd->mark, "initial: joint " +
                                    Quoted(c.schema.joint_names[static_cast<size_t>(i)]) +
                                    " cannot stop before its position limit from q̇ = " +
                                    model::FormatShortest(side.sign * side.v) +
                                    " [rad/s]: braking at " + model::FormatShortest(side.a) +
                                    " [rad/s²] it needs " + model::FormatNineDigits(needs) +
                                    " [rad], it has " + model::FormatNineDigits(side.room) +
                                    " [rad] (q = " + model::FormatShortest(side.q) + ", " +
                                    side.name + " = " + model::FormatShortest(side.limit) +
                                    "): every run from there violates the limit");
    }
  }
}

std::optional<DamperParameters> CaseLoader::ReadDamper(const Value& value) {
  const MapReader map(source_, value, {"a", "d_s", "d_i"});
  if (!map.ok()) return std::nullopt;
  DamperParameters out;
  out.where = source_.Where(value.mark);
  std::optional<Value> a = map.Required("a");
  std::optional<Value> d_s = map.Required("d_s");
  std::optional<Value> d_i = map.Required("d_i");
  double ra = 0.0, rs = 0.0, ri = 0.0;
  const bool a_ok = internal::ReadNumberTo(source_, a, &ra);
  const bool s_ok = internal::ReadNumberTo(source_, d_s, &rs);
  const bool i_ok = internal::ReadNumberTo(source_, d_i, &ri);
  if (!a_ok || !s_ok || !i_ok) return std::nullopt;
  const double* va = &ra;
  const double* vs = &rs;
  const double* vi = &ri;
  bool ok = true;
  if (*va <= 0.0) {
    Error(*a, a->path + " must be > 0 [m/s], got " + model::FormatShortest(*va));
    ok = false;
  }
  if (*vs < 0.0) {
    Error(*d_s, d_s->path + " must be >= 0 [m], got " + model::FormatShortest(*vs));
    ok = false;
  }
  if (*vi <= *vs) {
    Error(*d_i, d_i->path + " must be > d_s = " + model::FormatShortest(*vs) + " [m], got " +
                    model::FormatShortest(*vi));
    ok = false;
  }
  if (!ok) return std::nullopt;
  out.a = *va;
  out.d_s = *vs;
  out.d_i = *vi;
  return out;
}

std::optional<AsbSettings> CaseLoader::ReadAsb(const Value& value) {
  AsbSettings out;
  out.where = source_.Where(value.mark);
  const auto read_kind = [&](const Value& kind) {
    return ReadEnum(source_, kind, {AsbKind::kNone, AsbKind::kMaxDeceleration, AsbKind::kMixable},
                    AsbKindName);
  };
  if (!value.node.IsMap()) {
    if (!Store(read_kind(value), &out.kind)) return std::nullopt;
    if (out.kind == AsbKind::kMixable) {
      Error(value, "asb: mixable needs alpha; write asb: {kind: mixable, alpha: ...}");
      return std::nullopt;
    }
    return out;
  }
  const MapReader map(source_, value, {"kind", "prediction_factor", "alpha", "damper"});
  std::optional<Value> kind_value = map.Required("kind");
  if (!kind_value) return std::nullopt;
  if (!Store(read_kind(*kind_value), &out.kind)) return std::nullopt;
  bool ok = true;
  auto factor = [&](const char* key, double* target) {
    std::optional<Value> v = map.Optional(key);
    if (!v) return;
    auto number = ReadNumber(source_, *v);
    if (!number) {
      ok = false;
      return;
    }
    if (*number <= 0.0 || *number > 1.0) {
      Error(*v, v->path + " must be in (0, 1], got " + model::FormatShortest(*number));
      ok = false;
      return;
    }
    *target = *number;
  };
  if (out.kind == AsbKind::kNone) {
    if (auto v = map.Optional("prediction_factor")) {
      Error(*v, "asb.prediction_factor applies to max_deceleration and mixable, not none");
      ok = false;
    }
  }
  factor("prediction_factor", &out.prediction_factor);
  if (out.kind == AsbKind::kMixable) {
    if (map.Required("alpha")) {
      factor("alpha", &out.alpha);
    } else {
      ok = false;
    }
  } else if (auto v = map.Optional("alpha")) {
    Error(*v,
          "asb.alpha applies to mixable (ASB2) only, not " + std::string(AsbKindName(out.kind)));
    ok = false;
  }
  if (auto damper = map.Optional("damper")) {
    out.damper = ReadDamper(*damper);
    ok = ok && out.damper.has_value();
  }
  if (!ok) return std::nullopt;
  return out;
}

}  // namespace ccert::constraints::internal
