// Every DAQ message survives encode → parse → decode, and frames whose fields
// do not match PROTOCOL.md's tables are refused.
#include <gtest/gtest.h>

#include "devices/firmware/sma_daq/fw_oversample.h"
#include "devices/protocol/daq_messages.h"
#include "devices/protocol/frame_parser.h"

using namespace sma::dev::proto;

namespace {
std::optional<DeviceMessage> roundTrip(const DeviceMessage& m) {
    FrameParser p;
    std::optional<DeviceMessage> out;
    std::string text = encodeDeviceMessage(321, m);
    p.feed(text.data(), text.size(), [&](const Frame& f) {
        EXPECT_EQ(f.seq(), 321);
        out = decodeDeviceMessage(f);
    });
    return out;
}
Frame frameOf(const std::string& text) {
    FrameParser p;
    Frame out;
    p.feed(text.data(), text.size(), [&](const Frame& f) { out = f; });
    return out;
}
} // namespace

TEST(DaqMessages, SampleRoundTrips) {
    auto m = roundTrip(SampleMsg{0xFFFFFFF0u, {1023, 0, 512}, 300});
    ASSERT_TRUE(m && std::holds_alternative<SampleMsg>(*m));
    auto s = std::get<SampleMsg>(*m);
    EXPECT_EQ(s.t_ms, 0xFFFFFFF0u);
    EXPECT_EQ(s.adc[0], 1023);
    EXPECT_EQ(s.adc[2], 512);
    EXPECT_EQ(s.duty, 300);
}

TEST(DaqMessages, SampleFrameFitsTheBudgetFor500HzAt250000Baud) {
    // 500 frames/s must use well under the 25 000 bytes/s of the link.
    auto text = encodeDeviceMessage(0xFFFF, SampleMsg{0xFFFFFFFFu, {1023, 1023, 1023}, 1023});
    EXPECT_LE(text.size(), 36u);
}

TEST(DaqMessages, AveragedSampleRoundTripsWithItsTenthsAndConversionCount) {
    auto m = roundTrip(AveragedSampleMsg{1234u, {10230, 0, 5123}, 300, 16});
    ASSERT_TRUE(m && std::holds_alternative<AveragedSampleMsg>(*m));
    auto s = std::get<AveragedSampleMsg>(*m);
    EXPECT_EQ(s.t_ms, 1234u);
    EXPECT_EQ(s.tenths[0], 10230);
    EXPECT_EQ(s.tenths[2], 5123);
    EXPECT_EQ(s.duty, 300);
    EXPECT_EQ(s.n, 16);
    EXPECT_FALSE(decodeDeviceMessage(frameOf(encodeFrame('P', 1, {"1", "2", "3", "4", "5"})))) << "n missing";
    EXPECT_FALSE(decodeDeviceMessage(frameOf(encodeFrame('P', 1, {"1", "2", "3", "4", "5", "0"})))) << "mean of none";
}

TEST(DaqMessages, AveragedSampleFrameFitsTheLinkAt500Hz) {
    // At 500 Hz the firmware averages 4 conversions (one digit of n): 41 bytes, 20.5 kB/s of 25.
    auto text = encodeDeviceMessage(0xFFFF, AveragedSampleMsg{0xFFFFFFFFu, {10230, 10230, 10230}, 1023, 4});
    EXPECT_LE(text.size(), 41u);
    EXPECT_LE(text.size() * 500, 0.85 * 25000);
}

TEST(DaqMessages, IdentityCarriesTheGrantedFeaturesOnlyWhenAsked) {
    // The 8-field reply of protocol 1.0 (a bare H) has no features; the reply to H,<features> has 9.
    auto old = roundTrip(IdentityMsg{7, "SMADAQ", 1, "1.0.0", 10, 1023, 512, 100, {}});
    ASSERT_TRUE(old);
    EXPECT_FALSE(std::get<IdentityMsg>(*old).features);
    EXPECT_EQ(frameOf(encodeDeviceMessage(1, IdentityMsg{7, "SMADAQ", 1, "1.0.0", 10, 1023, 512, 100, {}}))
                  .fieldCount(),
              8u);
    auto granted = roundTrip(IdentityMsg{7, "SMADAQ", 1, "1.1.0", 10, 1023, 512, 100, kFeatureAveraged});
    ASSERT_TRUE(granted);
    EXPECT_EQ(std::get<IdentityMsg>(*granted).features, std::optional<std::uint32_t>(kFeatureAveraged));
    auto none = roundTrip(IdentityMsg{7, "SMADAQ", 1, "1.1.0", 10, 1023, 512, 100, 0u});
    ASSERT_TRUE(none);
    EXPECT_EQ(std::get<IdentityMsg>(*none).features, std::optional<std::uint32_t>(0u));
}

