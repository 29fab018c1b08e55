// The obstacle half of the validity analysis (reachability/obstacle_validity.h) on every
// bundled case with F_O or F_C rows: the sound bound (branch and bound on the links' angular
// speeds, the largest δt) and the default dense simulation with adversarial search.
// Target: < 1 s per case. Quote medians:
//   build/bench/validity_benchmark --benchmark_repetitions=10
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <map>
#include <stdexcept>
#include <string>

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

// The bound alone (no sampling): what a caller pays for the sound numbers.
void BM_ObstacleValidityBoundOnly(benchmark::State& state, const std::string& file) {
  const constraints::Case& c = Loaded(file);
  reachability::ObstacleValidityOptions options;
  options.samples = 0;
  options.adversarial_steps = 0;
  for (auto _ : state) benchmark::DoNotOptimize(reachability::AnalyseObstacleValidity(c, options));
}

}  // namespace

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
