// The DAQ frame layer (devices/protocol/PROTOCOL.md): valid frames come out
// whatever the chunking, and every kind of damage is skipped and counted.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "devices/protocol/crc8.h"
#include "devices/protocol/frame.h"
#include "devices/protocol/frame_parser.h"

using namespace sma::dev::proto;

namespace {

std::vector<Frame> parseAll(FrameParser& p, const std::string& bytes) {
    std::vector<Frame> out;
    p.feed(bytes.data(), bytes.size(), [&](const Frame& f) { out.push_back(f); });
    return out;
}

const std::string kSample = encodeFrame('S', 0x12, {"0000ABCD", "3FF", "200", "1C4", "000"});

} // namespace

TEST(Crc8, MatchesTheDocumentedCheckValue) {
    EXPECT_EQ(crc8("K,1"), 0xAF);
    EXPECT_EQ(encodeFrame('K', 1, {}), "$K,0001*" + toHex(crc8("K,0001"), 2) + "\n");
}

// The catalogue's check value of the variant (poly 0x07, init 0, no reflection, no final
// XOR: CRC-8/SMBUS in the CRC catalogue) over the ASCII digits "123456789". A CRC that
// differs from avr-libc's _crc8_ccitt_update in any parameter gives another value.
static_assert(crc8("123456789") == 0xF4);

TEST(Crc8, MatchesTheCatalogueCheckValueOfCrc8Smbus) {
    EXPECT_EQ(crc8("123456789"), 0xF4);
    EXPECT_EQ(crc8(""), 0x00);  // init 0, no final XOR
}

TEST(FrameParser, DecodesTypeSequenceAndFields) {
    FrameParser p;
    auto frames = parseAll(p, kSample);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].type(), 'S');
    EXPECT_EQ(frames[0].seq(), 0x12);
    ASSERT_EQ(frames[0].fieldCount(), 5u);
    EXPECT_EQ(frames[0].field(0), "0000ABCD");
    EXPECT_EQ(frames[0].hex(1), 0x3FFu);
    EXPECT_EQ(frames[0].field(7), "");
    EXPECT_EQ(frames[0].hex(7), std::nullopt);
    EXPECT_EQ(p.stats().frames, 1u);
    EXPECT_EQ(p.stats().rejected(), 0u);
    EXPECT_EQ(p.stats().garbageBytes, 0u);
}

TEST(FrameParser, AcceptsEverySplitOfTheStreamIntoTwoChunks) {
    const std::string two = kSample + encodeFrame('A', 7, {"3", "O", "1FF"});
    for (std::size_t cut = 0; cut <= two.size(); ++cut) {
        FrameParser p;
        auto a = parseAll(p, two.substr(0, cut));
        auto b = parseAll(p, two.substr(cut));
        ASSERT_EQ(a.size() + b.size(), 2u) << "cut at " << cut;
    }
}

TEST(FrameParser, AcceptsByteByByteFeeding) {
    FrameParser p;
    int n = 0;
    for (int rep = 0; rep < 3; ++rep)
        for (char c : kSample) n += p.push(c) ? 1 : 0;
    EXPECT_EQ(n, 3);
}

TEST(FrameParser, AcceptsCarriageReturnLineEndAndLowerCaseHex) {
    std::string crlf = kSample;
    crlf.insert(crlf.end() - 1, '\r');  // one char: GCC 12 flags the C-string insert (-Wrestrict)
    std::string body = "S,00ff,0000abcd,3ff,200,1c4,000";
    std::string lower = "$" + body + "*" + toHex(crc8(body), 2) + "\n";
    FrameParser p;
    auto frames = parseAll(p, crlf + lower);
    ASSERT_EQ(frames.size(), 2u);
    EXPECT_EQ(frames[1].seq(), 0xFF);
    EXPECT_EQ(frames[1].hex(1), 0x3FFu);
}

TEST(FrameParser, SkipsAndCountsGarbageBetweenFrames) {
    FrameParser p;
    auto frames = parseAll(p, "hello\n" + kSample + "\x01\xff zz" + kSample);
    EXPECT_EQ(frames.size(), 2u);
    EXPECT_EQ(p.stats().garbageBytes, 6u + 5u);
}

TEST(FrameParser, ResynchronisesOnAFrameThatInterruptsAPartialOne) {
    FrameParser p;
    auto frames = parseAll(p, kSample.substr(0, 10) + kSample);
    EXPECT_EQ(frames.size(), 1u);
    EXPECT_EQ(p.stats().truncated, 1u);
}

TEST(FrameParser, RejectsEverySingleBitFlipOfAFrame) {
    // CRC-8 detects every single-bit error; a flip that hits '$', '*' or '\n'
    // breaks the framing instead. Either way nothing damaged may come out.
    int rejectedCount = 0;
    for (std::size_t i = 0; i < kSample.size(); ++i)
        for (int bit = 0; bit < 8; ++bit) {
            std::string bad = kSample;
            bad[i] = char(bad[i] ^ (1 << bit));
            FrameParser p;
            auto frames = parseAll(p, bad);
            // The only flip that may pass is the case of a checksum hex digit:
            // then the frame itself is untouched.
            if (!frames.empty()) {
                ASSERT_GT(i, kSample.find('*')) << "byte " << i << " bit " << bit;
                ASSERT_EQ(bit, 5);
                ASSERT_EQ(frames[0].field(0), "0000ABCD");
                ASSERT_EQ(frames[0].seq(), 0x12);
            }
            // The parser must recover: the next good frame comes through.
            auto next = parseAll(p, "\n" + kSample);
            ASSERT_EQ(next.size(), 1u) << "byte " << i << " bit " << bit;
            rejectedCount += p.stats().rejected() > 0 ? 1 : 0;
        }
    EXPECT_GT(rejectedCount, int(kSample.size()) * 6); // most flips are counted as rejections
}

