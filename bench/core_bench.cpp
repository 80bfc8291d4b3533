// Speed of the core: one control step, one Kalman update, one plant interval, and the whole
// 180 s paper scenario. Run: build/bin/nadc-bench-core (Google Benchmark options apply).
#include <benchmark/benchmark.h>

#include <memory>

#include "nadc/control/cautious_law.hpp"
#include "nadc/control/dynamic_controller.hpp"
#include "nadc/robot/robot_simulator.hpp"
#include "nadc/scenario/scenario.hpp"
#include "nadc/scenario/simulation.hpp"

namespace {

using namespace nadc;

// A controller state that has seen a realistic history (the first 20 s of the paper run).
struct WarmController {
  DynamicController controller;
  std::unique_ptr<ControllerState> state = std::make_unique<ControllerState>();
  std::vector<ControllerInput> inputs;

  explicit WarmController(ControllerKind kind, CovarianceForm form = CovarianceForm::kStandard,
                          ControlLaw law = ControlLaw::kCertaintyEquivalence)
      : controller([&] {
          Scenario s = paperScenario();
          s.kalman.form = form;
          s.law = law;
          return controllerConfig(s, kind);
        }()) {
    const Scenario s = paperScenario();
    controller.initialise(*state, weightSeed(s, 1));
    RobotSimulator robot(simulatorConfig(s), initialPlantState(s, 1), noiseSeed(s, 1));
    const TrajectoryConfig traj = trajectoryForRobot(s, 1);
    for (long k = 0; k < 400; ++k) {
      const Measurement m = robot.sample();
      ControllerInput in{m.pose, m.nu_radps, robot.lastApplied(),
                         sampleTrajectory(traj, k * s.timing.T_s),
                         sampleTrajectory(traj, (k + 1) * s.timing.T_s)};
      inputs.push_back(in);
      robot.advance(controller.step(*state, in).tau_Nm);
    }
  }
};

void stepBenchmark(benchmark::State& bench, ControllerKind kind, CovarianceForm form,
                   ControlLaw law = ControlLaw::kCertaintyEquivalence) {
  WarmController warm(kind, form, law);
  std::size_t i = 0;
  for (auto _ : bench) {
    // Replays recorded inputs; the state keeps learning, as in a real run.
    benchmark::DoNotOptimize(warm.controller.step(*warm.state, warm.inputs[i]));
    i = (i + 1) % warm.inputs.size();
  }
}

void BM_AdaptiveStep(benchmark::State& b) {
  stepBenchmark(b, ControllerKind::kAdaptive, CovarianceForm::kStandard);
}
void BM_AdaptiveStepJoseph(benchmark::State& b) {
  stepBenchmark(b, ControllerKind::kAdaptive, CovarianceForm::kJoseph);
}
// The cautious law (docs/MODEL.md "Cautious control") on the same inputs as BM_AdaptiveStep.
void BM_CautiousStep(benchmark::State& b) {
  stepBenchmark(b, ControllerKind::kAdaptive, CovarianceForm::kStandard, ControlLaw::kCautious);
}
void BM_NonAdaptiveStep(benchmark::State& b) {
  stepBenchmark(b, ControllerKind::kNonAdaptive, CovarianceForm::kStandard);
}

void BM_KalmanUpdate(benchmark::State& b) {
  KalmanTunerConfig config = paperScenario().kalman;
  config.form = b.range(0) ? CovarianceForm::kJoseph : CovarianceForm::kStandard;
  auto state = std::make_unique<KalmanTunerState>();
  resetKalmanState(config, WeightVector::Zero(), *state);
  const RbfNetwork net(paperScenario().rbf);
  double t = 0;
  for (auto _ : b) {
    const Regressor H{net.activations(Vec2{3 + std::sin(t), 3 + std::cos(t)}),
                      Vec2{0.01 * std::cos(t), 0.02 * std::sin(t)}};
    benchmark::DoNotOptimize(kalmanUpdate(config, H, Vec2{1.0, 2.0}, *state));
    t += 0.01;
  }
}

// The law's own part of BM_CautiousStep: cautiousModes and cautiousTorque on a learnt P.
void BM_CautiousLaw(benchmark::State& b) {
  WarmController warm(ControllerKind::kAdaptive, CovarianceForm::kStandard, ControlLaw::kCautious);
  const KalmanTunerState& kalman = warm.state->kalman;
  const RbfVector phi = RbfNetwork(paperScenario().rbf).activations(warm.inputs.back().nu_radps);
  const Vec2 f = estimatedF(kalman.w, phi);
  const Mat2 G = estimatedG(kalman.w);
  const KalmanTunerConfig process = paperScenario().kalman;
  Vec2 d{0.1, 0.05};
  for (auto _ : b) {
    benchmark::DoNotOptimize(cautiousTorque(f, G, d, cautiousModes(kalman.P, phi, process), 0.1));
    d(0) += 1e-9;
  }
}

void BM_RbfActivations(benchmark::State& b) {
  const RbfNetwork net(paperScenario().rbf);
  Vec2 x{1.0, 2.0};
  for (auto _ : b) {
    benchmark::DoNotOptimize(net.activations(x));
    x(0) += 1e-6;
  }
}

void BM_PlantInterval(benchmark::State& b) {
  const Scenario s = paperScenario();
  RobotSimulator robot(simulatorConfig(s), initialPlantState(s, 1), noiseSeed(s, 1));
  for (auto _ : b) benchmark::DoNotOptimize(robot.advance(Vec2{1.0, 0.5}));
}

void BM_PaperScenarioBothControllers(benchmark::State& b) {
  const Scenario s = paperScenario();
  for (auto _ : b) {
    benchmark::DoNotOptimize(simulate(s, ControllerKind::kAdaptive));
    benchmark::DoNotOptimize(simulate(s, ControllerKind::kNonAdaptive));
  }
  b.SetLabel("180 s simulated, both controllers");
}

BENCHMARK(BM_AdaptiveStep)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_AdaptiveStepJoseph)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_CautiousStep)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_NonAdaptiveStep)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_KalmanUpdate)->Arg(0)->Arg(1)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_CautiousLaw)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_RbfActivations)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_PlantInterval)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_PaperScenarioBothControllers)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
