#pragma once
// Type support that never lets a malformed sample escape as an exception: fastddsgen 2.3's
// generated deserialize() only catches NotEnoughMemoryException, so a truncated or corrupt
// payload (bad sequence length, bad encapsulation, …) could unwind through Fast DDS's
// receive thread and take the whole service down. A sample that breaks an IDL bound
// (idl_bounds.hpp) is dropped too. Dropped samples are counted.
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <atomic>
#include <cstdint>
#include <exception>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include "nadc/dds/idl_bounds.hpp"

namespace nadc::dds {

/// Drops of every SafeTypeSupport in the process (a service reports it in diagnostics).
std::atomic<std::uint64_t>& malformedSampleCount();

/// The sample count of a serialized batch (the sequence length right after the 4-byte
/// encapsulation header, in the header's byte order) is at most `bound`; a payload too short to
/// hold it passes (deserialize() refuses it).
inline bool batchCountWithinBound(const eprosima::fastrtps::rtps::SerializedPayload_t& payload,
                                  std::uint32_t bound) {
  if (payload.length < 8 || payload.data == nullptr) return true;
  const std::uint8_t* b = payload.data + 4;
  const bool little = (payload.data[1] & 0x01) != 0;  // CDR_LE 0x0001, CDR_BE 0x0000
  const std::uint32_t count = little ? (std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 |
                                        std::uint32_t{b[2]} << 16 | std::uint32_t{b[3]} << 24)
                                     : (std::uint32_t{b[3]} | std::uint32_t{b[2]} << 8 |
                                        std::uint32_t{b[1]} << 16 | std::uint32_t{b[0]} << 24);
  return count <= bound;
}

template <class GeneratedPubSubType>
class SafeTypeSupport : public GeneratedPubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    using Msg = typename GeneratedPubSubType::type;
    if constexpr (kBatchBound < Msg >> 0) {
      if (!batchCountWithinBound(*payload, kBatchBound<Msg>)) {
        malformedSampleCount().fetch_add(1, std::memory_order_relaxed);
        return false;
      }
    }
    try {
      if (GeneratedPubSubType::deserialize(payload, data) &&
          withinIdlBounds(*static_cast<const typename GeneratedPubSubType::type*>(data))) {
        return true;
      }
    } catch (const eprosima::fastcdr::exception::Exception&) {
    } catch (const std::exception&) {
    } catch (...) {
    }
    malformedSampleCount().fetch_add(1, std::memory_order_relaxed);
    return false;
  }
};

}  // namespace nadc::dds
