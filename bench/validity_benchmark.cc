// The validity analysis (analyzer/validity.cc: every joint's limits and the obstacle rows) on
// the bundled cases, and its obstacle half (reachability/obstacle_validity.h) alone on every
// case with F_O or F_C rows: the sound bound (branch and bound on the links' angular speeds,
// the largest δt) and the default dense simulation with adversarial search.
// Target: < 1 s per case. Quote medians:
//   build/bench/validity_benchmark --benchmark_repetitions=10
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <stdexcept>
#include <string>

#include "analyzer/analysis.h"
#include "constraints/case_file.h"
#include "reachability/obstacle_validity.h"

namespace {

using namespace ccert;

const constraints::Case& Loaded(const std::string& file) {
  static std::map<std::string, constraints::Case> cache;
  auto it = cache.find(file);
  if (it == cache.end()) {
    auto loaded = constraints::LoadCaseFile(std::string(CCERT_SOURCE_DIR) + "/cases/" + file);
    if (!loaded.ok()) throw std::runtime_error(loaded.diagnostics.Format());
    it = cache.emplace(file, std::move(*loaded.value)).first;
  }
  return it->second;
}

void BM_ObstacleValidity(benchmark::State& state, const std::string& file) {
  const constraints::Case& c = Loaded(file);
  for (auto _ : state) benchmark::DoNotOptimize(reachability::AnalyseObstacleValidity(c));
}

// The whole validity analysis as `ccert check` runs it (joints and obstacle rows).
void BM_ValidityAnalysis(benchmark::State& state, const std::string& file) {
  const constraints::Case& c = Loaded(file);
  const analyzer::Analysis* validity = nullptr;
  for (const auto& a : analyzer::AllAnalyses())
    if (a->kind() == analyzer::AnalysisKind::kValidity) validity = a.get();
  if (validity == nullptr) throw std::runtime_error("no validity analysis");
  const analyzer::AnalysisOptions options;
  const analyzer::AnalysisContext context{
      options, std::chrono::steady_clock::time_point::max(), {}};
  for (auto _ : state) benchmark::DoNotOptimize(validity->Run(c, context));
}

// The bound alone (no sampling): what a caller pays for the sound numbers.
void BM_ObstacleValidityBoundOnly(benchmark::State& state, const std::string& file) {
  const constraints::Case& c = Loaded(file);
  reachability::ObstacleValidityOptions options;
  options.samples = 0;
  options.adversarial_steps = 0;
  options.line_scans = 0;
  for (auto _ : state) benchmark::DoNotOptimize(reachability::AnalyseObstacleValidity(c, options));
}

}  // namespace

BENCHMARK_CAPTURE(BM_ValidityAnalysis, case_study_1, std::string("01_case_study_1.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ValidityAnalysis, case_study_2_reformulated,
                  std::string("03_case_study_2_reformulated.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ValidityAnalysis, experiment_1, std::string("06_experiment_1.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ValidityAnalysis, experiment_2, std::string("07_experiment_2.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ValidityAnalysis, panda, std::string("10_panda_urdf_limits.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ValidityAnalysis, ramp_envelope,
                  std::string("13_ramp_envelope_too_small.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ObstacleValidity, case_study_1, std::string("01_case_study_1.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ObstacleValidity, case_study_3, std::string("05_case_study_3.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ObstacleValidity, experiment_2, std::string("07_experiment_2.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ObstacleValidity, experiment_3, std::string("08_experiment_3.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ObstacleValidity, planar_wall, std::string("11_planar_wall_conflict.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ObstacleValidity, planar_wall_slow, std::string("12_planar_wall_slow.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ObstacleValidityBoundOnly, experiment_2, std::string("07_experiment_2.yaml"))
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
