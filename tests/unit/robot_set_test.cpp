// Robot sets as the command lines give them (--robots of nadc-plant, nadc-planner, nadc sim).
#include "nadc/scenario/robot_set.hpp"

#include <gtest/gtest.h>

namespace nadc {
namespace {

std::vector<std::uint32_t> parsed(const std::string& text, std::size_t max = 1000) {
  std::string why;
  const auto ids = parseRobotSet(text, max, why);
  EXPECT_TRUE(ids) << text << ": " << why;
  return ids ? *ids : std::vector<std::uint32_t>{};
}

std::string refused(const std::string& text, std::size_t max = 1000) {
  std::string why;
  EXPECT_FALSE(parseRobotSet(text, max, why)) << text;
  return why;
}

TEST(RobotSet, SingleIdsRangesAndListsAreSortedSets) {
  EXPECT_EQ(parsed("7"), (std::vector<std::uint32_t>{7}));
  EXPECT_EQ(parsed("1-4"), (std::vector<std::uint32_t>{1, 2, 3, 4}));
  EXPECT_EQ(parsed("10-11,3,5"), (std::vector<std::uint32_t>{3, 5, 10, 11}));
  EXPECT_EQ(parsed("1-200").size(), 200u);
  EXPECT_EQ(parsed("1000000"), (std::vector<std::uint32_t>{1000000}));
}

TEST(RobotSet, BadTextIsRefusedNamingThePart) {
  EXPECT_NE(refused("").find("empty"), std::string::npos);
  EXPECT_NE(refused("0").find("'0'"), std::string::npos);  // 0 means "every robot"
  EXPECT_NE(refused("1,x").find("'x'"), std::string::npos);
  EXPECT_NE(refused("1-").find("'1-'"), std::string::npos);
  EXPECT_NE(refused("-3").find("'-3'"), std::string::npos);
  EXPECT_NE(refused("1,,2").find("''"), std::string::npos);
  EXPECT_NE(refused("5-2").find("ends before it starts"), std::string::npos);
  EXPECT_NE(refused("1000001").find("1000001"), std::string::npos);
  EXPECT_NE(refused("4294967297").find("4294967297"), std::string::npos);
  EXPECT_NE(refused("1-3,2").find("robot 2 is in"), std::string::npos);
}

TEST(RobotSet, MoreThanTheFleetLimitIsRefused) {
  EXPECT_EQ(parsed("1-10", 10).size(), 10u);
  EXPECT_NE(refused("1-11", 10).find("more than 10 robots"), std::string::npos);
  EXPECT_NE(refused("1-6,20-24", 10).find("more than 10"), std::string::npos);
  EXPECT_NE(refused("1-1000000", 1000).find("more than 1000"), std::string::npos);
}

TEST(RobotSet, FormatFoldsRangesAndRoundTrips) {
  EXPECT_EQ(formatRobotSet({1, 2, 3, 7}), "1-3,7");
  EXPECT_EQ(formatRobotSet({1, 2, 5}), "1,2,5");
  EXPECT_EQ(formatRobotSet({4}), "4");
  for (const std::string text : {"1-3,7", "1,2,5", "9", "1-200", "2,4-6,8-10"})
    EXPECT_EQ(formatRobotSet(parsed(text)), text);
}

TEST(RobotSet, IndexIsThePositionInTheSortedSetAndNameFollowsTheSet) {
  const std::vector<std::uint32_t> ids{2, 5, 9, 200};
  for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(robotIndex(ids, ids[i]), i);
  for (const std::uint32_t absent : {0u, 1u, 3u, 10u, 201u}) EXPECT_FALSE(robotIndex(ids, absent));
  EXPECT_FALSE(robotIndex({}, 1));
  EXPECT_EQ(participantName("plant", {7}), "plant_7");
  EXPECT_EQ(participantName("planner", ids), "planner_2+");
}

TEST(Shard, ParsesIOfNAndOwnsRobotIdModN) {
  std::string why;
  const auto s = parseShard("1/3", why);
  ASSERT_TRUE(s) << why;
  EXPECT_EQ(s->index, 1u);
  EXPECT_EQ(s->count, 3u);
  EXPECT_TRUE(s->owns(1) && s->owns(4) && s->owns(7));
  EXPECT_FALSE(s->owns(3) || s->owns(5) || s->owns(6));
  // Every robot is in exactly one shard.
  for (std::uint32_t id = 1; id <= 100; ++id) {
    int owners = 0;
    for (std::uint32_t i = 0; i < 3; ++i) owners += Shard{i, 3}.owns(id) ? 1 : 0;
    EXPECT_EQ(owners, 1) << id;
  }
  for (const char* bad : {"", "1", "2/2", "0/0", "0/65", "a/2", "1/2/3", "-1/2", "1/"}) {
    EXPECT_FALSE(parseShard(bad, why)) << bad;
    EXPECT_NE(why.find('\''), std::string::npos) << why;
  }
  parseShard("2/2", why);
  EXPECT_NE(why.find("below N"), std::string::npos) << why;
}

}  // namespace
}  // namespace nadc
