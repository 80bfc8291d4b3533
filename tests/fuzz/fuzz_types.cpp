// libFuzzer target: every topic type's deserializer, through the SafeTypeSupport the
// services register. The first input byte picks the type, the rest is the serialized
// payload (encapsulation header included). deserialize() must return true or false and
// never crash, throw or read out of bounds (ASan); a sample it accepts must serialize again.
#include <fastdds/rtps/common/SerializedPayload.h>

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

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t* body = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 9) {
    case 0:
      roundTrip<nadc::msg::RobotState>(body, n);
      break;
    case 1:
      roundTrip<nadc::msg::Reference>(body, n);
      break;
    case 2:
      roundTrip<nadc::msg::WheelTorque>(body, n);
      break;
    case 3:
      roundTrip<nadc::msg::EstimatorDiagnostics>(body, n);
      break;
    case 4:
      roundTrip<nadc::msg::HealthStatus>(body, n);
      break;
    case 5:
      roundTrip<nadc::msg::Disturbance>(body, n);
      break;
    case 6:
      roundTrip<nadc::msg::PlanRequest>(body, n);
      break;
    case 7:
      roundTrip<nadc::msg::GateRequest>(body, n);
      break;
    case 8:
      roundTrip<nadc::msg::GateStatus>(body, n);
      break;
  }
  return 0;
}
