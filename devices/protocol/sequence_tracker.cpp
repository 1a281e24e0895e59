#include "devices/protocol/sequence_tracker.h"

namespace sma::dev::proto {

SeqStep SequenceTracker::observe(std::uint16_t seq, LinkStats& stats) {
    SeqStep step;
    if (!started_) {
        started_ = true;
        last_ = seq;
        return step;
    }
    const std::uint16_t delta = std::uint16_t(seq - last_);
    // Half the number space ahead counts as "later": a link that lost more than
    // 32767 frames in a row is dead long before the count becomes ambiguous.
    if (delta == 0 || delta >= 0x8000) {
        step.outOfOrder = true;
        ++stats.seqOutOfOrder;
        return step; // keep last_: an old frame must not rewind the count
    }
    if (delta > 1) {
        step.missed = delta - 1u;
        ++stats.seqGaps;
        stats.framesMissed += step.missed;
    }
    last_ = seq;
    return step;
}

} // namespace sma::dev::proto
