#pragma once
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320): the checksum of checkpoint files.
#include <cstdint>
#include <span>

namespace nadc {

/// CRC-32 of `bytes` ("123456789" → 0xCBF43926).
std::uint32_t crc32(std::span<const std::uint8_t> bytes);

}  // namespace nadc
