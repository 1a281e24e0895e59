#pragma once
// What the frame parser and the sequence tracker saw on one link. The driver
// reports these so that garbage, corruption and loss are visible, never silent.
#include <cstdint>

namespace sma::dev::proto {

struct LinkStats {
    std::uint64_t bytes = 0;          // all bytes fed
    std::uint64_t frames = 0;         // frames with a valid CRC and syntax
    std::uint64_t garbageBytes = 0;   // bytes outside any frame
    std::uint64_t truncated = 0;      // a '$' arrived before the previous frame ended
    std::uint64_t overlong = 0;       // frames longer than kMaxFrameBytes
    std::uint64_t crcErrors = 0;      // CRC mismatch
    std::uint64_t malformed = 0;      // bad characters, bad syntax, missing CRC
    std::uint64_t seqGaps = 0;        // gap events in the sender's sequence numbers
    std::uint64_t framesMissed = 0;   // frames the gaps prove lost
    std::uint64_t seqOutOfOrder = 0;  // repeated or old sequence numbers

    std::uint64_t rejected() const { return truncated + overlong + crcErrors + malformed; }
    bool operator==(const LinkStats&) const = default;
};

} // namespace sma::dev::proto