TEST(DaqMessages, ControlMessagesRoundTrip) {
    auto id = roundTrip(IdentityMsg{7, "SMADAQ", 1, "1.0.0", 10, 1023, 512, 100, {}});
    ASSERT_TRUE(id && std::holds_alternative<IdentityMsg>(*id));
    EXPECT_EQ(std::get<IdentityMsg>(*id).firmware, "1.0.0");
    EXPECT_EQ(std::get<IdentityMsg>(*id).hardMaxDuty, 512u);

    auto ack = roundTrip(AckMsg{9, 'O', 512, true});
    ASSERT_TRUE(ack && std::holds_alternative<AckMsg>(*ack));
    EXPECT_TRUE(std::get<AckMsg>(*ack).clamped);
    EXPECT_EQ(std::get<AckMsg>(*ack).cmd, 'O');

    auto nak = roundTrip(NakMsg{9, 'R', 3});
    ASSERT_TRUE(nak && std::holds_alternative<NakMsg>(*nak));
    EXPECT_EQ(std::get<NakMsg>(*nak).code, 3u);

    auto fault = roundTrip(FaultMsg{"WDT", 301});
    ASSERT_TRUE(fault && std::holds_alternative<FaultMsg>(*fault));
    EXPECT_EQ(std::get<FaultMsg>(*fault).code, "WDT");

    auto banner = roundTrip(BannerMsg{"SMADAQ", 1, "1.0.0"});
    ASSERT_TRUE(banner && std::holds_alternative<BannerMsg>(*banner));

    auto status = roundTrip(StatusMsg{1, 2, 3, 4, 5, 6});
    ASSERT_TRUE(status && std::holds_alternative<StatusMsg>(*status));
    EXPECT_EQ(std::get<StatusMsg>(*status).rxFrames, 6u);
}

TEST(DaqMessages, RefusesFramesThatDoNotMatchTheTable) {
    EXPECT_FALSE(decodeDeviceMessage(frameOf(encodeFrame('S', 1, {"1", "2", "3", "4"}))));
    EXPECT_FALSE(decodeDeviceMessage(frameOf(encodeFrame('S', 1, {"1", "2", "3", "4", "xyz"}))));
    EXPECT_FALSE(decodeDeviceMessage(frameOf(encodeFrame('S', 1, {"1", "2", "3", "10000", "4"}))));
    EXPECT_FALSE(decodeDeviceMessage(frameOf(encodeFrame('A', 1, {"1", "OO", "3"}))));
    EXPECT_FALSE(decodeDeviceMessage(frameOf(encodeFrame('A', 1, {"1", "O", "3", "X"}))));
    EXPECT_FALSE(decodeDeviceMessage(frameOf(encodeFrame('Z', 1, {}))));
}

TEST(DaqMessages, HostCommandsRoundTrip) {
    for (HostCommand c : {HostCommand{cmd::Hello, {}}, HostCommand{cmd::Hello, kFeatureAveraged},
                          HostCommand{cmd::Rate, 500}, HostCommand{cmd::Output, 0},
                          HostCommand{cmd::Limit, 512}, HostCommand{cmd::Heartbeat, {}}}) {
        auto f = frameOf(encodeHostCommand(5, c));
        auto d = decodeHostCommand(f);
        ASSERT_TRUE(d);
        EXPECT_EQ(d->cmd, c.cmd);
        EXPECT_EQ(d->arg, c.arg);
    }
    EXPECT_FALSE(decodeHostCommand(frameOf(encodeFrame('O', 1, {}))));
    EXPECT_FALSE(decodeHostCommand(frameOf(encodeFrame('H', 1, {"1", "2"}))));
    EXPECT_FALSE(decodeHostCommand(frameOf(encodeFrame('H', 1, {"x"}))));
    EXPECT_FALSE(decodeHostCommand(frameOf(encodeFrame('G', 1, {"1"}))));
}

TEST(DaqAveragingRule, TheConversionChainEndsWithinEverySamplePeriod) {
    // fw_oversample.h, shared by the firmware and the simulated rig (PROTOCOL.md's table).
    const std::pair<int, int> table[] = {{10, 64}, {20, 64}, {25, 64}, {40, 64}, {50, 32},
                                         {100, 16}, {125, 16}, {200, 8}, {250, 8}, {500, 4}};
    for (auto [rate, n] : table) {
        EXPECT_EQ(smaAdcAverages(std::uint16_t(rate)), n) << rate << " Hz";
        EXPECT_LT(3.0 * n * 104.0, 1e6 / rate) << "3 channels x n x 104 us inside the period at " << rate << " Hz";
        if (n < 64) {
            EXPECT_GT(3.0 * (2 * n) * 128.0, 1e6 / rate) << "twice as many would not fit the budget at " << rate;
        }
        EXPECT_LE(std::uint32_t(n) * 1023u, 0xFFFFu) << "the 16-bit sum";
    }
}

