#include "planner_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

#include "nadc/dds/conversions.hpp"
#include "nadc/reference/reference_lead.hpp"
#include "nadc/scenario/robot_set.hpp"

namespace nadc::planner {

namespace {

// The fleet offset of robot `id`: the translation trajectoryForRobot applies at start-up.
Eigen::Vector2d fleetOffset(const Scenario& scenario, std::uint32_t id) {
  const TrajectoryConfig own = trajectoryForRobot(scenario, id);
  return {own.origin_x_m - scenario.trajectory.origin_x_m,
          own.origin_y_m - scenario.trajectory.origin_y_m};
}

}  // namespace

PlannerApp::Robot::Robot(const Scenario& scenario, std::uint32_t robot_id)
    : id(robot_id),
      plan(trajectoryForRobot(scenario, robot_id)),
      fleet_offset_m(fleetOffset(scenario, robot_id)) {}

PlannerApp::PlannerApp(const dds::ServiceOptions& options)
    : scenario_(options.loadScenario()),
      options_(options),
      realtime_(scenario_.timing.mode == TimingMode::kRealtime),
      ids_(options.robotIds()),
      // A state per robot and step; the loop drains it every few states.
      inbox_(std::max<std::size_t>(4096, 16 * ids_.size())) {
  robots_.reserve(ids_.size());
  for (std::uint32_t id : ids_) robots_.emplace_back(scenario_, id);
  const dds::QosProfiles qos = dds::qosProfiles(realtime_);
  state_listener_ = std::make_unique<dds::TakeListener<msg::RobotState>>(
      [this](const msg::RobotState& s, const dds::fdds::SampleInfo& info) {
        if (find(s.robot_id()) == nullptr) return;
        if (!dds::isValid(s)) {
          refused_.fetch_add(1);
          return;
        }
        if (runs_.isNewRun(s.robot_id(), info)) {
          inbox_.push(dds::NewPlantRun{s.robot_id(), static_cast<long>(s.k())}, false);
        }
        inbox_.push(s, false);
      },
      qos.batched, [this] { inbox_.notify(); });
  plan_listener_ = std::make_unique<dds::TakeListener<msg::PlanRequest>>(
      [this](const msg::PlanRequest& p, const dds::fdds::SampleInfo&) {
        if (find(p.robot_id()) != nullptr) inbox_.push(p);
      });
  const std::string set = formatRobotSet(ids_);
  participant_ = std::make_unique<dds::Participant>(
      dds::resolveProfileFile(options.profile), options.domain, participantName("planner", ids_));
  auto& p = *participant_;
  auto* state_topic = dds::sampleTopicOf<msg::RobotState>(p, dds::topic::kRobotState, qos.batched);
  auto* ref_topic = dds::topicOf<msg::Reference>(p, dds::topic::kReference);
  auto* plan_topic = dds::topicOf<msg::PlanRequest>(p, dds::topic::kPlanRequest);
  dds::fdds::DataWriter* reference_writer = p.writer(ref_topic, qos.reference_writer);
  dds::requireInstances(reference_writer, qos.reference_writer, ids_.size());
  // Lockstep: the controller reads the batches, the observers the log.
  references_ = std::make_unique<dds::SampleWriter<msg::Reference>>(
      reference_writer, dds::batchWriterOf<msg::Reference>(p, dds::topic::kReference, qos),
      dds::logWriterOf<msg::Reference>(p, dds::topic::kReference, qos));
  p.reader(state_topic, qos.batched ? qos.batch_reader : qos.control_reader, state_listener_.get());
  participant_->reader(plan_topic, qos.command_reader, plan_listener_.get());
  spdlog::info("robot{} {} planner ready ({} mode, domain {})", ids_.size() == 1 ? "" : "s", set,
               realtime_ ? "realtime" : "lockstep", options.domain);
}

PlannerApp::~PlannerApp() { participant_.reset(); }

void PlannerApp::stop() {
  stopping_.store(true);
  inbox_.interrupt();
}

PlannerApp::Robot* PlannerApp::find(std::uint32_t id) {
  const auto i = robotIndex(ids_, id);
  return i ? &robots_[*i] : nullptr;
}

void PlannerApp::publish(const Robot& robot, long k) {
  const double T = scenario_.timing.T_s;
  msg::Reference r;
  r.robot_id(robot.id);
  r.k(k);
  // The same expressions as the in-process loop: t = k·T as a double product (lockstep; realtime
  // until a stop sets the plan's clock back).
  r.ref_now(dds::toMsg(robot.plan.at(robot.clock.time_s(k, T))));
  r.ref_next(dds::toMsg(robot.plan.at(robot.clock.time_s(k + 1, T))));
  r.plan_id(robot.plan.id());
  references_->write(r);
}

void PlannerApp::acceptPlan(Robot& r, const msg::PlanRequest& p) {
  const double start_s = r.clock.time_s(r.next_k, scenario_.timing.T_s);
  std::string why;
  std::optional<ActivePlan> plan;
  if (p.plan_id() == 0 || p.plan_id() <= r.plan.id()) {
    why = "plan_id must be > 0 and increasing";
  } else if (const auto spec = dds::toCore(p, why)) {
    if (auto curve = makePlanCurve(*spec, r.fleet_offset_m, why)) {
      // The join's limits: the plan's own speed and acceleration limits (ω_max: a constant
      // until the scenario has a key for it).
      const JoinLimits limits{p.speed_mps(), p.accel_mps2(), kJoinTurnRate_radps};
      plan = ActivePlan::joined(r.plan, start_s, p.plan_id(), std::move(*curve), limits, why);
    }
  }
  if (!plan) {
    spdlog::warn("robot {}: plan {} refused: {}", r.id, p.plan_id(), why);
    refused_.fetch_add(1);
    return;
  }
  r.plan = std::move(*plan);
  const double run_s = static_cast<double>(r.next_k) * scenario_.timing.T_s;
  spdlog::info("robot {}: plan {} accepted, from reference {} (t = {} s), joined in {:.2f} s{}",
               r.id, r.plan.id(), r.next_k, run_s, r.plan.joinDuration_s(),
               start_s != run_s ? fmt::format(", plan time {:.2f} s", start_s) : std::string());
}

void PlannerApp::handle(const Event& e) {
  if (const auto* p = std::get_if<msg::PlanRequest>(&e)) {
    acceptPlan(*find(p->robot_id()), *p);
    return;
  }
  if (const auto* n = std::get_if<dds::NewPlantRun>(&e)) {
    Robot& r = *find(n->robot_id);
    r.next_k = n->k;
    r.clock.reset();  // the new run's counters start again
    if (r.plan.id() != 0) r.plan.restartAt(static_cast<double>(n->k) * scenario_.timing.T_s);
    spdlog::info(
        "robot {}: new plant run from k = {}: references from there, plan {} from its start", r.id,
        n->k, r.plan.id());
    return;
  }
  const auto& s = std::get<msg::RobotState>(e);
  Robot& r = *find(s.robot_id());
  if (realtime_) {
    r.clock.onState(static_cast<long>(s.k()), s.braked_intervals(), Vec2(s.pose()[0], s.pose()[1]),
                    r.plan, scenario_.timing.T_s);
  }
  // On state k, the reference of step k + 2 (so k+1 is always already there).
  while (r.next_k <= static_cast<long>(s.k()) + kReferenceLeadSteps) publish(r, r.next_k++);
}

void PlannerApp::run() {
  const auto keep = [this] { return !stopping_.load(); };
  if (!references_->waitForReaders(options_.wait_readers, std::chrono::seconds(60), keep)) {
    if (stopping_.load()) return;
    throw dds::DdsError("not every Reference reader matched within 60 s");
  }
  for (Robot& r : robots_) {
    publish(r, 0);
    publish(r, 1);
    r.next_k = 2;
  }
  references_->flush();
  spdlog::info("robot{} {}: references 0 and 1 written, the next ones follow the states",
               ids_.size() == 1 ? "" : "s", formatRobotSet(ids_));
  std::vector<Event> events;
  while (!stopping_.load()) {
    inbox_.drain(events, std::min(std::chrono::steady_clock::now() + std::chrono::milliseconds(200),
                                  references_->logDue()));
    if (events.empty()) references_->flushAll();  // idle: the observers' log goes out
    for (const Event& e : events) handle(e);
    references_->flush();
  }
  references_->flushAll();
  for (const Robot& r : robots_) {
    spdlog::info(
        "robot {}: published references 0..{}; plan clock set on {} braked states, "
        "{:.2f} s behind the run",
        r.id, r.next_k - 1, r.clock.rejoins(), r.clock.offset_s());
  }
  spdlog::info("refused samples {}, inbox overflows {}", refused_.load(), inbox_.overflowed());
}

}  // namespace nadc::planner
