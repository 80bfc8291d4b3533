#include "plant_claim.hpp"

#include <algorithm>
#include <charconv>
#include <iterator>

#include "nadc/scenario/robot_set.hpp"

namespace nadc::plant {

namespace {
constexpr std::string_view kPrefix = "nadc-plant robots=";
constexpr std::string_view kStarted = " started_ns=";
}  // namespace

std::string encodeClaim(const PlantClaim& claim) {
  return std::string(kPrefix) + formatRobotSet(claim.robots) + std::string(kStarted) +
         std::to_string(claim.started_ns);
}

std::optional<PlantClaim> decodeClaim(std::string_view user_data) {
  if (user_data.substr(0, kPrefix.size()) != kPrefix) return std::nullopt;
  user_data.remove_prefix(kPrefix.size());
  const std::size_t at = user_data.find(kStarted);
  if (at == std::string_view::npos) return std::nullopt;
  std::string why;
  auto robots = parseRobotSet(std::string(user_data.substr(0, at)), kMaxRobotId, why);
  const std::string_view started = user_data.substr(at + kStarted.size());
  PlantClaim claim;
  const auto [end, ec] =
      std::from_chars(started.data(), started.data() + started.size(), claim.started_ns);
  if (!robots || ec != std::errc() || end != started.data() + started.size()) return std::nullopt;
  claim.robots = std::move(*robots);
  return claim;
}

std::vector<std::uint32_t> sharedRobots(const PlantClaim& a, const PlantClaim& b) {
  std::vector<std::uint32_t> both;
  std::set_intersection(a.robots.begin(), a.robots.end(), b.robots.begin(), b.robots.end(),
                        std::back_inserter(both));
  return both;
}

bool givesWay(const PlantClaim& mine, const PlantClaim& other, bool mine_guid_larger) {
  if (mine.started_ns != other.started_ns) return mine.started_ns > other.started_ns;
  return mine_guid_larger;
}

}  // namespace nadc::plant
