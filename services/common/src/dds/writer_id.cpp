#include "nadc/dds/writer_id.hpp"

#include <algorithm>
#include <cstdio>

namespace nadc::dds {

WriterId writerId(const eprosima::fastdds::dds::InstanceHandle_t& publication) {
  WriterId id{};
  for (std::size_t i = 0; i < id.size(); ++i) id[i] = publication.value[i];
  return id;
}

WriterId writerId(const eprosima::fastdds::dds::DataWriter& writer) {
  return writerId(eprosima::fastdds::dds::InstanceHandle_t(writer.guid()));
}

bool sameParticipant(const WriterId& a, const WriterId& b) {
  constexpr std::size_t kPrefixBytes = 12;
  return std::equal(a.begin(), a.begin() + kPrefixBytes, b.begin());
}

std::string writerName(const WriterId& id) {
  std::string text;
  char byte[3];
  for (const std::uint8_t b : id) {
    std::snprintf(byte, sizeof byte, "%02x", b);
    text += byte;
  }
  return text;
}

}  // namespace nadc::dds
