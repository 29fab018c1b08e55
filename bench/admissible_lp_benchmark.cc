// Cost of the admissible-set emptiness checks of reachability/admissible_lp.h on realistic
// rows: 6 joints, 30 rows (naive F_P and F_A per joint, 6 dense F_O-like obstacle rows),
// |u| ≤ q̇_M. A pool of random e-states mixes empty and non-empty admissible sets.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "reachability/admissible_lp.h"

namespace ccert::reachability {
namespace {

constexpr int kJoints = 6;
constexpr int kObstacleRows = 6;
constexpr int kRows = 4 * kJoints + kObstacleRows;
constexpr double kDt = 0.01;     // [s]
constexpr double kQMax = 1.0;    // [rad]
constexpr double kQdMax = 1.5;   // [rad/s]
constexpr double kQddMax = 2.0;  // [rad/s²]

struct Instance {
  std::vector<double> a;
  std::vector<double> b;
  AdmissibleRowsView View() const { return AdmissibleRowsView{kJoints, a, b, {}}; }
};

// F_P: (q_m − q)/δt ≤ u ≤ (q_M − q)/δt; F_A: q̇ − |q̈|δt ≤ u ≤ q̇ + |q̈|δt; obstacle rows
// J u ≤ J q̇ + s with s [rad/s] drawn so that roughly a third of the sets are empty.
std::vector<Instance> MakePool(int size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> position(-kQMax, kQMax);
  std::uniform_real_distribution<double> speed(-kQdMax, kQdMax);
  std::uniform_real_distribution<double> slack(-0.06, 0.4);
  std::normal_distribution<double> jacobian(0.0, 0.5);
  std::vector<Instance> pool;
  for (int k = 0; k < size; ++k) {
    Instance in;
    in.a.assign(static_cast<size_t>(kRows * kJoints), 0.0);
    std::vector<double> qd(kJoints);
    int row = 0;
    auto set = [&](int r, int j, double v) { in.a[static_cast<size_t>(r * kJoints + j)] = v; };
    for (int j = 0; j < kJoints; ++j) {
      const double q = position(rng);
      qd[static_cast<size_t>(j)] = speed(rng);
      set(row, j, 1.0);
      in.b.push_back((kQMax - q) / kDt);
      set(++row, j, -1.0);
      in.b.push_back(-(-kQMax - q) / kDt);
      set(++row, j, 1.0);
      in.b.push_back(qd[static_cast<size_t>(j)] + kQddMax * kDt);
      set(++row, j, -1.0);
      in.b.push_back(-(qd[static_cast<size_t>(j)] - kQddMax * kDt));
      ++row;
    }
    for (int o = 0; o < kObstacleRows; ++o, ++row) {
      double jqd = 0.0;
      for (int j = 0; j < kJoints; ++j) {
        const double v = jacobian(rng);
        set(row, j, v);
        jqd += v * qd[static_cast<size_t>(j)];
      }
      in.b.push_back(jqd + slack(rng));
    }
    pool.push_back(std::move(in));
  }
  return pool;
}

const LpBounds& Bounds() {
  static const LpBounds bounds{std::vector<double>(kJoints, kQdMax), 1e3};
  return bounds;
}

void BM_ChebyshevMargin(benchmark::State& state) {
  const std::vector<Instance> pool = MakePool(1024, 2026);
  LpWorkspace workspace(kJoints, kRows);
  size_t k = 0;
  long empty = 0, checks = 0, pivots = 0, trouble = 0;
  for (auto _ : state) {
    const FastLpResult r = ChebyshevMargin(pool[k].View(), Bounds(), &workspace);
    benchmark::DoNotOptimize(r.margin);
    empty += r.empty() ? 1 : 0;
    trouble += r.status == FastLpStatus::kNumericalTrouble ? 1 : 0;
    pivots += r.iterations;
    ++checks;
    k = (k + 1) % pool.size();
  }
  state.SetItemsProcessed(checks);
  state.counters["empty_fraction"] = static_cast<double>(empty) / static_cast<double>(checks);
  state.counters["pivots"] = static_cast<double>(pivots) / static_cast<double>(checks);
  state.counters["trouble"] = static_cast<double>(trouble);
}
BENCHMARK(BM_ChebyshevMargin);

// Exact check on the sets the fast check finds non-empty (arg 0) or empty (arg 1, includes
// the deletion filter that makes the conflict minimal).
void BM_ExactEmptiness(benchmark::State& state) {
  const bool want_empty = state.range(0) == 1;
  std::vector<Instance> pool;
  LpWorkspace workspace(kJoints, kRows);
  for (Instance& in : MakePool(256, 7))
    if (ChebyshevMargin(in.View(), Bounds(), &workspace).empty() == want_empty)
      pool.push_back(std::move(in));
  size_t k = 0;
  long solves = 0, checks = 0;
  for (auto _ : state) {
    const ExactLpResult r = ExactEmptiness(pool[k].View(), Bounds());
    benchmark::DoNotOptimize(r.empty);
    solves += r.exact_solves;
    ++checks;
    k = (k + 1) % pool.size();
  }
  state.SetItemsProcessed(checks);
  state.counters["solves"] = static_cast<double>(solves) / static_cast<double>(checks);
}
BENCHMARK(BM_ExactEmptiness)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ccert::reachability

BENCHMARK_MAIN();
