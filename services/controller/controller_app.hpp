#pragma once
// The controller service: for every robot_id it sees, one estimator state; on RobotState k
// and Reference k it runs one DynamicController step and publishes WheelTorque k and
// EstimatorDiagnostics k. Listeners only validate and queue; the loop thread steps.
#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <variant>

#include "checkpoint_store.hpp"
#include "nadc/control/dynamic_controller.hpp"
#include "nadc/dds/mailbox.hpp"
#include "nadc/dds/participant.hpp"
#include "nadc/dds/plant_runs.hpp"
#include "nadc/dds/service.hpp"
#include "nadc/dds/types.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc::controller {

struct CheckpointOptions {
  std::string dir;       ///< empty: no checkpoints
  double period_s{1.0};  ///< [s] of sim time between two checkpoints of a robot
};

class ControllerApp : public dds::Service {
 public:
  ControllerApp(const dds::ServiceOptions& options, ControllerKind kind, int torque_observers,
                const CheckpointOptions& checkpoints);
  ~ControllerApp() override;
  void run() override;
  void stop() override;

 private:
  struct Robot {
    std::unique_ptr<ControllerState> state;        ///< ~80 kB: on the heap
    std::unique_ptr<ControllerCheckpoint> resume;  ///< loaded, imported at the first step
    std::map<long, msg::Reference> references;     ///< by k, received ahead of the state
    std::optional<msg::Reference> latest_reference;
    /// States not yet answered, by k. Every one is stepped, in order, even when late: each
    /// Kalman update needs the sample right before it (ν_{k−1}, τ_{k−1} of (25)).
    std::map<long, msg::RobotState> pending;
    long last_k{-1};
    std::uint64_t missing_reference{0};
  };
  using Event = std::variant<msg::RobotState, msg::Reference, dds::NewPlantRun>;

  Robot& robot(std::uint32_t id);
  void accept(const Event& event);
  void stepWhileReady(std::uint32_t id, Robot& r);
  bool stepOnce(std::uint32_t id, Robot& r);

  Scenario scenario_;
  dds::ServiceOptions options_;
  bool realtime_;
  int torque_observers_;
  DynamicController controller_;
  std::map<std::uint32_t, Robot> robots_;
  std::unique_ptr<CheckpointStore> checkpoints_;
  long checkpoint_every_steps_{0};
  std::int64_t started_ns_;  ///< steady clock, when this controller started
  std::atomic<std::uint64_t> history_skipped_{0};
  std::atomic<bool> stopping_{false};
  dds::Mailbox<Event> inbox_{16384};
  std::atomic<std::uint64_t> refused_{0};
  dds::PlantRuns runs_;

  std::unique_ptr<dds::TakeListener<msg::RobotState>> state_listener_;
  std::unique_ptr<dds::TakeListener<msg::Reference>> reference_listener_;
  std::unique_ptr<dds::Participant> participant_;
  dds::fdds::DataWriter* torque_writer_{nullptr};
  dds::fdds::DataWriter* diagnostics_writer_{nullptr};
};

}  // namespace nadc::controller
