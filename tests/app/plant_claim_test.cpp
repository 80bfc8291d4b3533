// The robots a plant process announces (USER_DATA) and which of two overlapping plants refuses.
#include "plant_claim.hpp"

#include <gtest/gtest.h>

namespace nadc::plant {
namespace {

TEST(PlantClaim, round_trips_through_its_text) {
  const PlantClaim claim{{1, 2, 3, 7, 200}, 1765800000123456789};
  const std::string text = encodeClaim(claim);
  EXPECT_EQ(text, "nadc-plant robots=1-3,7,200 started_ns=1765800000123456789");
  const auto back = decodeClaim(text);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->robots, claim.robots);
  EXPECT_EQ(back->started_ns, claim.started_ns);
}

TEST(PlantClaim, other_user_data_and_malformed_claims_are_not_claims) {
  EXPECT_FALSE(decodeClaim(""));
  EXPECT_FALSE(decodeClaim("nadc-controller"));
  EXPECT_FALSE(decodeClaim("nadc-plant robots=1-3"));
  EXPECT_FALSE(decodeClaim("nadc-plant robots=3-1 started_ns=5"));
  EXPECT_FALSE(decodeClaim("nadc-plant robots=1 started_ns=5x"));
  EXPECT_FALSE(decodeClaim("nadc-plant robots= started_ns=5"));
}

TEST(PlantClaim, the_later_process_gives_way_on_shared_robots) {
  const PlantClaim early{{1, 2, 3, 4}, 100}, late{{4, 5}, 200}, apart{{9}, 50};
  EXPECT_EQ(sharedRobots(early, late), (std::vector<std::uint32_t>{4}));
  EXPECT_TRUE(sharedRobots(early, apart).empty());
  EXPECT_TRUE(givesWay(late, early, false));
  EXPECT_FALSE(givesWay(early, late, true));
  // Same start time: exactly one of the two gives way (the larger GUID).
  const PlantClaim twin{{4}, 100};
  EXPECT_NE(givesWay(early, twin, true), givesWay(twin, early, false));
}

}  // namespace
}  // namespace nadc::plant
