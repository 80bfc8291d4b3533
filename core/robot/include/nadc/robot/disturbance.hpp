#pragma once
// Parameter changes during a run: a payload (parallel-axis update of m_c, d, I_c) and a
// per-wheel viscous friction fault (docs/MODEL.md, Section 5 of the paper).
#include <array>
#include <cstddef>

#include "nadc/robot/robot_params.hpp"

namespace nadc {

enum class Wheel { kRight = 0, kLeft = 1 };

/// Scenario keys disturbance.payload_* (defaults in core/scenario/src/scenario_keys.cpp).
struct Payload {
  double mass_kg{};   ///< [kg] point mass added to the platform
  double offset_m{};  ///< [m] its distance from P_o along the forward axis
};

/// Scenario keys disturbance.fault_* (defaults in core/scenario/src/scenario_keys.cpp).
struct FrictionFault {
  Wheel wheel{};
  double factor{};  ///< multiplies that wheel's viscous coefficient
};

/// The robot with a point-mass payload added: m_c' = m_c + m_p, d' = (m_c d + m_p o)/m_c',
/// I_c' = I_c + m_c (d' − d)² + m_p (o − d')² (parallel-axis theorem about the new P_c).
RobotParams withPayload(const RobotParams& params, const Payload& payload);
/// The robot with one wheel's viscous coefficient multiplied by fault.factor.
RobotParams withFrictionFault(const RobotParams& params, const FrictionFault& fault);

/// One parameter change, applied from the first sampling interval that starts at or after
/// time_s (so the state is continuous across the switch).
struct DisturbanceEvent {
  enum class Kind { kPayload, kFrictionFault } kind{Kind::kPayload};
  double time_s{0};  ///< [s]
  Payload payload{};
  FrictionFault fault{};

  RobotParams applyTo(const RobotParams& params) const {
    return kind == Kind::kPayload ? withPayload(params, payload) : withFrictionFault(params, fault);
  }
};

/// The scenario's scheduled disturbances (keys disturbance.*; the paper's: both at t = 10 s,
/// paperScenario().disturbances). A default-constructed schedule has none.
struct DisturbanceSchedule {
  bool payload_enabled{};
  Payload payload{};
  double payload_time_s{};  ///< [s]
  bool fault_enabled{};
  FrictionFault fault{};
  double fault_time_s{};  ///< [s]
};

/// First step index k whose interval start k·T is at or after time_s.
long firstStepAtOrAfter(double time_s, double T_s);

/// A fixed-capacity, time-ordered queue of pending events (no allocation when used).
class DisturbanceQueue {
 public:
  static constexpr std::size_t kCapacity = 32;

  /// Adds an event; false (and nothing changes) when the queue is full.
  bool push(const DisturbanceEvent& event);
  /// Applies, in time order, every pending event due at the interval starting at step·T.
  /// Returns true when the parameters changed.
  bool applyDue(long step, double T_s, RobotParams& params) {
    return applyDue(step, T_s, params, [](const DisturbanceEvent&, const RobotParams&) {});
  }
  /// The same, calling on_applied(event, params with it applied) after each event.
  template <typename OnApplied>
  bool applyDue(long step, double T_s, RobotParams& params, OnApplied&& on_applied) {
    std::size_t due = 0;
    while (due < size_ && firstStepAtOrAfter(events_[due].time_s, T_s) <= step) {
      params = events_[due].applyTo(params);
      on_applied(events_[due], params);
      ++due;
    }
    if (due == 0) return false;
    dropFirst(due);
    return true;
  }
  std::size_t size() const { return size_; }

 private:
  void dropFirst(std::size_t n);
  std::array<DisturbanceEvent, kCapacity> events_{};
  std::size_t size_{0};
};

/// The schedule's events in a queue.
DisturbanceQueue scheduledEvents(const DisturbanceSchedule& schedule);

}  // namespace nadc
