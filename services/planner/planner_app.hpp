#pragma once
// The planner service for a set of robots (--robots 1-200, or the one robot of --robot-id), with
// one participant and one Reference writer (an instance per robot; lockstep: a pass's references
// as one ReferenceBatch, batching.hpp). For each robot: Reference 0 and 1 at start, then
// Reference k+2 when it sees its RobotState k, so the controller always has the reference of
// its step (one ahead).
// Reference j carries p_r, v_r, ω_r at t_j and at t_{j+1}. A PlanRequest replaces the plan
// from the next reference it publishes: the new plan, translated by the robot's fleet offset,
// starts there with a join from where the reference is (ActivePlan), so it never jumps. A
// restarted plant (a new RobotState writer) is a new run from its first k: references from
// there, the active plan from its beginning. Realtime: while the plant brakes
// (RobotState.braked_intervals), the plan's clock is set to where the robot is on its plan
// (PlanClock), so after a stop the reference goes on from the robot. Without it the robot
// chased a plan that had run on without it, at saturated torque (15 s of stale commands on CI:
// wheel speeds of 55 rad/s, 7 m of tracking error). Lockstep keeps t = k T.
#include <atomic>
#include <memory>
#include <variant>
#include <vector>

#include "nadc/dds/batching.hpp"
#include "nadc/dds/mailbox.hpp"
#include "nadc/dds/participant.hpp"
#include "nadc/dds/plant_runs.hpp"
#include "nadc/dds/service.hpp"
#include "nadc/dds/types.hpp"
#include "nadc/reference/active_plan.hpp"
#include "nadc/reference/plan_clock.hpp"
#include "nadc/reference/plan_spec.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc::planner {

class PlannerApp : public dds::Service {
 public:
  explicit PlannerApp(const dds::ServiceOptions& options);
  ~PlannerApp() override;
  void run() override;
  void stop() override;

 private:
  using Event = std::variant<msg::RobotState, msg::PlanRequest, dds::NewPlantRun>;
  /// What the planner keeps of one robot.
  struct Robot {
    Robot(const Scenario& scenario, std::uint32_t id);
    std::uint32_t id;
    ActivePlan plan;
    Eigen::Vector2d fleet_offset_m;  ///< [m] this robot's translation (trajectoryForRobot)
    long next_k{0};                  ///< the next reference index to publish
    /// Reference j is the plan at clock.time_s(j): j·T, set back after a stop (realtime).
    PlanClock clock;
  };
  /// The robot of `id` (nullptr: another planner's).
  Robot* find(std::uint32_t id);
  void publish(const Robot& r, long k);
  void acceptPlan(Robot& r, const msg::PlanRequest& request);
  void handle(const Event& event);

  Scenario scenario_;
  dds::ServiceOptions options_;
  bool realtime_;
  std::vector<std::uint32_t> ids_;  ///< sorted; index i is robots_[i]
  std::vector<Robot> robots_;       ///< fixed after construction
  std::atomic<bool> stopping_{false};
  dds::Mailbox<Event> inbox_;
  std::atomic<std::uint64_t> refused_{0};
  dds::PlantRuns runs_;

  std::unique_ptr<dds::TakeListener<msg::RobotState>> state_listener_;
  std::unique_ptr<dds::TakeListener<msg::PlanRequest>> plan_listener_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::SampleWriter<msg::Reference>> references_;  ///< batched in lockstep
};

}  // namespace nadc::planner
