#pragma once
// Joins recorded RobotState, Reference, WheelTorque and EstimatorDiagnostics samples of one
// robot by step k into docs/MODEL.md trace rows, in k order, holding only a bounded number of
// unfinished steps, so a recording of any length uses constant memory. A step is written once
// a state `window` steps newer has arrived and either it is whole (state, reference, torque)
// or it has waited `hold_s` of receive time (or at the end). The hold is in time, not steps:
// a lockstep run makes ~1000 steps/s, so a part whose writer the recorder discovers late (a
// restarted controller's, its history arriving once matched) would be given up after 50 ms.
// More than `max_held` steps held gives up the oldest whatever its age.
#include <cstdint>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "nadc/base/types.hpp"
#include "nadc/control/dynamic_controller.hpp"
#include "nadc/control/kinematic_controller.hpp"
#include "nadc/robot/plant.hpp"
#include "nadc/robot/robot_params.hpp"

namespace nadc::cli {

class TraceAssembler {
 public:
  /// Rows go to `path` (created at the first complete row).
  TraceAssembler(std::string path, const RobotParams& nominal, long window_steps = 50,
                 double hold_s = 5.0, std::size_t max_held = 20000);

  /// One sample of a trace topic (others are ignored), as TopicTap's JSON, received at
  /// `received_s` (any monotonic clock in seconds).
  void add(const std::string& short_name, const nlohmann::ordered_json& sample, double received_s);
  /// Writes every step still held (at the end of the recording).
  void finish();

  std::uint64_t rows() const { return rows_; }
  long firstK() const { return first_k_; }
  long lastK() const { return last_k_; }
  /// Steps that could not be written: a part missing, or a sample older than the window.
  std::uint64_t incomplete() const { return incomplete_; }
  const std::string& path() const { return path_; }
  /// Steps held in memory now (bounded by the window plus what arrives ahead of the states).
  std::size_t held() const { return steps_.size(); }

 private:
  struct Step {
    std::optional<double> t_s;
    PlantState true_state{PlantState::Zero()};
    std::optional<Vec2> tau_applied_Nm;  ///< applied on [t_{k−1}, t_k)
    std::optional<ReferencePoint> ref_now;
    std::optional<Vec2> tau_Nm, tau_cmd_Nm;
    std::optional<ControllerOutput> diagnostics;
    double first_seen_s{0};
    bool whole() const { return t_s && ref_now && tau_Nm; }
  };
  Step& step(long k, double received_s);
  void writeUpTo(long k_last, double now_s);
  void write(long k, const Step& s, const Step* next);

  std::string path_;
  RobotParams nominal_;
  long window_;
  double hold_s_;
  std::size_t max_held_;
  std::map<long, Step> steps_;
  long newest_state_k_{-1};
  long written_k_{-1};  ///< every step ≤ this one has been written or given up
  std::ofstream out_;
  std::uint64_t rows_{0}, incomplete_{0};
  long first_k_{-1}, last_k_{-1};
};

}  // namespace nadc::cli
