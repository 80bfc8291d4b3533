// nadc-test-probe rogue (probe.hpp): well-formed samples with NaN/Inf or absurd values on the
// real topics, for robot 1, with k far ahead; prints "rogue: case=... written=..." and
// "mark start|end NS".
#include <cmath>
#include <cstdio>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "nadc/dds/participant.hpp"
#include "nadc/dds/service.hpp"
#include "nadc/dds/types.hpp"
#include "probe.hpp"

namespace nadc::probe {

namespace fdds = eprosima::fastdds::dds;
namespace msg = nadc::msg;
namespace topic = nadc::dds::topic;

int rogue(const Common& c, const std::vector<std::string>& cases, int count, double rate_hz,
          const std::vector<int>& readers) {
  nadc::dds::Participant p(c.profile, c.domain, "fault_rogue");
  fdds::DataWriter* torque = writerOf<msg::WheelTorque>(c, p, topic::kWheelTorque);
  fdds::DataWriter* state = writerOf<msg::RobotState>(c, p, topic::kRobotState);
  fdds::DataWriter* reference = writerOf<msg::Reference>(c, p, topic::kReference);
  const auto keep = [] { return !g_stop.load(); };
  // Every reader the test has (a reader matched after the first samples of a volatile topic
  // never gets them), then a margin for the readers' side of the match.
  fdds::DataWriter* const writers[] = {torque, state, reference};
  for (std::size_t i = 0; i < 3; ++i) {
    nadc::dds::waitForReaders(writers[i], readers.at(i), std::chrono::seconds(10), keep);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto period = seconds(1.0 / rate_hz);
  std::printf("mark start %lld\n", static_cast<long long>(nowNs()));
  for (const std::string& what : cases) {
    int written = 0;
    auto next = Clock::now();
    for (int i = 0; i < count && !g_stop.load(); ++i) {
      bool ok = false;
      // k far ahead: if accepted, the plant would take it as the answer of every step.
      const long k = 1000000 + i;
      if (what == "torque_nan" || what == "torque_inf" || what == "torque_huge") {
        msg::WheelTorque w;
        w.robot_id(1);
        w.k(k);
        const double v = what == "torque_nan" ? nan : what == "torque_inf" ? inf : 1e12;
        w.tau_Nm({v, -v});
        w.tau_cmd_Nm({v, -v});
        w.sent_ns(nowNs());
        ok = torque->write(&w);
      } else if (what == "state_huge" || what == "state_nan") {
        msg::RobotState s;
        s.robot_id(1);
        s.k(k);
        s.t_s(static_cast<double>(k) * 0.05);
        const double v = what == "state_nan" ? nan : 1e12;
        s.pose({v, v, 0});
        s.sent_ns(nowNs());
        ok = state->write(&s);
      } else if (what == "reference_nan" || what == "reference_inf") {
        msg::Reference r;
        r.robot_id(1);
        r.k(k);
        msg::ReferencePoint pt;
        const double v = what == "reference_nan" ? nan : inf;
        pt.pose({v, 0, 0});
        pt.v_mps(v);
        r.ref_now(pt);
        r.ref_next(pt);
        ok = reference->write(&r);
      } else {
        throw std::runtime_error("unknown rogue case " + what);
      }
      if (ok) ++written;
      next += period;
      std::this_thread::sleep_until(next);
    }
    std::printf("rogue: case=%s written=%d\n", what.c_str(), written);
    std::fflush(stdout);
  }
  for (auto* w : {torque, state, reference})
    w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  std::printf("mark end %lld\n", static_cast<long long>(nowNs()));
  return kDone;
}

}  // namespace nadc::probe
