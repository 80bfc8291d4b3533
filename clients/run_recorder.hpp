#pragma once
// Records every topic of a `nadc up` run (its own participant, created before the services)
// and rebuilds the trace rows exactly as the in-process loop writes them.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "nadc/dds/participant.hpp"
#include "nadc/dds/types.hpp"
#include "nadc/record/trace.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc::cli {

/// Live figures of one robot.
struct RobotProgress {
  long k{-1};
  double t_s{0};
  double tracking_error{0};  ///< ‖e_k‖ of the newest diagnostics
  double innovation_norm_Nm{0};
  std::uint64_t stale_intervals{0};
  std::uint64_t late_commands{0};
};

/// Round-trip latency state → torque as seen by the recorder (both stamps from one host's
/// steady clock): sent_ns(WheelTorque k) − sent_ns(RobotState k).
struct LatencyStats {
  std::vector<double> round_trip_us;
};

class RunRecorder {
 public:
  /// `diagnostics_every_n`: the scenario's diagnostics.every_n_steps (the controller publishes
  /// the EstimatorDiagnostics of k mod n = 0 only; the other steps' torques come from
  /// WheelTorque, and their estimator columns are NaN).
  RunRecorder(const std::string& profile_file, int domain, bool realtime,
              const std::vector<std::uint32_t>& robot_ids, long diagnostics_every_n = 1);
  ~RunRecorder();

  /// True once every robot has state, reference and diagnostics (or, on a step without
  /// diagnostics, its torque) for k = 0 … last_k.
  bool complete(long last_k) const;
  /// True once every robot's RobotState last_k arrived (realtime: the plants are done).
  bool plantsDone(long last_k) const;
  /// [s] since the newest RobotState of a recorded robot arrived (0 before the first): another
  /// plant's robots on the domain do not count. In realtime the recorder
  /// reads best effort, so a robot's last state may be lost, and silence ends the run too.
  double stateSilenceS() const;
  std::map<std::uint32_t, RobotProgress> progress() const;
  /// Robot `id`'s trace rows (k = 0 … last_k that are complete; `missing` counts the others).
  std::vector<TraceRow> trace(std::uint32_t id, const Scenario& scenario, long last_k,
                              long& missing) const;
  LatencyStats latency() const;
  std::uint64_t healthSamples() const { return health_samples_.load(); }
  std::uint64_t torqueSamples() const { return torque_samples_.load(); }

 private:
  struct Robot {
    std::map<long, msg::RobotState> states;
    std::map<long, msg::Reference> references;
    std::map<long, msg::EstimatorDiagnostics> diagnostics;
    std::map<long, Vec2> torques_Nm;  ///< WheelTorque k, kept when diagnostics are decimated
    std::vector<double> round_trip_us;
    long contiguous_complete{-1};
  };
  void updateComplete(Robot& r);
  /// Step k has what its trace row needs besides state and reference.
  bool controlled(const Robot& r, long k) const;

  long diagnostics_every_n_;

  mutable std::mutex mutex_;
  std::map<std::uint32_t, Robot> robots_;
  std::optional<std::chrono::steady_clock::time_point> last_state_at_;
  std::atomic<std::uint64_t> health_samples_{0};
  std::atomic<std::uint64_t> torque_samples_{0};

  std::unique_ptr<dds::TakeListener<msg::RobotState>> state_listener_;
  std::unique_ptr<dds::TakeListener<msg::Reference>> reference_listener_;
  std::unique_ptr<dds::TakeListener<msg::EstimatorDiagnostics>> diag_listener_;
  std::unique_ptr<dds::TakeListener<msg::WheelTorque>> torque_listener_;
  std::unique_ptr<dds::TakeListener<msg::HealthStatus>> health_listener_;
  std::unique_ptr<dds::Participant> participant_;
};

}  // namespace nadc::cli
