#pragma once
// The simulated robot service: the DDS shell around one PlantLoop per robot (plant_loop.hpp,
// the logic). One process simulates a set of robots (--robots 1-200, or the one robot of
// --robot-id) with one participant and one writer per topic (an instance per robot; lockstep:
// and a batch writer, batching.hpp); each robot has its own scenario offset, noise stream,
// disturbances, k and gate.
// Lockstep: the plant is each robot's clock — it publishes RobotState k of a robot and
// integrates k → k+1 only after that robot's WheelTorque k arrived (the robots advance
// independently; the states of one pass go out as one batch, batching.hpp). Realtime: every T on
// the wall clock it samples every robot and integrates each with its newest torque as its command
// gate allows (zero torque, counted, when the newest command is older than timing.deadline_s). An
// operator's GateRequest (E-stop, clear) goes to the robot's gate at its next interval; GateStatus
// reports the gate's level.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "nadc/dds/batching.hpp"
#include "nadc/dds/mailbox.hpp"
#include "nadc/dds/participant.hpp"
#include "nadc/dds/service.hpp"
#include "nadc/dds/types.hpp"
#include "nadc/scenario/scenario.hpp"
#include "plant_claim.hpp"
#include "plant_loop.hpp"

namespace nadc::plant {

class PlantApp : public dds::Service {
 public:
  explicit PlantApp(const dds::ServiceOptions& options);
  ~PlantApp() override;
  void run() override;
  void stop() override;

 private:
  using Clock = std::chrono::steady_clock;

  /// One simulated robot and what the shell keeps of it.
  struct Robot {
    Robot(const Scenario& scenario, std::uint32_t id) : loop(scenario, id) {}
    PlantLoop loop;
    std::optional<TorqueSample> newest;            ///< the newest admitted command
    bool answered{false};                          ///< `newest` answers the newest state
    Clock::time_point sent{};                      ///< when the newest state was (re)sent
    std::optional<std::uint32_t> gate_request_id;  ///< until an interval handled it
    bool gate_request_estop{false};
    std::uint32_t last_request_id{0};
    bool last_request_done{false};
    std::optional<GateLevel> reported_level;
  };

  /// The robot of `id` (nullptr: another process's).
  Robot* find(std::uint32_t id);
  void applyDisturbances();
  void takeGateRequests();
  /// Routes every received command to its robot; waits until one came or `deadline`.
  void takeTorques(Clock::time_point deadline);
  /// GateStatus after an interval: written when the level changed or a request was handled.
  void reportGate(Robot& r, const GateOutput& out, bool force = false);
  bool waitForPeers();
  void publish(Robot& r, const StateSample& s);
  /// Refuses to go on when another plant process simulates some of these robots.
  void checkClaims() const;
  void runLockstep();
  void runRealtime();
  void logFinished(const Robot& r) const;
  void idleUntilStopped();

  class ClaimListener;

  Scenario scenario_;
  dds::ServiceOptions options_;
  bool realtime_;
  std::string ids_text_;  ///< the robot set, e.g. "1-200"
  std::atomic<bool> stopping_{false};
  std::vector<std::uint32_t> ids_;              ///< sorted; index i is robots_[i]
  std::vector<std::unique_ptr<Robot>> robots_;  ///< fixed after construction
  dds::Mailbox<TorqueSample> torques_;
  dds::Mailbox<msg::Disturbance> disturbances_{1024};
  dds::Mailbox<msg::GateRequest> gate_requests_{1024};
  std::vector<TorqueSample> received_;     ///< takeTorques' buffer
  std::atomic<std::uint64_t> refused_{0};  ///< invalid samples refused at the adapter
  PlantClaim claim_;
  Clock::time_point created_;  ///< of the participant
  mutable std::mutex conflict_mutex_;
  std::string conflict_;  ///< why this process must not run (set by the claim listener)

  std::unique_ptr<ClaimListener> claim_listener_;
  std::unique_ptr<dds::TakeListener<msg::WheelTorque>> torque_listener_;
  std::unique_ptr<dds::TakeListener<msg::Disturbance>> disturbance_listener_;
  std::unique_ptr<dds::TakeListener<msg::GateRequest>> gate_listener_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::SampleWriter<msg::RobotState>> states_;  ///< batched in lockstep
  dds::fdds::DataWriter* gate_writer_{nullptr};
  dds::fdds::DataReader* torque_reader_{nullptr};
};

}  // namespace nadc::plant