TEST(DaqAveragingRule, TenthsAreTheMeanRoundedHalfUp) {
    EXPECT_EQ(smaAdcTenths(16 * 500 + 4, 16), 5003);  // 500.25 -> 500.3
    EXPECT_EQ(smaAdcTenths(16 * 500 + 1, 16), 5001);  // 500.0625 -> 500.1
    EXPECT_EQ(smaAdcTenths(16 * 500 + 15, 16), 5009); // 500.9375 -> 500.9
    EXPECT_EQ(smaAdcTenths(4 * 1023, 4), 10230);
    EXPECT_EQ(smaAdcTenths(64 * 1023, 64), 10230);
    EXPECT_EQ(smaAdcTenths(7, 1), 70);
}

// E frames (issue 22): the on-board estimate, floats as their bit patterns, exact both ways; both
// forms fit the 96-byte frame; a zone outside 0-2 or a wrong field count is rejected.
TEST(DaqMessages, OnboardEstimateRoundTripsExactlyInBothForms) {
    OnboardEstimateMsg m;
    m.t_ms = 0x12345678u;
    m.T_C = 61.25f;
    m.sigma_MPa = 131.0625f;
    m.delta_mm = -2.1234567f;
    m.P_T = 3.5e-3f;
    m.P_sigma = 1.25e-2f;
    m.zone = 2;
    m.unmeasured = true;
    m.step_us = 5012;
    for (bool aug : {false, true}) {
        m.augmented = aug;
        m.alpha1 = aug ? -1.5e-4f : 0.0f;
        m.alpha2 = aug ? 0.0125f : 0.0f;
        const std::string text = encodeDeviceMessage(0xABCD, m);  // the largest sequence number's digits
        EXPECT_LE(text.size(), 96u) << text;
        auto back = roundTrip(m);
        ASSERT_TRUE(back) << text;
        const auto& e = std::get<OnboardEstimateMsg>(*back);
        EXPECT_EQ(e.t_ms, m.t_ms);
        EXPECT_EQ(e.T_C, m.T_C);
        EXPECT_EQ(e.sigma_MPa, m.sigma_MPa);
        EXPECT_EQ(e.delta_mm, m.delta_mm);
        EXPECT_EQ(e.P_T, m.P_T);
        EXPECT_EQ(e.P_sigma, m.P_sigma);
        EXPECT_EQ(e.zone, 2);
        EXPECT_FALSE(e.diverged);
        EXPECT_TRUE(e.unmeasured);
        EXPECT_EQ(e.step_us, 5012);
        EXPECT_EQ(e.augmented, aug);
        EXPECT_EQ(e.alpha1, m.alpha1);
        EXPECT_EQ(e.alpha2, m.alpha2);
    }
}

TEST(DaqMessages, OnboardEstimateWithABadZoneOrFieldCountIsRejected) {
    const Frame bad = frameOf(encodeFrame('E', 1, {"00000001", "42800000", "43000000", "00000000", "3C000000",
                                                   "3C000000", "03", "10"}));  // zone 3
    const Frame good = frameOf(encodeFrame('E', 1, {"00000001", "42800000", "43000000", "00000000", "3C000000",
                                                    "3C000000", "02", "10"}));
    const Frame shortFrame = frameOf(encodeFrame('E', 2, {"00000001", "42800000", "43000000"}));
    EXPECT_FALSE(decodeDeviceMessage(bad));
    EXPECT_TRUE(decodeDeviceMessage(good));
    EXPECT_FALSE(decodeDeviceMessage(shortFrame));
}

// The standalone mode's M frames (PROTOCOL.md): both kinds round-trip; another kind, a missing
// field or a bad number is refused.
TEST(DaqMessages, StandaloneProgramFramesRoundTripAndBadOnesAreRefused) {
    auto run = roundTrip(StandaloneMsg{false, "thesis-full", 0x7530});
    ASSERT_TRUE(run && std::holds_alternative<StandaloneMsg>(*run));
    EXPECT_FALSE(std::get<StandaloneMsg>(*run).end);
    EXPECT_EQ(std::get<StandaloneMsg>(*run).text, "thesis-full");
    EXPECT_EQ(std::get<StandaloneMsg>(*run).ms, 30000u);
    auto end = roundTrip(StandaloneMsg{true, "TEMP", 1234});
    ASSERT_TRUE(end && std::holds_alternative<StandaloneMsg>(*end));
    EXPECT_TRUE(std::get<StandaloneMsg>(*end).end);
    EXPECT_EQ(std::get<StandaloneMsg>(*end).text, "TEMP");
    EXPECT_EQ(std::get<StandaloneMsg>(*end).ms, 1234u);
    EXPECT_FALSE(decodeDeviceMessage(frameOf(encodeFrame('M', 1, {"GO", "x", "10"}))));
    EXPECT_FALSE(decodeDeviceMessage(frameOf(encodeFrame('M', 1, {"END", "TIME"}))));
    EXPECT_FALSE(decodeDeviceMessage(frameOf(encodeFrame('M', 1, {"END", "", "10"}))));
    EXPECT_FALSE(decodeDeviceMessage(frameOf(encodeFrame('M', 1, {"RUN", "w", "zz"}))));
}
