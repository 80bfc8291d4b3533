#include "planner_app.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

#include "nadc/dds/conversions.hpp"

namespace nadc::planner {

namespace {

// The fleet offset of robot `id`: the translation trajectoryForRobot applies at start-up.
Eigen::Vector2d fleetOffset(const Scenario& scenario, std::uint32_t id) {
  const TrajectoryConfig own = trajectoryForRobot(scenario, id);
  return {own.origin_x_m - scenario.trajectory.origin_x_m,
          own.origin_y_m - scenario.trajectory.origin_y_m};
}

}  // namespace

PlannerApp::PlannerApp(const dds::ServiceOptions& options)
    : scenario_(options.loadScenario()),
      options_(options),
      realtime_(scenario_.timing.mode == TimingMode::kRealtime),
      plan_(trajectoryForRobot(scenario_, options.robot_id)),
      fleet_offset_m_(fleetOffset(scenario_, options.robot_id)) {
  const std::uint32_t id = options.robot_id;
  state_listener_ = std::make_unique<dds::TakeListener<msg::RobotState>>(
      [this, id](const msg::RobotState& s, const dds::fdds::SampleInfo& info) {
        if (s.robot_id() != id) return;
        if (!dds::isValid(s)) {
          refused_.fetch_add(1);
          return;
        }
        if (runs_.isNewRun(id, info)) inbox_.push(dds::NewPlantRun{id, static_cast<long>(s.k())});
        inbox_.push(s);
      });
  plan_listener_ = std::make_unique<dds::TakeListener<msg::PlanRequest>>(
      [this, id](const msg::PlanRequest& p, const dds::fdds::SampleInfo&) {
        if (p.robot_id() == id) inbox_.push(p);
      });
  const dds::QosProfiles qos = dds::qosProfiles(realtime_);
  participant_ = std::make_unique<dds::Participant>(
      dds::resolveProfileFile(options.profile), options.domain, "planner_" + std::to_string(id));
  auto* state_topic = dds::topicOf<msg::RobotState>(*participant_, dds::topic::kRobotState);
  auto* ref_topic = dds::topicOf<msg::Reference>(*participant_, dds::topic::kReference);
  auto* plan_topic = dds::topicOf<msg::PlanRequest>(*participant_, dds::topic::kPlanRequest);
  reference_writer_ = participant_->writer(ref_topic, qos.reference_writer);
  participant_->reader(state_topic, qos.control_reader, state_listener_.get());
  participant_->reader(plan_topic, qos.command_reader, plan_listener_.get());
  spdlog::info("robot {} planner ready ({} mode, domain {})", id,
               realtime_ ? "realtime" : "lockstep", options.domain);
}

PlannerApp::~PlannerApp() { participant_.reset(); }

void PlannerApp::stop() {
  stopping_.store(true);
  inbox_.interrupt();
}

void PlannerApp::publish(long k) {
  const double T = scenario_.timing.T_s;
  msg::Reference r;
  r.robot_id(options_.robot_id);
  r.k(k);
  // The same expressions as the in-process loop: t = k·T as a double product.
  r.ref_now(dds::toMsg(plan_.at(static_cast<double>(k) * T)));
  r.ref_next(dds::toMsg(plan_.at(static_cast<double>(k + 1) * T)));
  r.plan_id(plan_.id());
  reference_writer_->write(&r);
}

void PlannerApp::acceptPlan(const msg::PlanRequest& p, long next_k) {
  const double start_s = static_cast<double>(next_k) * scenario_.timing.T_s;
  std::string why;
  std::optional<ActivePlan> plan;
  std::optional<PlanSpec> spec;
  if (p.plan_id() == 0 || p.plan_id() <= plan_.id()) {
    why = "plan_id must be > 0 and increasing";
  } else if (!(spec = dds::toCore(p, why))) {
    // why: the kind is unknown
  } else if (auto curve = makePlanCurve(*spec, fleet_offset_m_, why)) {
    // The join's limits: the plan's own speed and acceleration limits (ω_max: a constant
    // until the scenario has a key for it).
    const JoinLimits limits{p.speed_mps(), p.accel_mps2(), kJoinTurnRate_radps};
    plan = ActivePlan::joined(plan_, start_s, p.plan_id(), std::move(*curve), limits, why);
  }
  if (!plan) {
    spdlog::warn("plan {} refused: {}", p.plan_id(), why);
    refused_.fetch_add(1);
    return;
  }
  plan_ = std::move(*plan);
  spdlog::info("plan {} accepted, from reference {} (t = {} s), joined in {:.2f} s", plan_.id(),
               next_k, start_s, plan_.joinDuration_s());
}

void PlannerApp::run() {
  const auto keep = [this] { return !stopping_.load(); };
  if (!dds::waitForReaders(reference_writer_, options_.wait_readers, std::chrono::seconds(60),
                           keep)) {
    if (stopping_.load()) return;
    throw dds::DdsError("not every Reference reader matched within 60 s");
  }
  publish(0);
  publish(1);
  next_k_ = 2;
  spdlog::info("robot {}: references 0 and 1 written, the next ones follow the states",
               options_.robot_id);
  std::vector<Event> events;
  while (!stopping_.load()) {
    inbox_.drain(events, std::chrono::steady_clock::now() + std::chrono::milliseconds(200));
    for (const Event& e : events) {
      if (const auto* p = std::get_if<msg::PlanRequest>(&e)) {
        acceptPlan(*p, next_k_);
        continue;
      }
      if (const auto* n = std::get_if<dds::NewPlantRun>(&e)) {
        next_k_ = n->k;
        if (plan_.id() != 0) plan_.restartAt(static_cast<double>(n->k) * scenario_.timing.T_s);
        spdlog::info("new plant run from k = {}: references from there, plan {} from its start",
                     n->k, plan_.id());
        continue;
      }
      const auto& s = std::get<msg::RobotState>(e);
      // On state k, the reference of step k+2 (so k+1 is always already there).
      while (next_k_ <= static_cast<long>(s.k()) + 2) publish(next_k_++);
    }
  }
  spdlog::info("published references 0..{}, refused samples {}", next_k_ - 1, refused_.load());
}

}  // namespace nadc::planner
