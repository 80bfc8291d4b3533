#pragma once
// A minimal health monitor: subscribes to RobotState and EstimatorDiagnostics, keeps the
// newest of each per robot, and once a second publishes one HealthStatus per robot
// (service "system"): FAULT when a robot's state stopped arriving, DEGRADED on stale
// intervals, deadline misses, lost liveliness or a high NIS, OK otherwise.
#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "nadc/dds/participant.hpp"
#include "nadc/dds/service.hpp"
#include "nadc/dds/types.hpp"
#include "nadc/scenario.hpp"

namespace nadc::monitor {

class MonitorApp : public dds::Service {
 public:
  explicit MonitorApp(const dds::ServiceOptions& options);
  ~MonitorApp() override;
  void run() override;
  void stop() override;

 private:
  struct Seen {
    std::optional<msg::RobotState> state;
    std::optional<msg::EstimatorDiagnostics> diagnostics;
    std::chrono::steady_clock::time_point state_received{};
    std::uint64_t samples{0};
  };
  msg::HealthStatus assess(std::uint32_t id, const Seen& seen) const;

  Scenario scenario_;
  std::atomic<bool> stopping_{false};
  std::mutex mutex_;
  std::condition_variable wake_;
  std::map<std::uint32_t, Seen> robots_;

  std::unique_ptr<dds::TakeListener<msg::RobotState>> state_listener_;
  std::unique_ptr<dds::TakeListener<msg::EstimatorDiagnostics>> diag_listener_;
  std::unique_ptr<dds::Participant> participant_;
  dds::fdds::DataWriter* health_writer_{nullptr};
};

}  // namespace nadc::monitor
