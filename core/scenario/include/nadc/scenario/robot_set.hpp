#pragma once
// A set of robot ids as a command line gives it: "7", "1-200", "1,3,10-12". Ids are ≥ 1 (0
// addresses every robot in a Disturbance) and at most kMaxRobotId; the set is sorted, without
// duplicates, and at most `max_count` robots (the sized limit of a fleet).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace nadc {

inline constexpr std::uint32_t kMaxRobotId = 1000000;

/// The ids of `text`, sorted; nullopt (and `why`) when a part is not a number or a range a-b
/// with 1 ≤ a ≤ b ≤ kMaxRobotId, an id repeats, or there are more than `max_count`.
std::optional<std::vector<std::uint32_t>> parseRobotSet(const std::string& text,
                                                        std::size_t max_count, std::string& why);

/// The set as text, ranges folded: {1,2,3,7} → "1-3,7".
std::string formatRobotSet(const std::vector<std::uint32_t>& ids);

/// The position of `id` in the sorted set `ids`; nullopt when it is not in the set.
std::optional<std::size_t> robotIndex(const std::vector<std::uint32_t>& ids, std::uint32_t id);

/// A participant's name for a role serving `ids`: "plant_7" for one robot, "plant_1+" for more.
std::string participantName(const std::string& role, const std::vector<std::uint32_t>& ids);

/// Shard I of N of a fleet: the robots with robot_id mod N = I (a controller serves one).
struct Shard {
  std::uint32_t index{0};
  std::uint32_t count{1};
  bool owns(std::uint32_t robot_id) const { return robot_id % count == index; }
};
inline constexpr std::uint32_t kMaxShards = 64;

/// "I/N" with 0 ≤ I < N ≤ kMaxShards; nullopt (and `why`) otherwise.
std::optional<Shard> parseShard(const std::string& text, std::string& why);

}  // namespace nadc
