#include "nadc/robot/disturbance.hpp"

#include <algorithm>
#include <cmath>

namespace nadc {

RobotParams withPayload(const RobotParams& params, const Payload& payload) {
  RobotParams out = params;
  const double m0 = params.m_c_kg, mp = payload.mass_kg;
  out.m_c_kg = m0 + mp;
  out.d_m = (m0 * params.d_m + mp * payload.offset_m) / out.m_c_kg;
  const double shift = out.d_m - params.d_m, arm = payload.offset_m - out.d_m;
  out.I_c_kgm2 = params.I_c_kgm2 + m0 * shift * shift + mp * arm * arm;
  return out;
}

RobotParams withFrictionFault(const RobotParams& params, const FrictionFault& fault) {
  RobotParams out = params;
  out.friction[fault.wheel == Wheel::kRight ? 3 : 4] *= fault.factor;
  return out;
}

long firstStepAtOrAfter(double time_s, double T_s) {
  // 1e-9 absorbs the rounding of time_s / T (10 s / 0.05 s must give step 200).
  return static_cast<long>(std::ceil(time_s / T_s - 1e-9));
}

bool DisturbanceQueue::push(const DisturbanceEvent& event) {
  if (size_ == kCapacity) return false;
  // Stable insertion by time: equal times keep their order of arrival.
  std::size_t i = size_;
  while (i > 0 && events_[i - 1].time_s > event.time_s) {
    events_[i] = events_[i - 1];
    --i;
  }
  events_[i] = event;
  ++size_;
  return true;
}

void DisturbanceQueue::dropFirst(std::size_t n) {
  std::copy(events_.begin() + static_cast<long>(n), events_.begin() + static_cast<long>(size_),
            events_.begin());
  size_ -= n;
}

DisturbanceQueue scheduledEvents(const DisturbanceSchedule& schedule) {
  DisturbanceQueue queue;
  if (schedule.payload_enabled) {
    DisturbanceEvent e;
    e.kind = DisturbanceEvent::Kind::kPayload;
    e.time_s = schedule.payload_time_s;
    e.payload = schedule.payload;
    queue.push(e);
  }
  if (schedule.fault_enabled) {
    DisturbanceEvent e;
    e.kind = DisturbanceEvent::Kind::kFrictionFault;
    e.time_s = schedule.fault_time_s;
    e.fault = schedule.fault;
    queue.push(e);
  }
  return queue;
}

}  // namespace nadc
