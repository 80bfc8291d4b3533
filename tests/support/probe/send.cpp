// nadc-test-probe send (probe.hpp): publishes one Disturbance (payload: 40 kg at 0.4 m;
// friction: factor 20 on the right wheel) or PlanRequest (circle of radius 1 m; waypoints
// (0,0) (2,0) (2,2)) for a robot, applied now, once a reader matched (within 20 s), then
// keeps the writer alive for hold_s so that reliable delivery completes.
#include <chrono>
#include <iostream>
#include <thread>
#include <vector>

#include "nadc/dds/participant.hpp"
#include "nadc/dds/service.hpp"
#include "nadc/dds/types.hpp"
#include "probe.hpp"

namespace nadc::probe {

int send(const Common& c, const std::string& what, std::uint32_t robot_id, double hold_s) {
  namespace dds = nadc::dds;
  dds::Participant participant(c.profile, c.domain, "probe_send");
  const bool disturbance = what == "payload" || what == "friction";
  dds::fdds::Topic* topic =
      disturbance ? dds::topicOf<nadc::msg::Disturbance>(participant, dds::topic::kDisturbance)
                  : dds::topicOf<nadc::msg::PlanRequest>(participant, dds::topic::kPlanRequest);
  dds::fdds::DataWriter* writer = participant.writer(topic, "command_writer");
  if (!dds::waitForReaders(writer, 1, std::chrono::seconds(20), [] { return !g_stop.load(); })) {
    std::cerr << "nadc-test-probe send: no reader matched\n";
    return kNothing;
  }
  if (disturbance) {
    nadc::msg::Disturbance d;
    d.robot_id(robot_id);
    d.request_id(1);
    d.now(true);
    if (what == "payload") {
      d.kind(nadc::msg::DISTURBANCE_PAYLOAD);
      d.payload_mass_kg(40.0);
      d.payload_offset_m(0.4);
    } else {
      d.kind(nadc::msg::DISTURBANCE_FRICTION_FAULT);
      d.wheel(0);
      d.friction_factor(20.0);
    }
    writer->write(&d);
  } else {
    nadc::msg::PlanRequest p;
    p.robot_id(robot_id);
    p.plan_id(1);
    p.speed_mps(0.5);
    p.accel_mps2(0.5);
    if (what == "circle") {
      p.kind(nadc::msg::PLAN_CIRCLE);
      p.radius_m(1.0);
    } else {
      p.kind(nadc::msg::PLAN_WAYPOINTS);
      std::vector<nadc::msg::Waypoint> pts(3);
      pts[0].x_m(0);
      pts[0].y_m(0);
      pts[1].x_m(2);
      pts[1].y_m(0);
      pts[2].x_m(2);
      pts[2].y_m(2);
      p.waypoints(pts);
    }
    writer->write(&p);
  }
  std::cout << "send: sent " << what << std::endl;
  const auto end = Clock::now() + seconds(hold_s);
  while (!g_stop.load() && Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return kDone;
}

}  // namespace nadc::probe
