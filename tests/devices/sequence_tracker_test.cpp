// Sequence numbers prove loss: gaps are counted with their size, repeats and
// old frames are flagged, and the 16-bit counter wraps cleanly.
#include <gtest/gtest.h>

#include "devices/protocol/sequence_tracker.h"

using namespace sma::dev::proto;

TEST(SequenceTracker, ConsecutiveNumbersAreNoGap) {
    SequenceTracker t;
    LinkStats s;
    for (int i = 100; i < 200; ++i) EXPECT_EQ(t.observe(std::uint16_t(i), s).missed, 0u);
    EXPECT_EQ(s.seqGaps, 0u);
}

TEST(SequenceTracker, CountsTheFramesAGapProvesLost) {
    SequenceTracker t;
    LinkStats s;
    t.observe(10, s);
    EXPECT_EQ(t.observe(11, s).missed, 0u);
    EXPECT_EQ(t.observe(15, s).missed, 3u);
    EXPECT_EQ(t.observe(17, s).missed, 1u);
    EXPECT_EQ(s.seqGaps, 2u);
    EXPECT_EQ(s.framesMissed, 4u);
}

TEST(SequenceTracker, WrapsAt16Bits) {
    SequenceTracker t;
    LinkStats s;
    t.observe(0xFFFE, s);
    EXPECT_EQ(t.observe(0xFFFF, s).missed, 0u);
    EXPECT_EQ(t.observe(0x0000, s).missed, 0u);
    EXPECT_EQ(t.observe(0x0002, s).missed, 1u);
}

TEST(SequenceTracker, FlagsRepeatsAndOldFramesWithoutRewinding) {
    SequenceTracker t;
    LinkStats s;
    t.observe(50, s);
    EXPECT_TRUE(t.observe(50, s).outOfOrder);
    EXPECT_TRUE(t.observe(40, s).outOfOrder);
    EXPECT_EQ(t.observe(51, s).missed, 0u); // still counting from 50
    EXPECT_EQ(s.seqOutOfOrder, 2u);
    EXPECT_EQ(s.framesMissed, 0u);
}

TEST(SequenceTracker, ResetStartsANewCount) {
    SequenceTracker t;
    LinkStats s;
    t.observe(500, s);
    t.reset();
    EXPECT_EQ(t.observe(0, s).missed, 0u);
    EXPECT_FALSE(t.observe(1, s).outOfOrder);
}
