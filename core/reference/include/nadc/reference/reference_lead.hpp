#pragma once
// How far the planner's references run ahead of the plant's states: on RobotState k the
// planner publishes Reference k + kReferenceLeadSteps (references 0 .. lead − 1 come before the
// first state), so the reference of every step is there before its state. The realtime
// controller reads the plant's progress from it (services/controller/controller_core.cpp).
namespace nadc {

inline constexpr long kReferenceLeadSteps = 2;

}  // namespace nadc
