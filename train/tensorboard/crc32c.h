// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), the checksum of TensorBoard's record
// framing, and the masking that format applies to it.
#pragma once

#include <cstdint>
#include <string_view>

namespace sa::tensorboard {

uint32_t crc32c(std::string_view bytes);

// ((crc >> 15) | (crc << 17)) + 0xa282ead8: what a record stores.
uint32_t masked_crc32c(std::string_view bytes);

}  // namespace sa::tensorboard
