// nadc-test-probe: the one DDS probe of the script tests (tests/support/lib.sh). One
// participant on the test's own domain, inside the test's private network namespace, created
// from the "nadc_participant" profile of a Fast DDS XML file like every nadc participant.
// Subcommands (main.cpp), one file each:
//   watch  prints every RobotState, WheelTorque, EstimatorDiagnostics and HealthStatus of
//          robot 1 on the steady clock, sends signals at given times (watch.cpp)
//   raw    malformed payloads under the real type names on the real topics (raw.cpp)
//   rogue  well-formed samples with NaN/Inf or absurd values (rogue.cpp)
//   flood  valid samples of another robot at a given rate, bounded (flood.cpp)
//   match  publishes or subscribes one topic and reports what DDS-Security let through
//          (match.cpp; its exit codes name the observation)
//   send   one Disturbance or PlanRequest once a reader matched (send.cpp)
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "nadc/dds/participant.hpp"
#include "nadc/dds/types.hpp"

namespace nadc::probe {

using Clock = std::chrono::steady_clock;

/// Exit codes shared by every subcommand (match.cpp adds its own observations from 3 on).
enum Exit : int { kDone = 0, kFailed = 1, kUsage = 2, kNothing = 3 };

/// The options before the subcommand.
struct Common {
  std::string profile;  ///< Fast DDS XML profile file
  int domain{0};        ///< DDS domain id
  /// Ownership strength of its WheelTorque writers (an EXCLUSIVE topic): 0, DDS's default,
  /// is below every controller's, so the services' readers drop those samples.
  std::int32_t torque_strength{0};
};

/// Set by SIGINT/SIGTERM: every loop of a subcommand ends at its next turn.
extern std::atomic<bool> g_stop;

/// Now on the steady clock of the plant's sent_ns [ns].
std::int64_t nowNs();
Clock::duration seconds(double s);

/// The QoS profile a writer of topic `name` needs to match the services' readers (deadline and
/// liveliness on the control topics, durability on commands).
std::string writerProfileOf(const std::string& name);

/// A writer of `topic` with the QoS the services' readers need (WheelTorque: with
/// c.torque_strength).
eprosima::fastdds::dds::DataWriter* testWriter(const Common& c, nadc::dds::Participant& p,
                                               eprosima::fastdds::dds::Topic* topic);

/// A writer of topic `name` with the QoS the services' readers need.
template <class Msg>
eprosima::fastdds::dds::DataWriter* writerOf(const Common& c, nadc::dds::Participant& p,
                                             const char* name) {
  return testWriter(c, p, nadc::dds::topicOf<Msg>(p, name));
}

int watch(const Common& c, double duration_s, double startup_s,
          const std::vector<std::string>& signal_specs);
int raw(const Common& c, const std::vector<std::string>& topics,
        const std::vector<std::string>& modes, int count, double rate_hz, double match_s);
int rogue(const Common& c, const std::vector<std::string>& cases, int count, double rate_hz,
          const std::vector<int>& readers);
int flood(const Common& c, std::uint32_t robot_id, double rate_hz, double duration_s);

/// What `match` does: publish or subscribe `topic` for up to duration_s.
struct MatchOptions {
  std::string topic;
  bool publish{false};
  bool subscribe{false};
  double duration_s{5.0};  ///< [s] how long to try
  int min_matched{1};
  int max_matched{-1};        ///< -1: no limit
  bool full_duration{false};  ///< a subscriber stays for the whole duration
  long min_received{1};
  std::string qos;      ///< writer/reader profile; default: the one a service uses for the topic
  bool realtime{true};  ///< which services' QoS to mirror by default: realtime or lockstep
  std::uint32_t robot_id{1};
  std::int32_t torque_strength{0};  ///< a WheelTorque writer's ownership strength (Common's)
};
int match(const Common& c, const MatchOptions& o);

/// `send`: `what` is payload, friction (Disturbance), circle or waypoints (PlanRequest).
int send(const Common& c, const std::string& what, std::uint32_t robot_id, double hold_s);

}  // namespace nadc::probe
