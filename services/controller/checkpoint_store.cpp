#include "checkpoint_store.hpp"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace nadc::controller {
namespace {

std::string errnoText() { return std::strerror(errno); }

// write(2) until done; false on an error (errno set).
bool writeAll(int fd, const std::uint8_t* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

CheckpointStore::CheckpointStore(std::filesystem::path dir, const ControllerConfig& config)
    : dir_(std::move(dir)), config_(config), buffer_(checkpointBytes()) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw std::runtime_error("--checkpoint-dir " + dir_.string() + ": " +
                             (ec ? ec.message() : "not a directory"));
  writer_ = std::thread([this] { writerLoop(); });
}

CheckpointStore::~CheckpointStore() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  writer_.join();
}

std::filesystem::path CheckpointStore::pathOf(std::uint32_t robot_id) const {
  return dir_ / ("robot_" + std::to_string(robot_id) + ".ckpt");
}

std::unique_ptr<ControllerCheckpoint> CheckpointStore::load(std::uint32_t robot_id) const {
  const std::filesystem::path path = pathOf(robot_id);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    spdlog::info("robot {}: no checkpoint {}, cold start", robot_id, path.string());
    return nullptr;
  }
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  auto checkpoint = std::make_unique<ControllerCheckpoint>();
  const CheckpointCheck check =
      decodeCheckpoint(bytes, checkpointIdentity(config_, robot_id), *checkpoint);
  if (!check.ok()) {
    spdlog::warn("robot {}: checkpoint {} refused ({}), cold start", robot_id, path.string(),
                 check.reason);
    return nullptr;
  }
  const KalmanTunerState& kf = checkpoint->state.kalman;
  spdlog::info(
      "robot {}: resumed from checkpoint at k = {}, {} updates, {} gated, {} resets, "
      "trace(P) = {:.4g} ({})",
      robot_id, checkpoint->k, kf.updates, kf.gated, kf.resets, kf.trace, path.string());
  return checkpoint;
}

CheckpointStore::Slot& CheckpointStore::slot(std::uint32_t robot_id) {
  return slots_[robot_id];  // allocates once per robot, on its first checkpoint
}

void CheckpointStore::stage(Slot& s, std::uint32_t robot_id, std::int64_t k,
                            const ControllerState& state) {
  exportCheckpoint(config_, robot_id, k, state, *s.staged);
  s.pending = true;
}

void CheckpointStore::offer(std::uint32_t robot_id, std::int64_t k, const ControllerState& state) {
  {
    std::lock_guard lock(mutex_);
    Slot& s = slot(robot_id);
    if (s.writing) {
      ++skipped_;
      return;
    }
    stage(s, robot_id, k, state);
  }
  changed_.notify_all();
}

void CheckpointStore::save(std::uint32_t robot_id, std::int64_t k, const ControllerState& state) {
  std::unique_lock lock(mutex_);
  Slot& s = slot(robot_id);
  changed_.wait(lock, [&] { return !s.writing; });
  stage(s, robot_id, k, state);
  changed_.notify_all();
  changed_.wait(lock, [&] { return !s.pending && !s.writing; });
}

void CheckpointStore::writerLoop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    Slot* next = nullptr;
    std::uint32_t id = 0;
    changed_.wait(lock, [&] {
      for (auto& [robot_id, s] : slots_) {
        if (s.pending) {
          next = &s;
          id = robot_id;
          return true;
        }
      }
      return stopping_;
    });
    if (!next) return;  // stopping, nothing staged
    next->pending = false;
    next->writing = true;
    lock.unlock();
    const auto t0 = std::chrono::steady_clock::now();
    encodeCheckpoint(*next->staged, buffer_);
    const bool ok = writeFile(id);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    lock.lock();
    next->writing = false;
    if (ok) {
      ++written_;
      write_ms_total_ += ms;
      write_ms_max_ = std::max(write_ms_max_, ms);
    } else {
      ++failed_;
    }
    changed_.notify_all();
  }
}

bool CheckpointStore::writeFile(std::uint32_t robot_id) {
  const std::filesystem::path path = pathOf(robot_id);
  // A temporary file of this write only (mkostemp: O_EXCL on a fresh name). A primary and its
  // standby may share the folder (the primary then resumes from the standby's state), and in
  // containers both are often pid 7: a name made of the pid let one rename the other's file.
  std::string temp = path.string() + ".tmp.XXXXXX";
  const auto fail = [&](const char* what) {
    const std::string why = errnoText();
    if (failed_ == 0)
      spdlog::warn("robot {}: checkpoint {} not written: {} ({})", robot_id, path.string(), what,
                   why);
    return false;
  };
  const auto discard = [&](const char* what) {  // the temporary file goes; errno is kept
    const int saved = errno;
    ::unlink(temp.c_str());
    errno = saved;
    return fail(what);
  };
  const int fd = ::mkostemp(temp.data(), O_CLOEXEC);
  if (fd < 0) return fail("mkostemp");
  const bool written =
      ::fchmod(fd, 0644) == 0 && writeAll(fd, buffer_.data(), buffer_.size()) && ::fsync(fd) == 0;
  const int saved_errno = errno;
  ::close(fd);
  errno = saved_errno;
  if (!written) return discard("write/fsync");
  // rename(2) is atomic: a reader sees the old file or the new one, never a partial one.
  if (::rename(temp.c_str(), path.c_str()) != 0) return discard("rename");
  // The rename itself is durable only once the directory is synced.
  const int dir_fd = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
  return true;
}

std::uint64_t CheckpointStore::failedWrites() const {
  std::lock_guard lock(mutex_);
  return failed_;
}

std::string CheckpointStore::summary() const {
  std::lock_guard lock(mutex_);
  return fmt::format(
      "checkpoints in {}: {} written ({} bytes each), write time mean {:.2f} ms, max {:.2f} ms, "
      "{} skipped (a write was running), {} failed",
      dir_.string(), written_, checkpointBytes(),
      written_ ? write_ms_total_ / static_cast<double>(written_) : 0.0, write_ms_max_, skipped_,
      failed_);
}

}  // namespace nadc::controller
