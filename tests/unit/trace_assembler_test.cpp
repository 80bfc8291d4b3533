// `nadc record`'s trace assembly: samples arriving out of order within the window give the
// same file as in order, memory stays bounded, a part later than the window and the hold is
// counted, and a part late by many steps but within the hold (a lockstep run, ~1000 steps/s,
// and a writer discovered late) is still written.
#include "trace_assembler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "nadc/scenario/scenario.hpp"

namespace nadc::cli {
namespace {

using json = nlohmann::ordered_json;
using Sample = std::pair<std::string, json>;

// The four samples of step k, shaped as TopicTap's JSON.
std::vector<Sample> stepSamples(long k) {
  const double t = 0.05 * static_cast<double>(k);
  json state{{"k", k},
             {"t_s", t},
             {"true_state", {t, 0.5 * t, 0.1, 1.0, 1.1, 0.0, 0.0}},
             {"tau_applied_Nm", {0.01 * k, -0.01 * k}}};
  json ref{{"k", k},
           {"ref_now", {{"pose", {t + 0.01, 0.5 * t, 0.1}}, {"v_mps", 0.2}, {"omega_radps", 0.0}}}};
  json torque{{"k", k}, {"tau_Nm", {0.01 * k, -0.01 * k}}, {"tau_cmd_Nm", {0.02 * k, 0.0}}};
  json diag{{"k", k},         {"innovation_Nm", {0.1, -0.1}},
            {"nis", 1.5},     {"p_diag_mean", 90.0},
            {"p_trace", 9e3}, {"g1", 2.0},
            {"g2", 0.5},      {"nu_c_now_radps", {1.0, 1.1}}};
  return {{"RobotState", state},
          {"Reference", ref},
          {"WheelTorque", torque},
          {"EstimatorDiagnostics", diag}};
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Assembled {
  std::string text;
  std::uint64_t rows, incomplete;
  std::size_t max_held;
};

// Samples are received at k·T_s of their step, the newest step seen so far: T_s = 0.05 is a
// realtime run, 0.001 a lockstep one.
struct Clock {
  double T_s{0.05};
  double hold_s{1.0};
  std::size_t max_held{20000};
};

Assembled assemble(const std::vector<Sample>& samples, const std::string& name,
                   const Clock& c = {}) {
  const std::string path =
      (std::filesystem::temp_directory_path() / (name + std::to_string(::getpid()) + ".csv"))
          .string();
  Assembled r{};
  {
    TraceAssembler a(path, paperScenario().robot, 20, c.hold_s, c.max_held);
    long newest_k = 0;
    for (const auto& [topic, j] : samples) {
      newest_k = std::max(newest_k, j["k"].get<long>());
      a.add(topic, j, c.T_s * static_cast<double>(newest_k));
      r.max_held = std::max(r.max_held, a.held());
    }
    a.finish();
    r.rows = a.rows();
    r.incomplete = a.incomplete();
  }
  r.text = slurp(path);
  std::filesystem::remove(path);
  return r;
}

constexpr long kSteps = 400;

std::vector<Sample> inOrder() {
  std::vector<Sample> all;
  for (long k = 0; k < kSteps; ++k) {
    for (auto& s : stepSamples(k)) all.push_back(std::move(s));
  }
  return all;
}

TEST(TraceAssembler, InOrderGivesOneRowPerStepAndBoundedMemory) {
  const Assembled r = assemble(inOrder(), "in_order");
  EXPECT_EQ(r.rows, static_cast<std::uint64_t>(kSteps));
  EXPECT_EQ(r.incomplete, 0u);
  EXPECT_EQ(std::count(r.text.begin(), r.text.end(), '\n'), kSteps + 1);  // + header
  EXPECT_LE(r.max_held, 22u);  // window 20, the newest state and the step after it
}

TEST(TraceAssembler, ReorderingWithinTheWindowChangesNothing) {
  std::vector<Sample> shuffled = inOrder();
  std::mt19937 rng(7);
  // Each block of 5 steps (20 samples) arrives in a random order: at most 5 steps late.
  for (std::size_t i = 0; i + 20 <= shuffled.size(); i += 20) {
    std::shuffle(shuffled.begin() + static_cast<long>(i),
                 shuffled.begin() + static_cast<long>(i + 20), rng);
  }
  EXPECT_EQ(assemble(shuffled, "shuffled").text, assemble(inOrder(), "ordered").text);
}

// The samples in order, except the torque of step `k` after the state of step `after_k`
// (never, with after_k < 0).
std::vector<Sample> torqueLate(long k, long after_k) {
  std::vector<Sample> samples = inOrder();
  const auto torque = std::find_if(samples.begin(), samples.end(), [k](const Sample& s) {
    return s.first == "WheelTorque" && s.second["k"] == k;
  });
  const Sample late = *torque;
  samples.erase(torque);
  if (after_k < 0) return samples;
  const auto state = std::find_if(samples.begin(), samples.end(), [after_k](const Sample& s) {
    return s.first == "RobotState" && s.second["k"] == after_k;
  });
  samples.insert(state + 1, late);
  return samples;
}

TEST(TraceAssembler, APartLaterThanTheWindowAndTheHoldIsCountedNotWritten) {
  // Realtime: 50 steps late is 2.5 s, more than the 1 s hold (and the window of 20).
  const Assembled r = assemble(torqueLate(100, 150), "late");
  EXPECT_EQ(r.rows, static_cast<std::uint64_t>(kSteps - 1));
  EXPECT_EQ(r.incomplete, 2u);  // the step without its torque, and the torque itself
}

TEST(TraceAssembler, APartManyStepsLateWithinTheHoldIsWritten) {
  // Lockstep: 64 steps late (a restarted controller's writer discovered late) is 64 ms.
  const Clock lockstep{0.001, 1.0};
  const Assembled r = assemble(torqueLate(100, 164), "lockstep_late", lockstep);
  EXPECT_EQ(r.rows, static_cast<std::uint64_t>(kSteps));
  EXPECT_EQ(r.incomplete, 0u);
  EXPECT_EQ(r.text, assemble(inOrder(), "lockstep_ordered", lockstep).text);
  // The same at realtime steps (3.2 s late) is past the hold: given up.
  EXPECT_EQ(assemble(torqueLate(100, 164), "realtime_late").incomplete, 2u);
}

TEST(TraceAssembler, AStepThatNeverCompletesHoldsAtMostMaxHeldSteps) {
  Clock lockstep{0.001, 1.0, 60};
  const Assembled r = assemble(torqueLate(100, -1), "never", lockstep);
  EXPECT_EQ(r.rows, static_cast<std::uint64_t>(kSteps - 1));
  EXPECT_EQ(r.incomplete, 1u);
  EXPECT_LE(r.max_held, 62u);  // max_held, the newest state and the step after it
  EXPECT_GT(r.max_held, 40u);  // it did wait (the window alone holds 22)
}

}  // namespace
}  // namespace nadc::cli
