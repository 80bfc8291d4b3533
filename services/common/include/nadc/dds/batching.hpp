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
#include <string>

#include "nadc/dds/participant.hpp"
#include "nadc/dds/types.hpp"

namespace nadc::dds {

/// A writer of the batch topic of `name` (lockstep) with `profile`.
template <class Msg>
fdds::DataWriter* batchWriterOf(Participant& participant, const std::string& name,
                                const std::string& profile) {
  return participant.writer(sampleTopicOf<Msg>(participant, name, /*batched=*/true), profile);
}

/// Writes Msg one per sample (realtime) or batched (lockstep); not thread-safe (one pass's
/// thread).
template <class Msg>
class SampleWriter {
 public:
  using Batch = typename BatchOf<Msg>::type;

  /// `single`: the writer of the per-robot topic; `batch`: of its batch topic, or nullptr
  /// (realtime: every sample is written at once on `single`).
  SampleWriter(fdds::DataWriter* single, fdds::DataWriter* batch)
      : single_(single), batch_writer_(batch) {}

  /// Realtime: writes `m`. Lockstep: queues it (a full batch is written at once).
  void write(const Msg& m) {
    ++samples_;
    if (batch_writer_ == nullptr) {
      single_->write(const_cast<Msg*>(&m));  // NOLINT: Fast DDS 2.9 takes void*, only reads it
      return;
    }
    if (used_ == 0) observed_ = matchedReaders(single_) > 0;
    if (observed_) single_->write(const_cast<Msg*>(&m));  // NOLINT: as above
    auto& samples = batch_.samples();
    if (used_ == samples.size()) {
      samples.push_back(m);
    } else {
      samples[used_] = m;  // copy-assigned into a slot kept from an earlier pass
    }
    if (++used_ == BatchOf<Msg>::kMax) flush();
  }

  /// Writes the queued samples as one batch (nothing when none is queued).
  void flush() {
    if (used_ == 0) return;
    auto& samples = batch_.samples();
    if (samples.size() > used_) samples.resize(used_);
    batch_writer_->write(&batch_);
    ++batches_;
    used_ = 0;
  }

  /// Waits until the per-robot and the batch writer have `count` readers together: a lockstep
  /// reader of either kind gets every sample written after that.
  bool waitForReaders(int count, std::chrono::milliseconds timeout,
                      const std::function<bool()>& keep_waiting) const {
    return dds::waitForReaders({single_, batch_writer_}, count, timeout, keep_waiting);
  }
  /// Waits (up to `timeout`) until every reader acknowledged every sample written.
  void waitForAcknowledgments(const eprosima::fastrtps::Duration_t& timeout) {
    if (batch_writer_ != nullptr) batch_writer_->wait_for_acknowledgments(timeout);
    single_->wait_for_acknowledgments(timeout);
  }

  /// The batch writer (lockstep), else the per-robot one: its GUID names this writer.
  fdds::DataWriter* primary() const { return batch_writer_ != nullptr ? batch_writer_ : single_; }
  fdds::DataWriter* single() const { return single_; }
  bool batched() const { return batch_writer_ != nullptr; }
  /// Samples written (or queued) so far, and the batches that carried them (lockstep).
  std::uint64_t samples() const { return samples_; }
  std::uint64_t batches() const { return batches_; }

 private:
  fdds::DataWriter* single_;
  fdds::DataWriter* batch_writer_;
  Batch batch_;
  std::size_t used_{0};   ///< samples of batch_ queued
  bool observed_{false};  ///< single_ has a reader this pass
  std::uint64_t samples_{0};
  std::uint64_t batches_{0};
};

}  // namespace nadc::dds
