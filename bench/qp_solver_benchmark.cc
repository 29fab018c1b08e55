// Cost of the controller's QP (controller/qp_solver.h) on realistic problems: 6 joints,
// 30 rows (velocity limits |u| ≤ q̇_M and the acceleration band q̇ ± |q̈|δt per joint, 6 dense
// F_O-like obstacle rows), H = J_TᵀJ_T + εI for a 3-D position task (rank deficient, so ε
// matters), a desired task velocity that several rows stop. A pool of random e-states is cycled.
// The same problems through CGAL's exact QP solver give the ratio to the exact solve.
// Issue 14 asks for the QP solve alone as ratios: after the table, one line gives our solve's
// CPU time over CGAL's exact solve (Gmpzf and Exact_rational) and over the reference
// figure for dense active-set solvers of this class (1.1–2.0 µs median for 6 variables × 30
// rows), from the medians when repeated (--benchmark_repetitions=5).
#include <CGAL/Exact_rational.h>
#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "controller/qp_solver.h"

namespace ccert::controller {
namespace {

constexpr int kJoints = 6;
constexpr int kTask = 3;
constexpr int kObstacleRows = 6;
constexpr int kRows = 4 * kJoints + kObstacleRows;
constexpr double kDt = 0.002;             // [s]
constexpr double kQdMax = 1.5;            // [rad/s]
constexpr double kQddMax = 2.0;           // [rad/s²]
constexpr double kRegularisation = 1e-6;  // ε [m²/rad²]

struct Instance {
  Eigen::MatrixXd h;
  Eigen::VectorXd g;
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
};

std::vector<Instance> MakePool(int size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> speed(-kQdMax, kQdMax);
  std::uniform_real_distribution<double> slack(0.0, 0.05);
  std::normal_distribution<double> normal(0.0, 0.5);
  std::vector<Instance> pool;
  for (int k = 0; k < size; ++k) {
    Instance in;
    Eigen::MatrixXd jt(kTask, kJoints);
    for (int t = 0; t < kTask; ++t)
      for (int j = 0; j < kJoints; ++j) jt(t, j) = normal(rng);
    Eigen::VectorXd xd(kTask);
    for (int t = 0; t < kTask; ++t) xd(t) = 2.0 * normal(rng);  // [m/s]
    in.h.resize(kJoints, kJoints);
    in.g.resize(kJoints);
    TaskObjective(jt, xd, kRegularisation, in.h, in.g);
    in.a.setZero(kRows, kJoints);
    in.b.resize(kRows);
    Eigen::VectorXd qd(kJoints);
    int row = 0;
    for (int j = 0; j < kJoints; ++j, row += 4) {
      qd(j) = speed(rng);
      in.a(row, j) = 1.0;  // F_V
      in.b(row) = kQdMax;
      in.a(row + 1, j) = -1.0;
      in.b(row + 1) = kQdMax;
      in.a(row + 2, j) = 1.0;  // F_A
      in.b(row + 2) = qd(j) + kQddMax * kDt;
      in.a(row + 3, j) = -1.0;
      in.b(row + 3) = -(qd(j) - kQddMax * kDt);
    }
    for (int o = 0; o < kObstacleRows; ++o, ++row) {
      for (int j = 0; j < kJoints; ++j) in.a(row, j) = normal(rng);
      in.b(row) = in.a.row(row).dot(qd) + slack(rng);  // q̇ of the last step stays admissible
    }
    pool.push_back(std::move(in));
  }
  return pool;
}

void BM_QpSolve(benchmark::State& state) {
  const std::vector<Instance> pool = MakePool(64, 14);
  QpSolver solver(kJoints, kRows);
  Eigen::VectorXd u(kJoints);
  size_t k = 0;
  long active = 0;
  long iterations = 0;
  long solves = 0;
  for (auto _ : state) {
    const Instance& in = pool[k];
    const QpStatus status = solver.Solve(in.h, in.g, in.a, in.b, u);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(u.data());
    active += static_cast<long>(solver.active_set().size());
    iterations += solver.iterations();
    ++solves;
    k = (k + 1) % pool.size();
  }
  state.counters["active_rows"] = static_cast<double>(active) / static_cast<double>(solves);
  state.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(solves);
}
BENCHMARK(BM_QpSolve)->Unit(benchmark::kMicrosecond);

// CGAL's exact QP on the same pool (2D = H, free variables).
template <typename ExactType>
void BM_CgalExactQp(benchmark::State& state) {
  const std::vector<Instance> pool = MakePool(64, 14);
  std::vector<CGAL::Quadratic_program<double>> programs;
  for (const Instance& in : pool) {
    CGAL::Quadratic_program<double> qp(CGAL::SMALLER, false, 0.0, false, 0.0);
    for (int i = 0; i < kJoints; ++i) {
      for (int j = 0; j <= i; ++j) qp.set_d(i, j, in.h(i, j));
      qp.set_c(i, in.g(i));
    }
    for (int r = 0; r < kRows; ++r) {
      for (int j = 0; j < kJoints; ++j)
        if (in.a(r, j) != 0.0) qp.set_a(j, r, in.a(r, j));
      qp.set_b(r, in.b(r));
    }
    programs.push_back(qp);
  }
  size_t k = 0;
  for (auto _ : state) {
    const auto solution = CGAL::solve_quadratic_program(programs[k], ExactType());
    benchmark::DoNotOptimize(solution.is_optimal());
    k = (k + 1) % programs.size();
  }
}
BENCHMARK_TEMPLATE(BM_CgalExactQp, CGAL::Gmpzf)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_CgalExactQp, CGAL::Exact_rational)->Unit(benchmark::kMicrosecond);

// The console output, remembering each benchmark's CPU time per iteration [µs]: the median
// aggregate when there are repetitions, else the (last) run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  RatioReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_Color : OO_None) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.error_occurred) continue;
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (run.run_type == Run::RT_Aggregate && !median) continue;
      const std::string name = run.run_name.function_name;
      if (!median && medians_.count(name)) continue;  // a median already came
      const double us = run.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(run.time_unit);
      (median ? medians_ : times_)[name] = us * 1e6;
    }
  }

  // CPU time of `name` [µs], or a negative value when it did not run.
  double Time(const std::string& name) const {
    if (auto it = medians_.find(name); it != medians_.end()) return it->second;
    if (auto it = times_.find(name); it != times_.end()) return it->second;
    return -1.0;
  }

 private:
  std::map<std::string, double> medians_, times_;
};

void PrintRatios(const RatioReporter& reporter) {
  const double ours = reporter.Time("BM_QpSolve");
  if (ours < 0.0) return;
  std::printf("QP solve alone (%d variables x %d rows), CPU time: ours %.3g us", kJoints, kRows,
              ours);
  for (const char* exact :
       {"BM_CgalExactQp<CGAL::Gmpzf>", "BM_CgalExactQp<CGAL::Exact_rational>"}) {
    const double t = reporter.Time(exact);
    if (t > 0.0) std::printf("; ours / %s = %.3g (%.0fx faster)", exact + 3, ours / t, t / ours);
  }
  // Issue 14's reference for dense active-set solvers of this class: 1.1–2.0 µs median.
  std::printf("; ours / reference dense active-set solver (1.1-2.0 us) = %.2f-%.2f\n", ours / 2.0,
              ours / 1.1);
}

}  // namespace
}  // namespace ccert::controller

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  ccert::controller::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  ccert::controller::PrintRatios(reporter);
  benchmark::Shutdown();
  return 0;
}
