#pragma once
// The controller's application logic, without DDS: for every robot_id it sees, one estimator
// state; on RobotState k and Reference k it runs one DynamicController step and returns what
// to publish (WheelTorque k and EstimatorDiagnostics k). The DDS shell (controller_app.*)
// converts samples in and results out; tests/app drives it with fake samples.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>

#include "checkpoint_store.hpp"
#include "nadc/control/dynamic_controller.hpp"
#include "nadc/scenario/scenario.hpp"
#include "worker_pool.hpp"

namespace nadc::controller {

/// A RobotState as the controller uses it.
struct StateSample {
  std::uint32_t robot_id{0};
  long k{0};
  Pose pose{0, 0, 0};         ///< sampled p_k
  Vec2 nu_radps{0, 0};        ///< sampled ν_k
  Vec2 tau_applied_Nm{0, 0};  ///< [N m] applied on [t_{k−1}, t_k)
  std::int64_t sent_ns{0};    ///< the plant's stamp, echoed by the answer
  /// [ns] this controller's steady clock when the sample arrived (0: unknown, age not judged)
  std::int64_t received_ns{0};
};

/// A Reference as the controller uses it.
struct ReferenceSample {
  std::uint32_t robot_id{0};
  long k{0};
  ReferencePoint ref_now{};   ///< at t_k
  ReferencePoint ref_next{};  ///< at t_{k+1}
};

/// One step's result: the shell publishes WheelTorque k and EstimatorDiagnostics k from it.
struct StepResult {
  std::uint32_t robot_id{0};
  long k{0};
  std::int64_t state_sent_ns{0};
  const ControllerOutput* out{nullptr};
  const ControllerState* state{nullptr};  ///< after the step
  std::uint64_t missing_reference{0};     ///< realtime: steps run on the newest reference
  /// Realtime: a newer state of the robot is already here, or the planner's references have
  /// moved past this state by more than the deadline (the plant is that far ahead: the torque
  /// would be stale on arrival), or the state is older than the deadline by this controller's
  /// estimate of the plant's clock, so this step trains the estimator but its torque is not sent
  /// (it would answer an old state: a backlog after a link cut, reaching the controller over
  /// several passes, would reach the plant as commands for steps another controller already
  /// answered).
  bool superseded{false};
  /// Its EstimatorDiagnostics is published: k mod diagnostics.every_n_steps = 0.
  bool diagnostics{true};
};

class ControllerCore {
 public:
  /// Called when a robot is first seen, before anything of it is stepped (the shell waits for
  /// its readers there).
  using NewRobotHook = std::function<void(std::uint32_t robot_id)>;
  using Publish = std::function<void(const StepResult&)>;

  /// `checkpoints` may be null (no checkpoints); `checkpoint_period_s`: [s] of sim time.
  /// `threads` > 1: each pass steps the robots on that many threads, each robot always on the
  /// same one (its estimator is touched by one thread only), and publishes on this one.
  ControllerCore(const Scenario& scenario, ControllerKind kind, CheckpointStore* checkpoints,
                 double checkpoint_period_s, NewRobotHook on_new_robot = {}, unsigned threads = 1);

  void onState(const StateSample& s);
  void onReference(const ReferenceSample& r);
  /// A restarted plant of `robot_id` (a new RobotState writer), from step k.
  void onNewRun(std::uint32_t robot_id, long k);
  /// Steps every robot while its oldest unanswered state has its reference (realtime: or a
  /// newest one); `publish` is called once per step, on this thread, in each robot's k order.
  /// Returns the steps taken. `now_ns`: this controller's steady clock (realtime: a state older
  /// than the deadline is not answered; 0: ages not judged).
  std::size_t stepReady(const Publish& publish, std::int64_t now_ns = 0);
  /// Clean stop: logs each robot's counts and checkpoints it.
  void finish();

  const DynamicController& controller() const { return controller_; }
  long checkpointEverySteps() const { return checkpoint_every_steps_; }
  std::size_t robots() const { return robots_.size(); }
  /// Robot `id`'s estimator state, or nullptr if never seen.
  const ControllerState* estimator(std::uint32_t id) const;
  /// The last step answered for robot `id` (−1: none).
  long lastStep(std::uint32_t id) const;

 private:
  struct Robot {
    std::unique_ptr<ControllerState> state;        ///< ~80 kB: on the heap
    std::unique_ptr<ControllerCheckpoint> resume;  ///< loaded, imported at the first step
    std::map<long, ReferenceSample> references;    ///< by k, received ahead of the state
    std::optional<ReferenceSample> latest_reference;
    /// States not yet answered, by k. Every one is stepped, in order, even when late: each
    /// Kalman update needs the sample right before it (ν_{k−1}, τ_{k−1} of (25)).
    std::map<long, StateSample> pending;
    long last_k{-1};
    unsigned worker{0};            ///< the thread that steps it (--threads)
    ControllerOutput out{};        ///< its last step's output
    bool stepped{false};           ///< in this round of a threaded pass
    std::int64_t last_sent_ns{0};  ///< the last step's state stamp
    bool last_superseded{false};   ///< the last step's StepResult::superseded
    std::uint64_t missing_reference{0};
    std::uint64_t state_gaps{0};  ///< steps whose previous state never came (history restarted)
    /// [ns] the plant's clock against this one: the least received_ns − sent_ns seen (the
    /// offset plus the least latency), let up by 100 µs a second to follow a drift.
    std::optional<std::int64_t> clock_offset_ns;
    std::int64_t offset_seen_ns{0};  ///< received_ns of the sample that last set it
  };

  Robot& robot(std::uint32_t id);
  /// Steps r's oldest pending state if its reference is here; false if it waits.
  bool stepOnce(std::uint32_t id, Robot& r);
  StepResult result(std::uint32_t id, const Robot& r) const;
  std::size_t stepThreaded(const Publish& publish);

  Scenario scenario_;
  bool realtime_;
  DynamicController controller_;
  CheckpointStore* checkpoints_;
  long checkpoint_every_steps_{0};
  /// Realtime: a state is old once a reference of a later step than k + this has come.
  long passed_after_steps_{0};
  std::int64_t deadline_ns_{0};  ///< timing.deadline_s
  std::int64_t now_ns_{0};       ///< stepReady's now_ns
  NewRobotHook on_new_robot_;
  std::map<std::uint32_t, Robot> robots_;
  std::uint32_t first_robot_{0};      ///< stepReady starts at the first robot id >= this
  std::unique_ptr<WorkerPool> pool_;  ///< --threads > 1
  std::vector<std::pair<std::uint32_t, Robot*>> order_;  ///< a pass's robots, in its order
};

}  // namespace nadc::controller
