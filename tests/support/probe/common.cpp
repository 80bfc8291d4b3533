// What every subcommand of nadc-test-probe shares (probe.hpp).
#include <string>

#include "nadc/dds/service.hpp"
#include "probe.hpp"

namespace nadc::probe {

std::atomic<bool> g_stop{false};

std::int64_t nowNs() { return nadc::dds::steadyNowNs(); }

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::string writerProfileOf(const std::string& name) {
  namespace topic = nadc::dds::topic;
  // The lockstep batch and log topics (batching.hpp).
  const auto ends_with = [&name](const std::string& tail) {
    return name.size() > tail.size() &&
           name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (ends_with("Batch") || ends_with("Log")) return "lockstep_batch_writer";
  if (name == topic::kWheelTorque) return "realtime_torque_writer";
  if (name == topic::kRobotState) return "realtime_control_writer";
  if (name == topic::kReference) return "realtime_reference_writer";
  if (name == topic::kDisturbance || name == topic::kPlanRequest || name == topic::kHealth ||
      name == topic::kGateRequest || name == topic::kGateStatus) {
    return "command_writer";
  }
  return "realtime_writer";
}

eprosima::fastdds::dds::DataWriter* testWriter(const Common& c, nadc::dds::Participant& p,
                                               eprosima::fastdds::dds::Topic* topic) {
  const std::string name = topic->get_name();
  if (name == nadc::dds::topic::kWheelTorque)
    return p.writer(topic, writerProfileOf(name), c.torque_strength);
  return p.writer(topic, writerProfileOf(name));
}

}  // namespace nadc::probe
