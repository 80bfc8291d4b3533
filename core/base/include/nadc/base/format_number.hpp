#pragma once
// Numbers in messages: the shortest text that reads back to the same double.
#include <charconv>
#include <string>

namespace nadc {

inline std::string formatNumber(double v) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

}  // namespace nadc
