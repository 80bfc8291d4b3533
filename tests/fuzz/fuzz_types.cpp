// libFuzzer target: every topic type's deserializer, through the SafeTypeSupport the
// services register. The first input byte picks the type, the rest is the serialized
// payload (encapsulation header included). deserialize() must return true or false and
// never crash, throw or read out of bounds (ASan); a sample it accepts must serialize again.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "nadc/dds/types.hpp"

namespace {

template <class Msg>
void roundTrip(const std::uint8_t* data, std::size_t size) {
  typename nadc::dds::TypeOf<Msg>::type type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  auto sample = std::make_unique<Msg>();
  if (!type.deserialize(&payload, sample.get())) return;
  eprosima::fastrtps::rtps::SerializedPayload_t out(type.m_typeSize);
  if (!type.serialize(sample.get(), &out)) std::abort();
}

}  // namespace

// The types, by the first input byte (its index here is the seed files' prefix byte:
// make_type_seeds.cpp).
using RoundTrip = void (*)(const std::uint8_t*, std::size_t);
constexpr std::array<RoundTrip, 13> kTypes{
    roundTrip<nadc::msg::RobotState>,
    roundTrip<nadc::msg::Reference>,
    roundTrip<nadc::msg::WheelTorque>,
    roundTrip<nadc::msg::EstimatorDiagnostics>,
    roundTrip<nadc::msg::HealthStatus>,
    roundTrip<nadc::msg::Disturbance>,
    roundTrip<nadc::msg::PlanRequest>,
    roundTrip<nadc::msg::GateRequest>,
    roundTrip<nadc::msg::GateStatus>,
    // the lockstep batches (batching.hpp)
    roundTrip<nadc::msg::RobotStateBatch>,
    roundTrip<nadc::msg::ReferenceBatch>,
    roundTrip<nadc::msg::WheelTorqueBatch>,
    roundTrip<nadc::msg::EstimatorDiagnosticsBatch>,
};

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  kTypes[data[0] % kTypes.size()](data + 1, size - 1);
  return 0;
}
