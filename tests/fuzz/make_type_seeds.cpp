// Writes one valid serialized sample of every topic type (prefixed with the type byte of
// fuzz_types) into corpus/fuzz_types/. Run once when a type changes:
//   build-clang/bin/nadc_make_type_seeds tests/fuzz/corpus/fuzz_types
#include <fastdds/rtps/common/SerializedPayload.h>

#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "nadc/dds/types.hpp"

namespace {

template <class Msg>
void write(const std::string& dir, int index, const char* name, Msg sample) {
  typename nadc::dds::TypeOf<Msg>::type type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  if (!type.serialize(&sample, &payload)) throw std::runtime_error("serialize failed");
  std::ofstream out(dir + "/" + name + ".bin", std::ios::binary);
  const char prefix = static_cast<char>(index);
  out.write(&prefix, 1);
  out.write(reinterpret_cast<const char*>(payload.data), payload.length);
  // A truncated copy too: the fuzzer starts from both sides of the boundary.
  std::ofstream cut(dir + "/" + name + "_truncated.bin", std::ios::binary);
  cut.write(&prefix, 1);
  cut.write(reinterpret_cast<const char*>(payload.data), payload.length / 2);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: nadc_make_type_seeds DIR\n";
    return 2;
  }
  const std::string dir = argv[1];
  nadc::msg::RobotState state;
  state.robot_id(1);
  write(dir, 0, "robot_state", state);
  write(dir, 1, "reference", nadc::msg::Reference{});
  write(dir, 2, "wheel_torque", nadc::msg::WheelTorque{});
  nadc::msg::EstimatorDiagnostics diagnostics;
  diagnostics.p_diag(std::vector<double>(100, 1.0));
  write(dir, 3, "diagnostics", diagnostics);
  nadc::msg::HealthStatus health;
  health.service("controller");
  nadc::msg::HealthReason reason;
  reason.code("nis_high");
  reason.detail("NIS above the 99 % bound");
  health.reasons().push_back(reason);
  write(dir, 4, "health_status", health);
  write(dir, 5, "disturbance", nadc::msg::Disturbance{});
  write(dir, 6, "plan_request", nadc::msg::PlanRequest{});
  nadc::msg::GateRequest gate_request;
  gate_request.reason("person in the aisle");
  write(dir, 7, "gate_request", gate_request);
  write(dir, 8, "gate_status", nadc::msg::GateStatus{});
  // Batches of two samples each (the states and diagnostics above).
  nadc::msg::RobotStateBatch states;
  states.samples({state, state});
  write(dir, 9, "robot_state_batch", states);
  nadc::msg::ReferenceBatch references;
  references.samples(std::vector<nadc::msg::Reference>(2));
  write(dir, 10, "reference_batch", references);
  nadc::msg::WheelTorqueBatch torques;
  torques.samples(std::vector<nadc::msg::WheelTorque>(2));
  write(dir, 11, "wheel_torque_batch", torques);
  nadc::msg::EstimatorDiagnosticsBatch diags;
  diags.samples({diagnostics, diagnostics});
  write(dir, 12, "diagnostics_batch", diags);
  return 0;
}
