#pragma once
// Follows the sender's 16-bit frame counter (PROTOCOL.md: every frame the
// device emits, or had to drop, takes the next number), so a jump proves
// frames were lost and how many.
#include <cstdint>

#include "devices/protocol/link_stats.h"

namespace sma::dev::proto {

struct SeqStep {
    std::uint32_t missed = 0; // frames lost just before this one
    bool outOfOrder = false;  // repeated or older than the last one seen
};

class SequenceTracker {
public:
    // Records seq and adds gaps / reorderings to stats.
    SeqStep observe(std::uint16_t seq, LinkStats& stats);
    // The next observe() starts a new count (after a handshake or a device reset).
    void reset() { started_ = false; }

private:
    bool started_ = false;
    std::uint16_t last_ = 0;
};

} // namespace sma::dev::proto
