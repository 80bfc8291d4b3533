// Plain Fast DDS ping-pong over the default nadc profile, with the message sizes of the
// control loop (RobotState out, WheelTorque back): the floor under nadc's state → torque
// round trip. Two processes (the pong side is a forked child); run it inside a private
// network namespace (bench/dds_bench.sh does). With ROBOTS > 1, each round is a fleet's
// lockstep step: ROBOTS keyed states out, every torque back, then the next round; it prints
// robot-steps per second and CPU per robot-step, the floor under `nadc up --robots N`. With
// `batched`, a round is one RobotStateBatch of ROBOTS states out and one WheelTorqueBatch back
// (what nadc's lockstep sends: services/common/include/nadc/dds/batching.hpp), with the batch
// profiles.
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
using nadc::msg::RobotStateBatch;
using nadc::msg::WheelTorque;
using nadc::msg::WheelTorqueBatch;

WheelTorque answer(const RobotState& s) {
  WheelTorque w;
  w.robot_id(s.robot_id());
  w.k(s.k());
  w.state_sent_ns(s.sent_ns());
  return w;
}

double cpuSeconds(int who) {
  rusage u{};
  getrusage(who, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

int pong(const std::string& profile, int domain, long count, bool batched) {
  dds::Participant p(profile, domain, "pong");
  std::mutex m;
  std::condition_variable cv;
  long answered = 0;
  const auto counted = [&](long n) {
    std::lock_guard lock(m);
    answered += n;
    cv.notify_all();
  };
  // Answered from the listener: Fast DDS's own shortest path.
  dds::fdds::DataWriter* writer = nullptr;
  WheelTorqueBatch answers;
  dds::TakeListener<RobotState> single([&](const RobotState& s, const dds::fdds::SampleInfo&) {
    WheelTorque w = answer(s);
    writer->write(&w);
    counted(1);
  });
  dds::TakeListener<RobotStateBatch> batch(
      [&](const RobotStateBatch& b, const dds::fdds::SampleInfo&) {
        answers.samples().clear();
        for (const RobotState& s : b.samples()) answers.samples().push_back(answer(s));
        writer->write(&answers);
        counted(static_cast<long>(b.samples().size()));
      });
  if (batched) {
    writer =
        p.writer(dds::topicOf<WheelTorqueBatch>(p, "bench/PongBatch"), "lockstep_batch_writer");
    p.reader(dds::topicOf<RobotStateBatch>(p, "bench/PingBatch"), "lockstep_batch_reader", &batch);
  } else {
    writer = p.writer(dds::topicOf<WheelTorque>(p, "bench/Pong"), "lockstep_writer");
    p.reader(dds::topicOf<RobotState>(p, "bench/Ping"), "lockstep_reader", &single);
  }
  std::unique_lock lock(m);
  cv.wait_for(lock, std::chrono::seconds(120), [&] { return answered >= count; });
  lock.unlock();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return 0;
}

int ping(const std::string& profile, int domain, long count, long warmup, long robots,
         bool batched) {
  dds::Participant p(profile, domain, "ping");
  std::mutex m;
  std::condition_variable cv;
  long answers = 0;  // of the current round
  long round = -1;
  // Each torque of a batch is counted on its own, as nadc's readers unpack it (takeEach).
  dds::TakeListener<WheelTorque> listener(
      [&](const WheelTorque& w, const dds::fdds::SampleInfo&) {
        std::lock_guard lock(m);
        if (w.k() == round) ++answers;
      },
      batched, [&] { cv.notify_all(); });
  dds::fdds::DataWriter* writer =
      batched
          ? p.writer(dds::topicOf<RobotStateBatch>(p, "bench/PingBatch"), "lockstep_batch_writer")
          : p.writer(dds::topicOf<RobotState>(p, "bench/Ping"), "lockstep_writer");
  dds::fdds::DataReader* reader =
      batched ? p.reader(dds::topicOf<WheelTorqueBatch>(p, "bench/PongBatch"),
                         "lockstep_batch_reader", &listener)
              : p.reader(dds::topicOf<WheelTorque>(p, "bench/Pong"), "lockstep_reader", &listener);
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
  RobotStateBatch states;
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
    states.samples().clear();
    for (long r = 1; r <= robots; ++r) {
      s.robot_id(static_cast<std::uint32_t>(r));
      s.sent_ns(dds::steadyNowNs());
      if (batched) {
        states.samples().push_back(s);
      } else {
        writer->write(&s);
      }
    }
    if (batched) writer->write(&states);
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
        "plain Fast DDS fleet rounds (%ld robots: %s), %zu rounds:\n  %.0f robot-steps/s; "
        "round p50 %.2f ms, p99 %.2f ms; ping CPU %.1f us per robot-step\n",
        robots,
        batched ? "one RobotStateBatch out, one WheelTorqueBatch back"
                : "keyed RobotStates out, every WheelTorque back",
        rtt_us.size(), steps / wall_s, q(0.5) / 1e3, q(0.99) / 1e3, ping_cpu_s / steps * 1e6);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int domain = argc > 1 ? std::stoi(argv[1]) : 77;
  const long count = argc > 2 ? std::stol(argv[2]) : 5000;
  const std::string profile = nadc::dds::resolveProfileFile(argc > 3 ? argv[3] : "");
  const long robots = argc > 4 ? std::stol(argv[4]) : 1;
  const bool batched = argc > 5 && std::string(argv[5]) == "batched";
  if (count < 1 || robots < 1 || (argc > 5 && !batched) ||
      (batched && robots > static_cast<long>(nadc::msg::ROBOT_STATE_BATCH_MAX))) {
    std::fprintf(stderr,
                 "usage: nadc_dds_pingpong [DOMAIN] [ROUNDS >= 1] [PROFILE] [ROBOTS >= 1] "
                 "[batched (ROBOTS <= %u)]\n",
                 static_cast<unsigned>(nadc::msg::ROBOT_STATE_BATCH_MAX));
    return 2;
  }
  const long warmup = std::min(200L, count / 10);
  const pid_t child = fork();
  if (child == 0) _exit(pong(profile, domain, count * robots, batched));
  int rc = 1;
  try {
    rc = ping(profile, domain, count, warmup, robots, batched);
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
