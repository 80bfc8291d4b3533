#pragma once
// The simulated robot service: the DDS shell around PlantLoop (plant_loop.hpp, the logic).
// Lockstep: the plant is the clock — it publishes RobotState k and integrates k → k+1 only
// after WheelTorque k arrived. Realtime: it samples every T on the wall clock and integrates
// with the newest torque as the command gate allows (zero torque, counted, when the newest
// command is older than timing.deadline_s). An operator's GateRequest (E-stop, clear) goes to
// the gate at the next interval; GateStatus reports the gate's level.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>

#include "nadc/dds/latest_value.hpp"
#include "nadc/dds/mailbox.hpp"
#include "nadc/dds/participant.hpp"
#include "nadc/dds/service.hpp"
#include "nadc/dds/types.hpp"
#include "nadc/scenario/scenario.hpp"
#include "plant_loop.hpp"

namespace nadc::plant {

class PlantApp : public dds::Service {
 public:
  explicit PlantApp(const dds::ServiceOptions& options);
  ~PlantApp() override;
  void run() override;
  void stop() override;

 private:
  void applyDisturbances();
  void takeGateRequests();
  /// GateStatus after an interval: written when the level changed or a request was handled.
  void reportGate(const GateOutput& out, bool force = false);
  bool waitForPeers();
  void publishState(const StateSample& s);
  void idleUntilStopped();

  Scenario scenario_;
  dds::ServiceOptions options_;
  bool realtime_;
  std::atomic<bool> stopping_{false};
  dds::LatestValue<msg::WheelTorque> torque_;
  dds::Mailbox<msg::Disturbance> disturbances_{64};
  dds::Mailbox<msg::GateRequest> gate_requests_{16};
  struct PendingGateRequest {
    std::uint32_t id{0};
    bool estop{false};
  };
  std::optional<PendingGateRequest> gate_request_;  ///< the newest, until an interval handled it
  std::uint32_t last_request_id_{0};
  bool last_request_done_{false};
  std::optional<GateLevel> reported_level_;
  std::atomic<std::uint64_t> refused_{0};  ///< invalid samples refused at the adapter
  PlantLoop loop_;

  std::unique_ptr<dds::TakeListener<msg::WheelTorque>> torque_listener_;
  std::unique_ptr<dds::TakeListener<msg::Disturbance>> disturbance_listener_;
  std::unique_ptr<dds::TakeListener<msg::GateRequest>> gate_listener_;
  std::unique_ptr<dds::Participant> participant_;
  dds::fdds::DataWriter* state_writer_{nullptr};
  dds::fdds::DataWriter* gate_writer_{nullptr};
  dds::fdds::DataReader* torque_reader_{nullptr};
};

}  // namespace nadc::plant
