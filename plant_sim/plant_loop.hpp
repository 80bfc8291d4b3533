#pragma once
// The plant's application logic for one robot, without DDS, threads or clocks: the DDS shell
// (plant_app.*) hands it the samples it received and the time, and publishes what it returns.
// Lockstep: the plant is the clock — state k is answered before k → k+1 is integrated, and
// plant time is sim time (it stands still while waiting). Realtime: plant time is the wall
// clock; each interval is integrated with the newest command, through the command gate
// (nadc/health/command_gate.hpp), which brakes on a stale or bogus command.
#include <algorithm>
#include <cstdint>

#include "nadc/health/command_gate.hpp"
#include "nadc/health/health_rules.hpp"
#include "nadc/robot/robot_simulator.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc::plant {

/// A torque command as the plant receives it (WheelTorque without DDS).
struct TorqueSample {
  std::uint32_t robot_id{0};
  std::int64_t k{-1};               ///< step of the state it answers
  std::int64_t state_sent_ns{0};    ///< the sent_ns of that state, echoed
  Vec2 tau_Nm{0, 0};                ///< [N m] (right, left) for [t_k, t_{k+1})
  OwnerChanges::WriterId writer{};  ///< the DDS writer (GUID) that sent it
};

/// What the plant publishes for step k (RobotState without DDS).
struct StateSample {
  std::uint32_t robot_id{0};
  long k{0};
  double t_s{0};  ///< [s] t_k = k T
  Measurement measured{};
  PlantState true_state{};
  Vec2 tau_applied_Nm{0, 0};  ///< [N m] applied on [t_{k−1}, t_k)
  std::uint64_t stale_intervals{0}, late_commands{0}, disturbances_applied{0};
  std::uint64_t braked_intervals{0};  ///< intervals run with zero torque (Stop, E-stop)
  bool realtime{false};
  std::int64_t sent_ns{0};  ///< the stamp its answer echoes (the shell's steady clock)
};

enum class Admission { kAccepted, kOtherRobot, kRefused };

class PlantLoop {
 public:
  PlantLoop(const Scenario& scenario, std::uint32_t robot_id);

  std::uint32_t robotId() const { return robot_id_; }
  bool realtime() const { return realtime_; }
  long steps() const { return steps_; }              ///< n: states 0…n are published
  long step() const { return robot_.step(); }        ///< k of the next (or newest) sample
  double time_s() const { return robot_.time_s(); }  ///< [s] sim time t_k
  bool finished() const { return done_; }
  /// The newest state is sampled and its interval not yet integrated (its answer is due).
  bool sampled() const { return sampled_; }

  /// Whether a received command is for this robot and well-formed (k ≥ 0, finite torque).
  /// Const and reads only what the constructor set: callable from a listener thread.
  Admission admit(const TorqueSample& w) const;
  /// What the plant received for this robot: every admitted command, by writer and step.
  struct Received {
    std::uint64_t commands{0};
    std::uint64_t duplicates{0};  ///< for a step that an earlier command already answered
    OwnerChanges writers{};       ///< each command's writer: changes() = changes of owner
  };
  /// Counts a received command; true when its writer is not the previous command's (with
  /// EXCLUSIVE ownership, the robot's owner changed).
  bool noteReceived(const TorqueSample& w);
  const Received& received() const { return received_; }
  /// Queues a disturbance (applied by the simulator at its time); false when the queue is full.
  bool inject(const DisturbanceEvent& event);

  /// Samples state k at plant time `now_s` (realtime; lockstep uses sim time), sent with
  /// stamp `sent_ns`: what to publish.
  StateSample sample(double now_s, std::int64_t sent_ns);
  /// The newest state again (a repeat while it waits for its answer), with a new stamp.
  StateSample resend(std::int64_t sent_ns);
  /// Whether the newest state waits for its answer before its interval is integrated:
  /// lockstep always; realtime for k = 0 (the wall clock starts once the loop is closed).
  bool waitsForAnswer() const { return !realtime_ || robot_.step() == 0; }
  /// True when `w` answers (any copy of) the newest state of this run.
  bool isAnswer(const TorqueSample& w) const;

  /// Integrates [t_k, t_{k+1}) (none after the last state) with the newest command
  /// (nullptr: none), as the gate decides at plant time `now_s`.
  GateOutput integrate(double now_s, const TorqueSample* newest);
  /// The waited path: integrates with the answer; plant time stood still while waiting.
  GateOutput integrateAnswer(const TorqueSample& answer);

  /// An operator's E-stop (`estop`) or clear (`!estop`) for the next interval integrated; the
  /// newest one wins if several come before it.
  void requestGate(bool estop) { pending_requests_ = GateRequests{estop, !estop}; }

  const CommandGate& gate() const { return gate_; }
  std::uint64_t disturbancesApplied() const { return disturbances_applied_; }
  const RobotSimulator& robot() const { return robot_; }

  /// Realtime: the ages of the commands applied (plant time − sampling of their state) [s].
  struct Ages {
    std::uint64_t count{0};
    double sum_s{0}, max_s{0};
    void add(double s) {
      ++count;
      sum_s += s;
      max_s = std::max(max_s, s);
    }
    double mean_s() const { return count ? sum_s / static_cast<double>(count) : 0.0; }
  };
  const Ages& appliedAges() const { return applied_; }

 private:
  StateSample stateSample(std::int64_t sent_ns) const;
  GateOutput integrateAt(double t_s, const TorqueSample* newest, bool waited);

  std::uint32_t robot_id_;
  bool realtime_;
  long steps_;
  RobotSimulator robot_;
  CommandGate gate_;
  GateRequests pending_requests_{};  ///< for the next interval
  Measurement measured_{};           ///< of the newest state
  double sampled_s_{0};              ///< [s] plant time of the newest state
  bool sampled_{false};  ///< the newest state is sampled, its interval not yet integrated
  bool done_{false};
  std::uint64_t disturbances_applied_{0};
  Ages applied_;
  Received received_;
  std::int64_t newest_commanded_k_{-1};  ///< the highest step a received command answered
};

}  // namespace nadc::plant
