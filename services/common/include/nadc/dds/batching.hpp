#pragma once
// Lockstep batches (docs/TOPICS.md, "Batches"): in lockstep the four per-step topics
// (RobotState, Reference, WheelTorque, EstimatorDiagnostics) travel as batches, one sample that
// carries what a process wrote in one pass for many robots, on the topic of the same name +
// "Batch". Fast DDS's cost is per sample and per reader (a datagram, a take, a
// heartbeat-acknowledgment exchange), not per byte: 100 robots paid it 12 times per robot-step
// (bench/fleet_bench.sh: 424 us of CPU per robot-step, 4 200-4 600 robot-steps/s). Realtime
// keeps one sample per robot, which its per-robot ownership, deadlines and shard filters need.
//
// Writers: SampleWriter::write() queues a sample into the pass's batch (a batch is written once
// it holds its type's bound) and flush() writes the rest. The per-robot topic is written too
// while it has a reader of its own (an observer such as `nadc echo`), so it still shows every
// sample from then on. Readers: TakeListener (types.hpp) unpacks a batch and calls its callback
// once per sample, with the batch's SampleInfo.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <string>

#include "nadc/dds/participant.hpp"
#include "nadc/dds/types.hpp"

namespace nadc::dds {

/// A writer of the batch topic of `name` (the control loop's), with the batch profile of `qos`;
/// nullptr unless `qos` is batched (lockstep).
template <class Msg>
fdds::DataWriter* batchWriterOf(Participant& participant, const std::string& name,
                                const QosProfiles& qos) {
  if (!qos.batched) return nullptr;
  return participant.writer(sampleTopicOf<Msg>(participant, name, true), qos.batch_writer);
}

/// A writer of the observers' log topic of `name`, likewise.
template <class Msg>
fdds::DataWriter* logWriterOf(Participant& participant, const std::string& name,
                              const QosProfiles& qos) {
  if (!qos.batched) return nullptr;
  return participant.writer(observerTopicOf<Msg>(participant, name, true), qos.batch_writer);
}

/// How long a sample may wait in an observers' log before it is written (lockstep; unless the
/// log fills first), and how many steps a log may span: the monitor judges a lockstep run's
/// samples a log at a time, and names the step of a change from it (10 steps: 0.5 s at T = 50 ms;
/// a log of 36 steps made it log the disturbance of t = 10 s at t = 11.00 s).
inline constexpr std::chrono::milliseconds kLogAfter{20};
inline constexpr long kLogSpanSteps = 10;

/// Writes Msg one per sample (realtime) or batched (lockstep); not thread-safe (one pass's
/// thread).
template <class Msg>
class SampleWriter {
 public:
  using Batch = typename BatchOf<Msg>::type;
  using Clock = std::chrono::steady_clock;

  /// `single`: the writer of the per-robot topic. Lockstep: `batch`, of its batch topic (the
  /// control loop's readers: written at each flush), and `log`, of its log topic (the
  /// observers': written once it is full, spans kLogSpanSteps or its oldest sample waited
  /// kLogAfter); either may be nullptr. Both nullptr (realtime): every sample is written at once
  /// on `single`.
  SampleWriter(fdds::DataWriter* single, fdds::DataWriter* batch, fdds::DataWriter* log = nullptr)
      : single_(single), batch_{batch}, log_{log} {}

  /// Realtime: writes `m`. Lockstep: queues it (a full batch or log is written at once).
  void write(const Msg& m) {
    ++samples_;
    if (batch_.writer == nullptr && log_.writer == nullptr) {
      single_->write(const_cast<Msg*>(&m));  // NOLINT: Fast DDS 2.9 takes void*, only reads it
      return;
    }
    if (!pass_started_) {
      observed_ = matchedReaders(single_) > 0;
      pass_started_ = true;
    }
    if (observed_) single_->write(const_cast<Msg*>(&m));  // NOLINT: as above
    if (batch_.writer != nullptr) batch_.add(m);
    if (log_.writer != nullptr) {
      if (log_.used == 0) {
        log_since_ = Clock::now();
        log_first_k_ = static_cast<long>(m.k());
      }
      log_.add(m);
      if (static_cast<long>(m.k()) - log_first_k_ >= kLogSpanSteps) log_.write();
    }
  }

  /// The end of a pass: writes the queued batch, and the log if its oldest sample has waited
  /// kLogAfter.
  void flush() {
    batch_.write();
    if (log_.used > 0 && Clock::now() - log_since_ >= kLogAfter) log_.write();
    pass_started_ = false;
  }
  /// Writes everything queued (a service about to wait, or at its end).
  void flushAll() {
    flush();
    log_.write();
  }
  /// When the log must be written (flush() after it), or Clock::time_point::max() if empty.
  Clock::time_point logDue() const {
    return log_.used > 0 ? log_since_ + kLogAfter : Clock::time_point::max();
  }

  /// Waits until the per-robot, batch and log writers have `count` readers together: a
  /// lockstep reader of any of them gets every sample written after that.
  bool waitForReaders(int count, std::chrono::milliseconds timeout,
                      const std::function<bool()>& keep_waiting) const {
    return dds::waitForReaders({single_, batch_.writer, log_.writer}, count, timeout, keep_waiting);
  }
  /// Waits (up to `timeout`) until every reader acknowledged every sample written.
  void waitForAcknowledgments(const eprosima::fastrtps::Duration_t& timeout) {
    for (fdds::DataWriter* w : {batch_.writer, log_.writer}) {
      if (w != nullptr) w->wait_for_acknowledgments(timeout);
    }
    single_->wait_for_acknowledgments(timeout);
  }

  /// The batch writer (lockstep), else the per-robot one: its GUID names this writer.
  fdds::DataWriter* primary() const { return batch_.writer != nullptr ? batch_.writer : single_; }
  /// Samples written (or queued) so far, and the batches that carried them to the control loop
  /// and to the observers (lockstep).
  std::uint64_t samples() const { return samples_; }
  std::uint64_t batches() const { return batch_.written; }
  std::uint64_t logBatches() const { return log_.written; }

 private:
  /// A batch being filled for one writer.
  struct Queue {
    fdds::DataWriter* writer;
    Batch batch{};
    std::size_t used{0};  ///< samples of batch queued
    std::uint64_t written{0};

    void add(const Msg& m) {
      auto& samples = batch.samples();
      if (used == samples.size()) {
        samples.push_back(m);
      } else {
        samples[used] = m;  // copy-assigned into a slot kept from an earlier pass
      }
      if (++used == BatchOf<Msg>::kMax) write();
    }
    void write() {
      if (used == 0) return;
      auto& samples = batch.samples();
      if (samples.size() > used) samples.resize(used);
      writer->write(&batch);
      ++written;
      used = 0;
    }
  };

  fdds::DataWriter* single_;
  Queue batch_;
  Queue log_;
  Clock::time_point log_since_{};  ///< when the log's oldest queued sample came
  long log_first_k_{0};            ///< its step
  bool pass_started_{false};
  bool observed_{false};  ///< single_ has a reader this pass
  std::uint64_t samples_{0};
};

}  // namespace nadc::dds
