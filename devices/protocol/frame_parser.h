#pragma once
// Turns a byte stream into frames (PROTOCOL.md). Incremental and bounded: it
// accepts any split of the stream into chunks, keeps at most one frame of
// state, skips and counts everything that is not a valid frame, and never
// throws or allocates, whatever it is fed.
#include <array>
#include <cstddef>

#include "devices/protocol/frame.h"
#include "devices/protocol/link_stats.h"

namespace sma::dev::proto {

class FrameParser {
public:
    // Feeds one byte; true when it completed a valid frame, then frame() holds it.
    bool push(char c);
    const Frame& frame() const { return frame_; }

    // Feeds a chunk and calls onFrame(const Frame&) for every valid frame.
    template <class OnFrame>
    void feed(const char* data, std::size_t n, OnFrame&& onFrame) {
        for (std::size_t i = 0; i < n; ++i)
            if (push(data[i])) onFrame(frame_);
    }

    const LinkStats& stats() const { return stats_; }
    LinkStats& stats() { return stats_; } // the sequence tracker adds its counts here
    // Forgets any partial frame (e.g. after flushing stale input); keeps the counters.
    void resetFrameState() { state_ = State::Idle; len_ = 0; }

private:
    enum class State { Idle, InFrame, Skipping };
    bool finish();

    State state_ = State::Idle;
    std::array<char, kMaxFrameBytes> buf_{}; // bytes after '$', before '\n'
    std::size_t len_ = 0;
    Frame frame_;
    LinkStats stats_;
};

} // namespace sma::dev::proto
