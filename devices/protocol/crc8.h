#pragma once
// CRC-8 of the DAQ frames (PROTOCOL.md): polynomial 0x07, init 0, no reflection.
// The same function as avr-libc's _crc8_ccitt_update, so the firmware uses the
// library routine and both ends agree bit for bit.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace sma::dev::proto {

constexpr std::uint8_t crc8Update(std::uint8_t crc, std::uint8_t byte) {
    std::uint8_t d = crc ^ byte;
    for (int i = 0; i < 8; ++i) d = (d & 0x80) ? std::uint8_t((d << 1) ^ 0x07) : std::uint8_t(d << 1);
    return d;
}

constexpr std::uint8_t crc8(std::string_view bytes) {
    std::uint8_t crc = 0;
    for (char c : bytes) crc = crc8Update(crc, static_cast<std::uint8_t>(c));
    return crc;
}

} // namespace sma::dev::proto