TEST(FrameParser, CountsChecksumFailures) {
    std::string bad = kSample;
    bad[5] = bad[5] == '1' ? '2' : '1';
    FrameParser p;
    EXPECT_TRUE(parseAll(p, bad).empty());
    EXPECT_EQ(p.stats().crcErrors, 1u);
}

TEST(FrameParser, CountsMissingOrBrokenChecksumsAsMalformed) {
    FrameParser p;
    EXPECT_TRUE(parseAll(p, "$K,1\n$K,1*A\n$K,1*AFF\n$K,1*G1\n").empty());
    EXPECT_EQ(p.stats().malformed, 4u);
}

TEST(FrameParser, RejectsBadBodySyntaxEvenWithAValidChecksum) {
    FrameParser p;
    for (std::string body : {"k,1", "K1", "K,", "K,12345", "K,zz", "K,1,a b", "K,1,12345678901234567",
                             "K,1,1,2,3,4,5,6,7,8,9,10,11,12,13"}) {
        std::string line = "$" + body + "*" + toHex(crc8(body), 2) + "\n";
        EXPECT_TRUE(parseAll(p, line).empty()) << body;
    }
    EXPECT_EQ(p.stats().malformed, 8u);
}

TEST(FrameParser, RejectsControlCharactersInsideAFrame) {
    FrameParser p;
    EXPECT_TRUE(parseAll(p, "$K,1\t*AF\n").empty());
    EXPECT_EQ(p.stats().malformed, 1u);
    EXPECT_EQ(parseAll(p, kSample).size(), 1u);
}

TEST(FrameParser, DiscardsOverlongLinesUpToTheNextFrame) {
    FrameParser p;
    std::string huge = "$S,1," + std::string(500, 'A');
    auto frames = parseAll(p, huge + kSample + "$" + std::string(200, '1') + "\n" + kSample);
    EXPECT_EQ(frames.size(), 2u);
    EXPECT_EQ(p.stats().overlong, 2u);
}

TEST(FrameParser, AcceptsAFrameOfExactlyTheMaximumLength) {
    // body + '$' + '*' + CC + '\n' == kMaxFrameBytes
    std::string body = "T,1";
    // Appended piece by piece: GCC 12 reports a false -Wrestrict for "," + std::string&&.
    for (int i = 0; i < 5; ++i) body.append(",").append(kMaxFieldChars, '1');
    body += ',';
    body.append(kMaxFrameBytes - 5 - body.size(), '2');
    std::string frame = "$" + body + "*" + toHex(crc8(body), 2) + "\n";
    ASSERT_EQ(frame.size(), kMaxFrameBytes);
    FrameParser p;
    EXPECT_EQ(parseAll(p, frame).size(), 1u);
    std::string longer = "$" + body + "1*" + toHex(crc8(body + "1"), 2) + "\n";
    EXPECT_TRUE(parseAll(p, longer).empty());
    EXPECT_EQ(p.stats().overlong, 1u);
}

TEST(FrameParser, SurvivesARandomFloodAndStillParsesWhatFollows) {
    std::mt19937 rng(42);
    std::string flood(1 << 20, '\0');
    for (char& c : flood) c = char(rng());
    // Sprinkle in things that look like frames.
    for (std::size_t i = 0; i < flood.size(); i += 997) flood[i] = '$';
    FrameParser p;
    std::size_t good = 0;
    p.feed(flood.data(), flood.size(), [&](const Frame&) { ++good; });
    auto frames = parseAll(p, "\n" + kSample);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].seq(), 0x12);
    EXPECT_EQ(p.stats().bytes, flood.size() + 1 + kSample.size());
    EXPECT_GT(p.stats().garbageBytes + p.stats().rejected(), 1000u);
}

TEST(FrameEncoding, RefusesFieldsThatWouldBreakTheFraming) {
    EXPECT_EQ(encodeFrame('S', 1, {"a,b"}), "");
    EXPECT_EQ(encodeFrame('S', 1, {"a*"}), "");
    EXPECT_EQ(encodeFrame('s', 1, {}), "");
    EXPECT_EQ(encodeFrame('S', 1, {std::string(17, '1')}), "");
    EXPECT_NE(encodeFrame('S', 1, {std::string(16, '1')}), "");
}

TEST(FrameEncoding, HexHelpersRoundTrip) {
    for (std::uint32_t v : {0u, 1u, 0xFu, 0x10u, 0xABCDu, 0xFFFFFFFFu}) EXPECT_EQ(parseHex(toHex(v)), v);
    EXPECT_EQ(toHex(0x1F, 4), "001F");
    EXPECT_EQ(parseHex(""), std::nullopt);
    EXPECT_EQ(parseHex("123456789"), std::nullopt);
    EXPECT_EQ(parseHex("12g"), std::nullopt);
}
