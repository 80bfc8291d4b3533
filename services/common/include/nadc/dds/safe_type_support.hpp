#pragma once
// Type support that never lets a malformed sample escape as an exception: fastddsgen 2.3's
// generated deserialize() only catches NotEnoughMemoryException, so a truncated or corrupt
// payload (bad sequence length, bad encapsulation, …) could unwind through Fast DDS's
// receive thread and take the whole service down. A sample that breaks an IDL bound
// (idl_bounds.hpp) is dropped too. Dropped samples are counted.
#include <fastcdr/exceptions/Exception.h>

#include <atomic>
#include <cstdint>
#include <exception>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include "nadc/dds/idl_bounds.hpp"

namespace nadc::dds {

/// Drops of every SafeTypeSupport in the process (a service reports it in diagnostics).
std::atomic<std::uint64_t>& malformedSampleCount();

template <class GeneratedPubSubType>
class SafeTypeSupport : public GeneratedPubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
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
