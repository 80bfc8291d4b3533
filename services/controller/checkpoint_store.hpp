#pragma once
// The controller's checkpoints on disk: DIR/robot_<id>.ckpt per robot, loaded when a robot is
// first seen, written atomically (temp file, fsync, rename, fsync of the directory) by a
// background thread. The control thread only copies the state into a slot preallocated per
// robot; when the previous write of that robot is still running, the copy is skipped and
// counted, so a slow disk never stalls the loop.
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "nadc/record/controller_checkpoint.hpp"

namespace nadc::controller {

class CheckpointStore {
 public:
  /// Creates `dir` if missing (throws std::runtime_error naming it when it cannot).
  CheckpointStore(std::filesystem::path dir, const ControllerConfig& config);
  /// Writes what is staged, then stops the writer thread.
  ~CheckpointStore();
  CheckpointStore(const CheckpointStore&) = delete;
  CheckpointStore& operator=(const CheckpointStore&) = delete;

  /// The robot's checkpoint, or nullptr when there is none or it is refused (logged with the
  /// reason: the robot then starts cold).
  std::unique_ptr<ControllerCheckpoint> load(std::uint32_t robot_id) const;
  /// Control thread: stages the state after step k. No I/O, no allocation after the robot's
  /// first call; skipped (counted) while this robot's previous checkpoint is being written.
  void offer(std::uint32_t robot_id, std::int64_t k, const ControllerState& state);
  /// Clean stop: stages the state, waiting for a running write if needed, and waits until
  /// every staged checkpoint is on disk.
  void save(std::uint32_t robot_id, std::int64_t k, const ControllerState& state);
  /// "N written (B bytes each), write time mean/max, S skipped".
  std::string summary() const;
  /// Checkpoints that could not be written (each logged once: the first).
  std::uint64_t failedWrites() const;

 private:
  struct Slot {
    std::unique_ptr<ControllerCheckpoint> staged = std::make_unique<ControllerCheckpoint>();
    bool pending{false};  ///< staged holds a state not yet written
    bool writing{false};  ///< the writer thread is reading staged
  };

  std::filesystem::path pathOf(std::uint32_t robot_id) const;
  Slot& slot(std::uint32_t robot_id);  // under mutex_
  void stage(Slot& s, std::uint32_t robot_id, std::int64_t k, const ControllerState& state);
  void writerLoop();
  bool writeFile(std::uint32_t robot_id);  // writer thread, outside the lock

  std::filesystem::path dir_;
  ControllerConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::uint32_t, Slot> slots_;
  bool stopping_{false};
  std::vector<std::uint8_t> buffer_;  ///< the writer thread's encoding, checkpointBytes() long
  std::uint64_t written_{0}, skipped_{0}, failed_{0};
  double write_ms_total_{0}, write_ms_max_{0};
  std::thread writer_;
};

}  // namespace nadc::controller
