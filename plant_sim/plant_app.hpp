#pragma once
// The simulated robot service. Lockstep: the plant is the clock — it publishes RobotState k
// and integrates k → k+1 only after WheelTorque k arrived. Realtime: it samples every T on
// the wall clock, applies the newest torque, and zero torque (counted) when the newest
// command is older than timing.deadline_s.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>

#include "nadc/dds/latest_value.hpp"
#include "nadc/dds/mailbox.hpp"
#include "nadc/dds/participant.hpp"
#include "nadc/dds/service.hpp"
#include "nadc/dds/types.hpp"
#include "nadc/robot/robot_simulator.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc::plant {

class PlantApp : public dds::Service {
 public:
  explicit PlantApp(const dds::ServiceOptions& options);
  ~PlantApp() override;
  void run() override;
  void stop() override;

 private:
  void applyDisturbances(RobotSimulator& robot);
  bool waitForPeers();
  /// Returns the sample's sent_ns.
  std::int64_t publishState(const RobotSimulator& robot, const Measurement& m);
  void idleUntilStopped();

  Scenario scenario_;
  dds::ServiceOptions options_;
  bool realtime_;
  std::atomic<bool> stopping_{false};
  dds::LatestValue<msg::WheelTorque> torque_;
  dds::Mailbox<msg::Disturbance> disturbances_{64};
  std::atomic<std::uint64_t> refused_{0};  ///< invalid samples refused at the adapter
  std::uint64_t stale_intervals_{0};
  std::uint64_t late_commands_{0};
  std::uint64_t disturbances_applied_{0};
  /// Realtime: the age of each applied command (now − sampling of the state it answers) [s].
  struct Ages {
    std::uint64_t count{0};
    double sum_s{0}, max_s{0};
    void add(double s) {
      ++count;
      sum_s += s;
      max_s = std::max(max_s, s);
    }
    double mean_s() const { return count ? sum_s / static_cast<double>(count) : 0.0; }
  } applied_;

  std::unique_ptr<dds::TakeListener<msg::WheelTorque>> torque_listener_;
  std::unique_ptr<dds::TakeListener<msg::Disturbance>> disturbance_listener_;
  std::unique_ptr<dds::Participant> participant_;
  dds::fdds::DataWriter* state_writer_{nullptr};
  dds::fdds::DataReader* torque_reader_{nullptr};
};

}  // namespace nadc::plant
