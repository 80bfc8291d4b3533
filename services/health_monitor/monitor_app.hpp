#pragma once
// nadc-monitor: subscribes to RobotState, Reference, WheelTorque and EstimatorDiagnostics of
// every robot, runs the health rules of core (nadc/health_rules.hpp) per robot and per service,
// publishes HealthStatus (durable, on every change and once per period), logs each change
// once, and serves /healthz and /metrics over HTTP.
#include <array>
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <variant>
#include <vector>

#include "monitor_view.hpp"
#include "nadc/dds/mailbox.hpp"
#include "nadc/dds/participant.hpp"
#include "nadc/dds/service.hpp"
#include "nadc/dds/types.hpp"
#include "nadc/health/health_rules.hpp"
#include "nadc/health/period_stats.hpp"
#include "nadc/scenario/scenario.hpp"
#include "watch_listener.hpp"

namespace nadc::monitor {

class HttpEndpoint;

/// The nadc controllers discovered (their participants' USER_DATA, controllerIdentity() of the
/// controller service), by GUID prefix: names the writer that owns a robot's commands.
class ControllerDirectory : public fdds::DomainParticipantListener {
 public:
  using Prefix = std::array<std::uint8_t, 12>;
  void on_participant_discovery(fdds::DomainParticipant* self,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  /// "strength=100 host=h pid=1" for the participant of `writer`; empty if unknown.
  std::string identityOf(const OwnerChanges::WriterId& writer) const;

 private:
  mutable std::mutex mutex_;
  std::map<Prefix, std::string> identities_;
};

struct MonitorOptions {
  dds::ServiceOptions service;
  std::string http{"127.0.0.1:9464"};  ///< HOST:PORT, or "off"
  double publish_period_s{1.0};
};

class MonitorApp : public dds::Service {
 public:
  explicit MonitorApp(const MonitorOptions& options);
  ~MonitorApp() override;
  void run() override;
  void stop() override;

  MonitorSnapshot snapshot() const;

 private:
  struct Arrival {
    std::variant<msg::RobotState, msg::Reference, msg::WheelTorque, msg::EstimatorDiagnostics>
        sample;
    double received_s;                ///< monitor clock
    OwnerChanges::WriterId writer{};  ///< GUID of the sample's writer
  };
  struct Robot {
    explicit Robot(const HealthConfig& c) : rules(c), plant(c), controller(c), planner(c) {}
    RobotHealth rules;
    ServiceHealth plant, controller, planner;
    PeriodFilter arrivals;
    OwnerChanges owner;                   ///< the writer of its WheelTorque
    std::string owner_identity;           ///< ControllerDirectory::identityOf(owner)
    std::uint64_t shadow_diagnostics{0};  ///< from a controller that does not own the robot
    double last_state_s{-1}, last_reference_s{-1}, last_control_s{-1};  ///< monitor clock
    double t_s{0};
    long k{-1};
    long last_state_k{-1};    ///< k of the last RobotState counted
    bool loop_closed{false};  ///< a WheelTorque (or diagnostics) of this robot has arrived
    std::uint64_t state_samples{0};
    std::uint64_t stale_intervals{0};
    HealthLevel published_level{HealthLevel::kOk};
    std::string published_key;  ///< level and reason codes last logged
    bool announced{false};
    bool dirty{true};  ///< a sample arrived since its last evaluation
  };

  double nowS() const;
  void handle(const Arrival& a);
  /// Runs the rules of each robot with a sample since its last evaluation, and of every robot
  /// on a sweep (at most kSweepPeriodS apart, and with publish_all): silence and writer status
  /// change with no sample at all.
  void evaluate(double now_s, bool publish_all);
  void publish(std::uint32_t id, const Robot& r, const std::string& service,
               const HealthReport& report);
  RobotSnapshot snapshotOf(std::uint32_t id, const Robot& r) const;

  MonitorOptions options_;
  Scenario scenario_;
  bool realtime_{false};
  std::chrono::steady_clock::time_point start_;
  std::atomic<bool> stopping_{false};
  dds::Mailbox<Arrival> inbox_{1 << 16};
  std::atomic<std::uint64_t> refused_{0};

  mutable std::mutex mutex_;  ///< guards robots_ (the loop writes, HTTP reads)
  std::map<std::uint32_t, Robot> robots_;
  double next_sweep_s_{0};  ///< monitor clock

  std::unique_ptr<WatchListener<msg::RobotState>> state_listener_;
  std::unique_ptr<WatchListener<msg::Reference>> reference_listener_;
  std::unique_ptr<WatchListener<msg::WheelTorque>> torque_listener_;
  std::unique_ptr<WatchListener<msg::EstimatorDiagnostics>> diag_listener_;
  ControllerDirectory controllers_;
  std::unique_ptr<dds::Participant> participant_;
  dds::fdds::DataWriter* health_writer_{nullptr};
  std::unique_ptr<HttpEndpoint> http_;
};

}  // namespace nadc::monitor
