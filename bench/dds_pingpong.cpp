// Plain Fast DDS ping-pong over the default nadc profile, with the message sizes of the
// control loop (RobotState out, WheelTorque back): the floor under nadc's state → torque
// round trip. Two processes (the pong side is a forked child); run it inside a private
// network namespace (bench/dds_bench.sh does). With ROBOTS > 1, each round is a fleet's
// lockstep step: ROBOTS keyed states out, every torque back, then the next round; it prints
// robot-steps per second and CPU per robot-step, the floor under `nadc up --robots N`.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "nadc/dds/participant.hpp"
#include "nadc/dds/service.hpp"
#include "nadc/dds/types.hpp"

namespace {

namespace dds = nadc::dds;
using nadc::msg::RobotState;
using nadc::msg::WheelTorque;

double cpuSeconds(int who) {
  rusage u{};
  getrusage(who, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

int pong(const std::string& profile, int domain, long count) {
  dds::Participant p(profile, domain, "pong");
  auto* ping_topic = dds::topicOf<RobotState>(p, "bench/Ping");
  auto* pong_topic = dds::topicOf<WheelTorque>(p, "bench/Pong");
  dds::fdds::DataWriter* writer = p.writer(pong_topic, "lockstep_writer");
  std::mutex m;
  std::condition_variable cv;
  long answered = 0;
  dds::TakeListener<RobotState> listener([&](const RobotState& s, const dds::fdds::SampleInfo&) {
    WheelTorque w;  // answered from the listener: Fast DDS's own shortest path
    w.k(s.k());
    w.state_sent_ns(s.sent_ns());
    writer->write(&w);
    std::lock_guard lock(m);
    ++answered;
    cv.notify_all();
  });
  p.reader(ping_topic, "lockstep_reader", &listener);
  std::unique_lock lock(m);
  cv.wait_for(lock, std::chrono::seconds(120), [&] { return answered >= count; });
  lock.unlock();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return 0;
}

int ping(const std::string& profile, int domain, long count, long warmup, long robots) {
  dds::Participant p(profile, domain, "ping");
  auto* ping_topic = dds::topicOf<RobotState>(p, "bench/Ping");
  auto* pong_topic = dds::topicOf<WheelTorque>(p, "bench/Pong");
  dds::fdds::DataWriter* writer = p.writer(ping_topic, "lockstep_writer");
  std::mutex m;
  std::condition_variable cv;
  long answers = 0;  // of the current round
  long round = -1;
  dds::TakeListener<WheelTorque> listener([&](const WheelTorque& w, const dds::fdds::SampleInfo&) {
    std::lock_guard lock(m);
    if (w.k() == round) ++answers;
    cv.notify_all();
  });
  dds::fdds::DataReader* reader = p.reader(pong_topic, "lockstep_reader", &listener);
  const auto forever = [] { return true; };
  if (!dds::waitForReaders(writer, 1, std::chrono::seconds(30), forever) ||
      !dds::waitForWriters(reader, 1, std::chrono::seconds(30), forever)) {
    std::fprintf(stderr, "ping: pong did not match\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<std::size_t>(count));
  RobotState s;
  s.pose({1, 2, 3});
  auto t_measured = std::chrono::steady_clock::now();
  double cpu_measured = 0;
  for (long k = 0; k < count; ++k) {
    if (k == warmup) {
      t_measured = std::chrono::steady_clock::now();
      cpu_measured = cpuSeconds(RUSAGE_SELF);
    }
    {
      std::lock_guard lock(m);
      round = k;
      answers = 0;
    }
    const auto t0 = std::chrono::steady_clock::now();
    s.k(k);
    for (long r = 1; r <= robots; ++r) {
      s.robot_id(static_cast<std::uint32_t>(r));
      s.sent_ns(dds::steadyNowNs());
      writer->write(&s);
    }
    std::unique_lock lock(m);
    if (!cv.wait_for(lock, std::chrono::seconds(5), [&] { return answers == robots; })) {
      std::fprintf(stderr, "ping: round %ld: %ld of %ld answers\n", k, answers, robots);
      return 1;
    }
    const auto t1 = std::chrono::steady_clock::now();
    if (k >= warmup) rtt_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_measured).count();
  const double ping_cpu_s = cpuSeconds(RUSAGE_SELF) - cpu_measured;
  std::sort(rtt_us.begin(), rtt_us.end());
  const auto q = [&](double f) {
    return rtt_us[static_cast<std::size_t>(f * static_cast<double>(rtt_us.size() - 1))];
  };
  RobotState probe_s;
  WheelTorque probe_w;
  if (robots == 1) {
    std::printf(
        "plain Fast DDS ping-pong (RobotState %zu B -> WheelTorque %zu B, reliable, same "
        "profile), %zu samples:\n  round trip p50 %.1f us, p99 %.1f us, max %.1f us; one way "
        "~p50 %.1f us\n",
        RobotState::getCdrSerializedSize(probe_s), WheelTorque::getCdrSerializedSize(probe_w),
        rtt_us.size(), q(0.5), q(0.99), rtt_us.back(), q(0.5) / 2);
  } else {
    const double steps = static_cast<double>(rtt_us.size()) * static_cast<double>(robots);
    std::printf(
        "plain Fast DDS fleet rounds (%ld robots: %ld keyed RobotState out, every WheelTorque "
        "back), %zu rounds:\n  %.0f robot-steps/s; round p50 %.2f ms, p99 %.2f ms; ping CPU "
        "%.1f us per robot-step\n",
        robots, robots, rtt_us.size(), steps / wall_s, q(0.5) / 1e3, q(0.99) / 1e3,
        ping_cpu_s / steps * 1e6);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int domain = argc > 1 ? std::stoi(argv[1]) : 77;
  const long count = argc > 2 ? std::stol(argv[2]) : 5000;
  const std::string profile = nadc::dds::resolveProfileFile(argc > 3 ? argv[3] : "");
  const long robots = argc > 4 ? std::stol(argv[4]) : 1;
  if (count < 1 || robots < 1) {
    std::fprintf(stderr,
                 "usage: nadc_dds_pingpong [DOMAIN] [ROUNDS >= 1] [PROFILE] [ROBOTS >= 1]\n");
    return 2;
  }
  const long warmup = std::min(200L, count / 10);
  const pid_t child = fork();
  if (child == 0) _exit(pong(profile, domain, count * robots));
  int rc = 1;
  try {
    rc = ping(profile, domain, count, warmup, robots);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ping: %s\n", e.what());
  }
  int status = 0;
  waitpid(child, &status, 0);
  if (rc == 0 && robots > 1)  // the pong's whole run, start-up and discovery included
    std::printf("  pong CPU %.1f us per robot-step\n",
                cpuSeconds(RUSAGE_CHILDREN) / static_cast<double>(count * robots) * 1e6);
  return rc;
}
