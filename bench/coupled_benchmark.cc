// The coupled analysis' costs: evaluating every row of case study 3 (6 joints, 42 rows, six
// (link, obstacle) pairs: kinematics, distances, J_AB, the DSL) and its fast emptiness check
// at one state, the zero-control proof of case study 1, and falsifying case study 3 (approach
// runs until a replayed, exactly confirmed path). Quote medians:
//   build/bench/coupled_benchmark --benchmark_repetitions=10
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <map>
#include <stdexcept>
#include <string>

#include "constraints/case_file.h"
#include "constraints/robot_evaluator.h"
#include "reachability/admissible_lp.h"
#include "reachability/coupled_search.h"
#include "reachability/zero_control_proof.h"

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

// One e-state of case study 3 on its way to the block, then the fast LP on its rows.
void BM_EvaluateRowsAndMargin(benchmark::State& state) {
  const constraints::Case& c = Loaded("05_case_study_3.yaml");
  auto e = constraints::RobotEvaluator::Create(c);
  reachability::LpWorkspace ws(c.schema.num_joints(), c.constraints.num_rows());
  const reachability::LpBounds bounds = reachability::CoupledLpBounds(c.schema.num_joints());
  constraints::RobotState s{{0.1, -0.2, 0.3, 0.0, 0.2, 0.0},
                            {0.5, -0.8, 0.4, 0.1, 0.2, 0.0},
                            {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}};
  for (auto _ : state) {
    e.value->Evaluate(s);
    benchmark::DoNotOptimize(
        reachability::ChebyshevMargin(reachability::ViewOf(e.value->rows()), bounds, &ws));
  }
}
BENCHMARK(BM_EvaluateRowsAndMargin)->Unit(benchmark::kMicrosecond);

void BM_ZeroControlProofCaseStudy1(benchmark::State& state) {
  const constraints::Case& c = Loaded("01_case_study_1.yaml");
  for (auto _ : state)
    benchmark::DoNotOptimize(reachability::ProveZeroControl(c.constraints, c.schema, 4096));
}
BENCHMARK(BM_ZeroControlProofCaseStudy1)->Unit(benchmark::kMicrosecond);

void BM_FalsifyCaseStudy3(benchmark::State& state) {
  const constraints::Case& c = Loaded("05_case_study_3.yaml");
  auto e = constraints::RobotEvaluator::Create(c);
  for (auto _ : state) {
    const reachability::CoupledSearchResult r =
        reachability::SearchCoupledWitness(&*e.value, reachability::CoupledSearchOptions{});
    if (!r.found) state.SkipWithError("no witness");
    benchmark::DoNotOptimize(r.witness.controls.size());
  }
}
BENCHMARK(BM_FalsifyCaseStudy3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
