#pragma once
// Which plant run a robot's RobotState belongs to. A run is one plant process: its RobotState
// writer. A restarted plant is a new writer whose k starts again (from 0), so a service that
// keeps per-run state (last k answered, references published) must start over for it, and it
// cannot tell a new run from k alone (a plant killed at k = 0 restarts at k = 0 too).
// Called from DDS listener threads: thread-safe.
#include <cstdint>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <map>
#include <mutex>
#include <set>

namespace nadc::dds {

/// Queued by a listener right before the first RobotState of a new run.
struct NewPlantRun {
  std::uint32_t robot_id{0};
  long k{0};  ///< the new run's first step seen
};

class PlantRuns {
 public:
  /// True when `info` comes from another writer than robot `robot_id`'s previous RobotState
  /// (that writer's run is over). The first RobotState of a robot is not a new run: there is
  /// nothing to start over.
  bool isNewRun(std::uint32_t robot_id, const eprosima::fastdds::dds::SampleInfo& info) {
    std::lock_guard lock(mutex_);
    auto [it, first] = writers_.try_emplace(robot_id, info.publication_handle);
    if (first || it->second == info.publication_handle) return false;
    it->second = info.publication_handle;
    return true;
  }

  /// The plant processes (RobotState writers) of the robots seen, each counted once: a
  /// process may simulate many robots.
  std::size_t plants() {
    std::lock_guard lock(mutex_);
    std::set<eprosima::fastdds::dds::InstanceHandle_t> distinct;
    for (const auto& [id, writer] : writers_) distinct.insert(writer);
    return distinct.size();
  }

 private:
  std::mutex mutex_;
  std::map<std::uint32_t, eprosima::fastdds::dds::InstanceHandle_t> writers_;
};

}  // namespace nadc::dds
