// PlanRequest ↔ PlanSpec and GateLevel ↔ GateLevelCode (services/common conversions), the one
// conversion each side uses. Every kind, level and field survives the round trip; an unknown
// kind or level from the wire is refused.
#include <gtest/gtest.h>

#include <string>

#include "nadc/dds/conversions.hpp"

namespace nadc::dds {
namespace {

PlanSpec sample(PlanKind kind) {
  PlanSpec s;
  s.kind = kind;
  s.speed_mps = 0.7;
  s.accel_mps2 = 0.3;
  s.amplitude_x_m = 2.5;
  s.amplitude_y_m = 1.5;
  s.radius_m = 1.25;
  s.heading_rad = -0.4;
  s.origin_x_m = 3.0;
  s.origin_y_m = -2.0;
  s.waypoints_m = {{0.0, 0.0}, {1.0, 0.5}, {2.0, -1.0}};
  return s;
}

TEST(PlanConversions, EveryKindAndFieldSurvivesTheRoundTrip) {
  for (const PlanKind kind :
       {PlanKind::kFigureEight, PlanKind::kCircle, PlanKind::kLine, PlanKind::kWaypoints}) {
    const PlanSpec in = sample(kind);
    std::string why;
    const auto out = toCore(toMsg(in), why);
    ASSERT_TRUE(out) << planKindName(kind) << ": " << why;
    EXPECT_EQ(out->kind, in.kind);
    EXPECT_EQ(out->speed_mps, in.speed_mps);
    EXPECT_EQ(out->accel_mps2, in.accel_mps2);
    EXPECT_EQ(out->amplitude_x_m, in.amplitude_x_m);
    EXPECT_EQ(out->amplitude_y_m, in.amplitude_y_m);
    EXPECT_EQ(out->radius_m, in.radius_m);
    EXPECT_EQ(out->heading_rad, in.heading_rad);
    EXPECT_EQ(out->origin_x_m, in.origin_x_m);
    EXPECT_EQ(out->origin_y_m, in.origin_y_m);
    EXPECT_EQ(out->waypoints_m, in.waypoints_m);
  }
}

TEST(PlanConversions, TheMessageKindsAreTheIdlOnes) {
  EXPECT_EQ(toMsg(sample(PlanKind::kFigureEight)).kind(), msg::PLAN_FIGURE8);
  EXPECT_EQ(toMsg(sample(PlanKind::kCircle)).kind(), msg::PLAN_CIRCLE);
  EXPECT_EQ(toMsg(sample(PlanKind::kLine)).kind(), msg::PLAN_LINE);
  EXPECT_EQ(toMsg(sample(PlanKind::kWaypoints)).kind(), msg::PLAN_WAYPOINTS);
}

TEST(PlanConversions, AnUnknownKindIsRefusedWithTheReason) {
  msg::PlanRequest r = toMsg(sample(PlanKind::kCircle));
  r.kind(static_cast<msg::PlanKind>(17));  // what a rogue writer's CDR can carry
  std::string why;
  EXPECT_FALSE(toCore(r, why));
  EXPECT_EQ(why, "unknown plan kind");
}

TEST(GateConversions, EveryLevelSurvivesTheRoundTripAndAnUnknownCodeIsNone) {
  for (const GateLevel level :
       {GateLevel::kNominal, GateLevel::kDegraded, GateLevel::kStop, GateLevel::kEstop})
    EXPECT_EQ(toCore(toMsg(level)), level) << gateLevelName(level);
  EXPECT_EQ(toMsg(GateLevel::kEstop), msg::GATE_LEVEL_ESTOP);
  EXPECT_FALSE(toCore(static_cast<msg::GateLevelCode>(9)));  // a rogue writer's CDR
}

TEST(HealthConversions, EveryLevelSurvivesTheRoundTripAndAnUnknownOneIsNone) {
  for (const HealthLevel level : {HealthLevel::kOk, HealthLevel::kDegraded, HealthLevel::kFault})
    EXPECT_EQ(toCore(toMsg(level)), level) << healthLevelName(level);
  EXPECT_EQ(toMsg(HealthLevel::kDegraded), msg::HEALTH_DEGRADED);
  EXPECT_FALSE(toCore(static_cast<msg::HealthLevel>(7)));  // a rogue writer's CDR
}

}  // namespace
}  // namespace nadc::dds
