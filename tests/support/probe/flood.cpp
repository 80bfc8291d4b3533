// nadc-test-probe flood (probe.hpp): valid RobotState, Reference and WheelTorque samples of
// another robot at a given rate, bounded in count (rate x duration) and time (duration + 2 s);
// prints "mark start|end NS" and "flood: robot=... written=... seconds=...".
#include <cmath>
#include <cstdio>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <thread>

#include "nadc/dds/participant.hpp"
#include "nadc/dds/service.hpp"
#include "nadc/dds/types.hpp"
#include "probe.hpp"

namespace nadc::probe {

namespace fdds = eprosima::fastdds::dds;
namespace msg = nadc::msg;
namespace topic = nadc::dds::topic;

int flood(const Common& c, std::uint32_t robot_id, double rate_hz, double duration_s) {
  nadc::dds::Participant p(c.profile, c.domain, "fault_flood");
  fdds::DataWriter* torque = writerOf<msg::WheelTorque>(c, p, topic::kWheelTorque);
  fdds::DataWriter* state = writerOf<msg::RobotState>(c, p, topic::kRobotState);
  fdds::DataWriter* reference = writerOf<msg::Reference>(c, p, topic::kReference);
  const auto keep = [] { return !g_stop.load(); };
  for (auto* w : {torque, state, reference}) {
    nadc::dds::waitForReaders(w, 1, std::chrono::seconds(10), keep);
  }
  const auto period = seconds(1.0 / rate_hz);
  const long n = std::lround(rate_hz * duration_s);  // bounded count
  const auto start = Clock::now();
  const auto end = start + seconds(duration_s + 2.0);  // bounded time
  long written = 0;
  auto next = start;
  std::printf("mark start %lld\n", static_cast<long long>(nowNs()));
  for (long k = 0; k < n && !g_stop.load() && Clock::now() < end; ++k) {
    msg::RobotState s;
    s.robot_id(robot_id);
    s.k(k);
    s.t_s(static_cast<double>(k) * 0.05);
    s.pose({0.1, 0.2, 0.3});
    s.realtime(true);
    s.sent_ns(nowNs());
    msg::Reference r;
    r.robot_id(robot_id);
    r.k(k);
    msg::ReferencePoint pt;
    pt.pose({0.1, 0.2, 0.3});
    pt.v_mps(0.1);
    r.ref_now(pt);
    r.ref_next(pt);
    msg::WheelTorque w;
    w.robot_id(robot_id);
    w.k(k);
    w.sent_ns(nowNs());
    written += reference->write(&r) + state->write(&s) + torque->write(&w);
    next += period;
    std::this_thread::sleep_until(next);
  }
  std::printf("mark end %lld\n", static_cast<long long>(nowNs()));
  std::printf("flood: robot=%u samples_per_topic=%ld written=%ld seconds=%.2f\n", robot_id, n,
              written, std::chrono::duration<double>(Clock::now() - start).count());
  return written > 0 ? kDone : kNothing;
}

}  // namespace nadc::probe
