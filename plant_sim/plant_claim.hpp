#pragma once
// Which robots a plant process simulates, as it announces them in its participant's USER_DATA
// (seen by every participant on discovery). Two plant processes must never simulate the same
// robot: both would publish its RobotState, and every reader would take the two runs for one.
// The process that started later refuses to run; the earlier one keeps its robots.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nadc::plant {

struct PlantClaim {
  std::vector<std::uint32_t> robots;  ///< sorted
  std::int64_t started_ns{0};         ///< [ns] system clock, when the process started
};

/// "nadc-plant robots=1-3,7 started_ns=…".
std::string encodeClaim(const PlantClaim& claim);
/// The claim of `user_data`; nullopt when it is not a plant's claim or is malformed.
std::optional<PlantClaim> decodeClaim(std::string_view user_data);
/// The robots of both (sorted).
std::vector<std::uint32_t> sharedRobots(const PlantClaim& a, const PlantClaim& b);
/// Whether `mine` must give way to `other` (it started later; on equal times the one with
/// the larger participant GUID, `mine_guid_larger`, gives way).
bool givesWay(const PlantClaim& mine, const PlantClaim& other, bool mine_guid_larger);

}  // namespace nadc::plant
