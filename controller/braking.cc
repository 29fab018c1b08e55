#include "controller/braking.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ccert::controller {

double BrakingStep(double v, double e_down, double e_up) {
  if (v >= e_down) return v - e_down;
  if (v <= -e_up) return v + e_up;
  return 0.0;
}

BrakingProfile::BrakingProfile(int num_joints)
    : q0_(static_cast<size_t>(num_joints), 0.0),
      speed_(static_cast<size_t>(num_joints), 0.0),
      sign_(static_cast<size_t>(num_joints), 0.0),
      e_(static_cast<size_t>(num_joints), 1.0),
      stop_(static_cast<size_t>(num_joints), 0) {}

void BrakingProfile::Reset(std::span<const double> q0, std::span<const double> v0,
                           std::span<const double> e_down, std::span<const double> e_up, double dt,
                           constraints::ExecutionModel execution) noexcept {
  dt_ = dt;
  ramp_ = execution == constraints::ExecutionModel::kLinearRamp;
  stop_all_ = 0;
  for (size_t j = 0; j < q0_.size(); ++j) {
    q0_[j] = q0[j];
    speed_[j] = std::abs(v0[j]);
    sign_[j] = v0[j] > 0.0 ? 1.0 : (v0[j] < 0.0 ? -1.0 : 0.0);
    e_[j] = v0[j] >= 0.0 ? e_down[j] : e_up[j];
    // Smallest i with speed − i·e ≤ 0, evaluated exactly as Velocity() evaluates it.
    int i = static_cast<int>(std::ceil(speed_[j] / e_[j]));
    while (i > 0 && speed_[j] - (i - 1) * e_[j] <= 0.0) --i;
    while (speed_[j] - i * e_[j] > 0.0) ++i;
    stop_[j] = i;
    stop_all_ = std::max(stop_all_, i);
  }
}

double BrakingProfile::Velocity(int j, int i) const {
  const size_t k = static_cast<size_t>(j);
  return sign_[k] * std::max(speed_[k] - i * e_[k], 0.0);
}

double BrakingProfile::Position(int j, int i) const {
  const size_t k = static_cast<size_t>(j);
  // Σ_{k=1}^{m} (speed − k e) over the steps that still move, m = min(i, stop − 1).
  const double m = std::max(0, std::min(i, stop_[k] - 1));
  double travelled = m * speed_[k] - e_[k] * m * (m + 1.0) / 2.0;
  if (ramp_) travelled += (speed_[k] - std::abs(Velocity(j, i))) / 2.0;
  return q0_[k] + sign_[k] * dt_ * travelled;
}

double BrakingProfile::Acceleration(int j, int i) const {
  return (Velocity(j, i) - Velocity(j, i - 1)) / dt_;
}

std::vector<double> LeverArms(const model::CollisionScene& scene, int link) {
  return model::LinkLeverArms(scene, link);
}

double PeriodPathLength(double v0, double v1, double dt, constraints::ExecutionModel execution) {
  if (execution != constraints::ExecutionModel::kLinearRamp) return std::abs(v1) * dt;
  if ((v0 >= 0.0) == (v1 >= 0.0) || v0 == 0.0 || v1 == 0.0) return std::abs(v0 + v1) * dt / 2.0;
  return (v0 * v0 + v1 * v1) * dt / (2.0 * (std::abs(v0) + std::abs(v1)));
}

}  // namespace ccert::controller
