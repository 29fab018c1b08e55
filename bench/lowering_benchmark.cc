// Lowering cost of the paper's 6-DOF case with obstacles: {F_P', F_V, F_A, F_O} over 6 joints
// and 10 (link, obstacle) pairs (46 rows), in double (controller, search) and in intervals
// (branch-and-bound). Run from a Release/RelWithDebInfo build:
//   lowering_benchmark --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "constraints/constraint_set.h"
#include "reachability/interval.h"

namespace {

using namespace ccert::constraints;  // NOLINT(build/namespaces): benchmark file
using ccert::reachability::Interval;

constexpr int kJoints = 6;

ConstraintSet PaperCase() {
  EStateSchema s;
  for (int i = 0; i < kJoints; ++i) {
    s.joint_names.push_back("j" + std::to_string(i + 1));
    JointParameters p;
    p.q_min = -1, p.q_max = 1, p.qd_min = -1.5, p.qd_max = 1.5, p.qdd_min = -2, p.qdd_max = 2;
    p.has_position = p.has_velocity = p.has_acceleration = true;
    s.joint_limits.push_back(p);
  }
  s.dt = 0.002;
  s.link_names = {"link2", "link3", "link4", "link5", "link6"};
  s.obstacle_names = {"wheel", "wall"};
  for (int l = 0; l < 5; ++l)
    for (int o = 0; o < 2; ++o) s.pairs.push_back({l, o});
  std::vector<ConstraintSpec> control;
  for (const char* b : {"F_P'", "F_V", "F_A", "F_O"}) {
    ConstraintSpec spec;
    spec.builtin = b;
    control.push_back(spec);
  }
  return *CompileConstraints(s, control, {}).value;
}

template <typename T>
struct State {
  std::vector<T> q, qd, qdd, d, jab;
  EStateView<T> View() const { return {q, qd, qdd, d, jab}; }
};

State<double> RandomState(int pairs) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  State<double> s;
  for (int i = 0; i < kJoints; ++i)
    s.q.push_back(u(rng)), s.qd.push_back(u(rng)), s.qdd.push_back(u(rng));
  for (int p = 0; p < pairs; ++p) s.d.push_back(0.1 + std::abs(u(rng)));
  for (int k = 0; k < pairs * kJoints; ++k) s.jab.push_back(u(rng));
  return s;
}

void BM_LowerPaperCaseDouble(benchmark::State& state) {
  const ConstraintSet set = PaperCase();
  const State<double> s = RandomState(set.num_pairs());
  ControlRows<double> rows = MakeControlRows<double>(set);
  for (auto _ : state) {
    LowerControlConstraints(set, s.View(), &rows);
    benchmark::DoNotOptimize(rows.b.data());
    benchmark::ClobberMemory();
  }
  state.counters["rows"] = set.num_rows();
}
BENCHMARK(BM_LowerPaperCaseDouble);

void BM_LowerPaperCaseInterval(benchmark::State& state) {
  const ConstraintSet set = PaperCase();
  const State<double> p = RandomState(set.num_pairs());
  State<Interval> s;
  const auto widen = [](const std::vector<double>& v, std::vector<Interval>* out) {
    for (double x : v) out->push_back(Interval(x - 1e-3, x + 1e-3));
  };
  widen(p.q, &s.q), widen(p.qd, &s.qd), widen(p.qdd, &s.qdd), widen(p.d, &s.d),
      widen(p.jab, &s.jab);
  ControlRows<Interval> rows = MakeControlRows<Interval>(set);
  for (auto _ : state) {
    LowerControlConstraints(set, s.View(), &rows);
    benchmark::DoNotOptimize(rows.b.data());
    benchmark::ClobberMemory();
  }
  state.counters["rows"] = set.num_rows();
}
BENCHMARK(BM_LowerPaperCaseInterval);

}  // namespace

BENCHMARK_MAIN();
