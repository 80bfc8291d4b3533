// Test tool: publishes one Disturbance or PlanRequest (from the XML profile, like every nadc
// participant) once a reader matched, then keeps the writer alive for --hold seconds.
#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <thread>

#include "nadc/dds/participant.hpp"
#include "nadc/dds/types.hpp"

int main(int argc, char** argv) {
  namespace dds = nadc::dds;
  CLI::App cli{"dds_send: publish one Disturbance or PlanRequest (tests)"};
  int domain = 0;
  std::string profile, what = "payload";
  std::uint32_t robot_id = 1;
  double hold_s = 2.0;
  cli.add_option("--domain", domain);
  cli.add_option("--profile", profile);
  cli.add_option("--robot-id", robot_id);
  cli.add_option("--hold", hold_s);
  cli.add_option("what", what, "payload, friction, circle or waypoints")
      ->check(CLI::IsMember({"payload", "friction", "circle", "waypoints"}));
  CLI11_PARSE(cli, argc, argv);
  try {
    dds::Participant participant(dds::resolveProfileFile(profile), domain, "dds_send");
    const bool disturbance = what == "payload" || what == "friction";
    dds::fdds::Topic* topic =
        disturbance ? dds::topicOf<nadc::msg::Disturbance>(participant, dds::topic::kDisturbance)
                    : dds::topicOf<nadc::msg::PlanRequest>(participant, dds::topic::kPlanRequest);
    dds::fdds::DataWriter* writer = participant.writer(topic, "command_writer");
    if (!dds::waitForReaders(writer, 1, std::chrono::seconds(20), [] { return true; })) {
      std::cerr << "dds_send: no reader matched\n";
      return 1;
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
    std::cout << "dds_send: sent " << what << '\n';
    std::this_thread::sleep_for(std::chrono::duration<double>(hold_s));
  } catch (const std::exception& e) {
    std::cerr << "dds_send: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
