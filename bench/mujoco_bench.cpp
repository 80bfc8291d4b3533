// Speed of the MuJoCo plant engine (plant_sim/mujoco): one physics step, one sampling interval
// (T = 50 ms: 50 steps of 1 ms), against the analytic plant's interval (50 RK4 substeps).
// Run: build/bin/nadc-bench-mujoco (Google Benchmark options apply).
#include <benchmark/benchmark.h>

#include "nadc/mujoco/plant_engine_factory.hpp"
#include "nadc/scenario/scenario.hpp"

namespace {

using namespace nadc;

Scenario scenario(PlantEngineKind kind) {
  Scenario s = paperScenario();
  s.plant.kind = kind;
  return s;
}

/// A robot driving a gentle turn, so that the contacts and the wheels are busy.
void interval(benchmark::State& state, PlantEngineKind kind, double T_s) {
  const Scenario s = scenario(kind);
  auto plant = mujoco::makePlantEngine(s, 1);
  const Vec2 tau{3.0, 2.0};
  for (auto _ : state) {
    plant->advance(tau, T_s);
    benchmark::DoNotOptimize(plant->state());
  }
  state.SetLabel(kind == PlantEngineKind::kMujoco ? "mujoco" : "model");
}

void BM_MujocoPhysicsStep(benchmark::State& state) {
  interval(state, PlantEngineKind::kMujoco, 0.001);
}
void BM_MujocoInterval(benchmark::State& state) { interval(state, PlantEngineKind::kMujoco, 0.05); }
void BM_AnalyticInterval(benchmark::State& state) {
  interval(state, PlantEngineKind::kModel, 0.05);
}
BENCHMARK(BM_MujocoPhysicsStep);
BENCHMARK(BM_MujocoInterval);
BENCHMARK(BM_AnalyticInterval);

}  // namespace

BENCHMARK_MAIN();
