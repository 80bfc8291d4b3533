#pragma once
// The controller service: the DDS shell around ControllerCore (controller_core.hpp, the
// logic): for every robot_id it sees, one estimator state; on RobotState k and Reference k it
// runs one DynamicController step and publishes WheelTorque k and EstimatorDiagnostics k
// (lockstep: a pass's torques, then its diagnostics, as batches: batching.hpp). Listeners only
// validate and queue; the loop thread steps.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <variant>
#include <vector>

#include "checkpoint_store.hpp"
#include "controller_core.hpp"
#include "nadc/dds/batching.hpp"
#include "nadc/dds/mailbox.hpp"
#include "nadc/dds/participant.hpp"
#include "nadc/dds/plant_runs.hpp"
#include "nadc/dds/service.hpp"
#include "nadc/dds/types.hpp"
#include "nadc/scenario/robot_set.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc::controller {

/// Ownership strengths of the WheelTorque writer (EXCLUSIVE, localhost.xml): the plant applies
/// the commands of the strongest alive controller only.
inline constexpr std::int32_t kPrimaryStrength = 100;
inline constexpr std::int32_t kStandbyStrength = 50;

/// What a controller announces of itself in its participant's USER_DATA, so that the monitor
/// can name the owner of each robot: "nadc.controller strength=N host=H pid=P".
std::string controllerIdentity(std::int32_t ownership_strength);

struct CheckpointOptions {
  std::string dir;       ///< empty: no checkpoints
  double period_s{1.0};  ///< [s] of sim time between two checkpoints of a robot
};

class ControllerApp : public dds::Service {
 public:
  /// `shard`: serve only the robots of that shard (their samples are filtered by the writers).
  /// `ownership_strength`: of its WheelTorque writer; a standby's is below the primary's.
  ControllerApp(const dds::ServiceOptions& options, ControllerKind kind, int torque_observers,
                const CheckpointOptions& checkpoints, std::optional<Shard> shard = std::nullopt,
                std::int32_t ownership_strength = kPrimaryStrength, unsigned threads = 1);
  ~ControllerApp() override;
  void run() override;
  void stop() override;

 private:
  /// A RobotState with this controller's steady clock at its arrival (its age: ControllerCore).
  struct ReceivedState {
    msg::RobotState sample;
    std::int64_t received_ns;
  };
  using Event = std::variant<ReceivedState, msg::Reference, dds::NewPlantRun>;

  void accept(const Event& event);
  /// Writes a step's torque; keeps its diagnostics for publishDiagnostics.
  void publish(const StepResult& step);
  /// Writes the diagnostics of the steps published since the last call.
  void publishDiagnostics();
  void waitForReaders(std::uint32_t new_robot_id);

  Scenario scenario_;
  dds::ServiceOptions options_;
  bool realtime_;
  int torque_observers_;
  std::unique_ptr<CheckpointStore> checkpoints_;
  std::unique_ptr<ControllerCore> core_;
  std::int64_t started_ns_;  ///< steady clock, when this controller started
  std::atomic<std::uint64_t> history_skipped_{0};
  std::atomic<bool> stopping_{false};
  dds::Mailbox<Event> inbox_{16384};
  std::atomic<std::uint64_t> refused_{0};
  std::uint64_t superseded_{0};  ///< realtime steps whose torque was not sent (run thread)
  /// Diagnostics of this pass; [0, diagnostics_used_) are to be written. Kept between passes,
  /// so it stops allocating once it has held the largest pass.
  std::vector<msg::EstimatorDiagnostics> pending_diagnostics_;
  std::size_t diagnostics_used_{0};
  dds::PlantRuns runs_;

  std::unique_ptr<dds::TakeListener<msg::RobotState>> state_listener_;
  std::unique_ptr<dds::TakeListener<msg::Reference>> reference_listener_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::SampleWriter<msg::WheelTorque>> torques_;  ///< batched in lockstep
  std::unique_ptr<dds::SampleWriter<msg::EstimatorDiagnostics>> diagnostics_;
};

}  // namespace nadc::controller
