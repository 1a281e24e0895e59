#pragma once
// One decoded DAQ frame (PROTOCOL.md): a type letter, the sender's sequence
// number and up to kMaxFields text fields. The frame owns its bytes in a fixed
// array, so parsing 500 frames per second allocates nothing and a Frame can be
// copied out of the parser freely.
#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

namespace sma::dev::proto {

inline constexpr std::size_t kMaxFrameBytes = 96; // '$' .. '\n' inclusive
inline constexpr std::size_t kMaxFields = 12;     // after the sequence number
inline constexpr std::size_t kMaxFieldChars = 16;

class Frame {
public:
    char type() const { return type_; }
    std::uint16_t seq() const { return seq_; }
    std::size_t fieldCount() const { return count_; }
    std::string_view field(std::size_t i) const; // empty view when i is out of range
    // Field i as an unsigned hex number (1-8 digits), nullopt when absent or not hex.
    std::optional<std::uint32_t> hex(std::size_t i) const;

    // Builds a frame from its parts; false when a part breaks PROTOCOL.md.
    bool assign(char type, std::uint16_t seq, std::initializer_list<std::string_view> fields);
    // Parses a body "T,SEQ,f1,f2" (the bytes between '$' and '*'); false on a syntax error.
    bool parseBody(std::string_view body);

private:
    char type_ = 0;
    std::uint16_t seq_ = 0;
    std::uint8_t count_ = 0;
    std::array<char, kMaxFrameBytes> text_{};          // the fields, back to back
    std::array<std::uint8_t, kMaxFields> start_{};
    std::array<std::uint8_t, kMaxFields> len_{};
};

bool isFieldChar(char c);
std::optional<std::uint32_t> parseHex(std::string_view s); // 1-8 hex digits
std::string toHex(std::uint32_t v, int minDigits = 1);      // upper case

// Encodes a frame "$T,SEQ,f1,...*CC\n" (appends to out). Returns false and
// leaves out unchanged when a field is invalid or the frame would be too long.
bool appendFrame(std::string& out, char type, std::uint16_t seq,
                 std::initializer_list<std::string_view> fields);
std::string encodeFrame(char type, std::uint16_t seq, std::initializer_list<std::string_view> fields);

} // namespace sma::dev::proto
