// The firmware's ADC averaging (PROTOCOL.md "Averaged samples", fw_oversample.h) on simavr's
// ATmega328P. simavr's ADC is noiseless (a fixed input gives one exact code, floor(mV·1023/5000)),
// so a fixed input alone could not tell an average from a single conversion: these tests feed
// each channel a cycle of inputs that successive conversions read in turn (simavr_host adcseq),
// whose mean lies between two ADC steps, and check the reported value to the tenth, the number
// of conversions the rule gives for the rate, and that a host that does not ask still gets the
// single-conversion stream of firmware 1.0.
#include <gtest/gtest.h>

#include <cmath>

#include "devices/daq/serial_daq.h"
#include "support/qt_wait.h"
#include "support/raw_pty_client.h"
#include "support/simavr_board.h"

using namespace sma::dev;
using namespace sma::dev::proto;
using sma::dev::test::RawPtyClient;
using sma::dev::test::SimavrBoard;
using sma::dev::test::waitUntil;

namespace {

class SimavrAveraging : public ::testing::Test {
protected:
    void SetUp() override {
        QString why;
        if (!SimavrBoard::available(&why)) GTEST_SKIP() << why.toStdString();
    }
};

// The input simavr converts to exactly `code`: its ADC reads floor(mV · 1023 / 5000).
int mvFor(int code) {
    const int mv = int(std::ceil(code * 5000.0 / 1023.0));
    EXPECT_EQ(mv * 1023 / 5000, code);
    return mv;
}

std::vector<int> cycle(int high, int highCount, int low, int lowCount) {
    std::vector<int> v(std::size_t(highCount), mvFor(high));
    v.insert(v.end(), std::size_t(lowCount), mvFor(low));
    return v;
}

template <class T>
std::vector<T> only(const std::vector<std::pair<std::uint16_t, DeviceMessage>>& msgs) {
    std::vector<T> out;
    for (auto& [seq, m] : msgs)
        if (auto* t = std::get_if<T>(&m)) out.push_back(*t);
    return out;
}

// Streams for about `ms` of wall time with heartbeats; returns every message.
std::vector<std::pair<std::uint16_t, DeviceMessage>> stream(RawPtyClient& host, int ms) {
    std::vector<std::pair<std::uint16_t, DeviceMessage>> all;
    for (int t = 0; t < ms; t += 50) {
        host.command(cmd::Heartbeat);
        auto m = host.read(50);
        all.insert(all.end(), m.begin(), m.end());
    }
    return all;
}

} // namespace

TEST_F(SimavrAveraging, At100HzEachChannelIsTheMeanOf16ConversionsToATenthOfACount) {
    SimavrBoard board;
    ASSERT_TRUE(board.started());
    // A0: 1 in 4 conversions one step up: 500.25 -> reported 500.3 (rounded half up, 48/16 tenths).
    // A1: fixed: exactly 409.0, and nothing of the other channels leaks into it.
    // A2: 1 in 16 up: 614.0625 -> 614.1 (18/16 tenths, rounded down).
    board.setAdcSequence(0, cycle(501, 1, 500, 3));
    board.setAdc(1, mvFor(409));
    board.setAdcSequence(2, cycle(615, 1, 614, 15));
    RawPtyClient host(board.pty().toStdString());
    ASSERT_TRUE(host.ok());
    host.read(100); // banner
    host.command(cmd::Hello, kFeatureAveraged);
    auto ids = only<IdentityMsg>(host.read(100));
    ASSERT_EQ(ids.size(), 1u);
    EXPECT_EQ(ids[0].firmware, "1.2.0");
    ASSERT_TRUE(ids[0].features);
    EXPECT_EQ(*ids[0].features, kFeatureAveraged) << "granted";
    host.command(cmd::Rate, 100);
    host.command(cmd::Go);
    const auto msgs = stream(host, 600);
    const auto p = only<AveragedSampleMsg>(msgs);
    EXPECT_TRUE(only<SampleMsg>(msgs).empty()) << "an averaging host gets P frames only";
    ASSERT_GT(p.size(), 20u);
    for (std::size_t i = 3; i < p.size(); ++i) { // the first ones may straddle the input change
        SCOPED_TRACE(i);
        EXPECT_EQ(p[i].n, 16);
        EXPECT_EQ(p[i].tenths[0], 5003);
        EXPECT_EQ(p[i].tenths[1], 4090);
        EXPECT_EQ(p[i].tenths[2], 6141);
        EXPECT_EQ(p[i].t_ms - p[i - 1].t_ms, 10u);
    }
}

TEST_F(SimavrAveraging, At500HzFourConversionsFitThe2msPeriod) {
    SimavrBoard board;
    ASSERT_TRUE(board.started());
    board.setAdcSequence(0, cycle(501, 1, 500, 3)); // 4 conversions: 500.25 -> 500.3
    board.setAdcSequence(1, cycle(410, 1, 409, 1)); // 409.5
    RawPtyClient host(board.pty().toStdString());
    host.read(100);
    host.command(cmd::Hello, kFeatureAveraged);
    host.read(100);
    host.command(cmd::Rate, 500);
    host.command(cmd::Go);
    const auto msgs = stream(host, 400);
    host.command(cmd::Stop);
    host.read(50);
    host.command(cmd::Query);
    const auto status = only<StatusMsg>(host.read(100));
    const auto p = only<AveragedSampleMsg>(msgs);
    ASSERT_GT(p.size(), 50u);
    for (std::size_t i = 3; i < p.size(); ++i) {
        SCOPED_TRACE(i);
        EXPECT_EQ(p[i].n, 4);
        EXPECT_EQ(p[i].tenths[0], 5003);
        EXPECT_EQ(p[i].tenths[1], 4095);
    }
    // A conversion chain still running at the next tick would be an overrun (counted with the
    // TX drops): 3 x 4 x 104 us = 1.25 ms of the 2 ms period leaves none.
    ASSERT_EQ(status.size(), 1u);
    EXPECT_EQ(status[0].txDrops, 0u);
}

TEST_F(SimavrAveraging, AHostThatDoesNotAskGetsOneConversionPerSampleAsFromFirmware10) {
    SimavrBoard board;
    ASSERT_TRUE(board.started());
    board.setAdcSequence(0, cycle(501, 1, 500, 3));
    board.setAdc(1, mvFor(409));
    RawPtyClient host(board.pty().toStdString());
    host.read(100);
    host.command(cmd::Hello); // bare: the protocol 1.0 handshake
    auto ids = only<IdentityMsg>(host.read(100));
    ASSERT_EQ(ids.size(), 1u);
    EXPECT_FALSE(ids[0].features) << "the 8-field identity of protocol 1.0";
    host.command(cmd::Rate, 100);
    host.command(cmd::Go);
    const auto msgs = stream(host, 600);
    const auto s = only<SampleMsg>(msgs);
    EXPECT_TRUE(only<AveragedSampleMsg>(msgs).empty());
    ASSERT_GT(s.size(), 20u);
    // One conversion of each channel per sample: A0 reads its cycle one sample at a time.
    int high = 0;
    for (std::size_t i = 3; i < s.size(); ++i) {
        ASSERT_TRUE(s[i].adc[0] == 500 || s[i].adc[0] == 501) << s[i].adc[0];
        high += s[i].adc[0] == 501;
        EXPECT_EQ(s[i].adc[1], 409);
        if (s[i].adc[0] == 501 && i >= 7) {
            EXPECT_EQ(s[i - 4].adc[0], 501) << "every 4th sample";
        }
    }
    EXPECT_NEAR(double(high) / double(s.size() - 3), 0.25, 0.06);
}

TEST_F(SimavrAveraging, TheDriverAsksAndDeliversFractionalCounts) {
    SimavrBoard board;
    ASSERT_TRUE(board.started());
    board.setAdcSequence(0, cycle(501, 1, 500, 1)); // 500.5
    board.setAdc(2, mvFor(614));
    SerialDaqConfig cfg;
    cfg.port = board.pty();
    SerialDaq daq(cfg);
    QObject context;
    std::vector<RawSample> samples;
    std::optional<DaqInfo> info;
    QObject::connect(&daq, &DaqDevice::opened, &context, [&](const DaqInfo& i) { info = i; });
    QObject::connect(&daq, &DaqDevice::samplesReady, &context,
                     [&](const RawBlockPtr& b) { samples.insert(samples.end(), b->samples.begin(), b->samples.end()); });
    daq.open();
    ASSERT_TRUE(waitUntil([&] { return info.has_value(); }, 5000));
    EXPECT_EQ(info->identity, "SMADAQ 1.2.0 (protocol 1, averaged ADC)");
    daq.startStreaming(100);
    ASSERT_TRUE(waitUntil([&] { return samples.size() >= 30; }, 5000));
    const RawSample& last = samples.back();
    EXPECT_EQ(last.adcAverages, 16);
    EXPECT_DOUBLE_EQ(last.counts[0], 500.5);
    EXPECT_DOUBLE_EQ(last.counts[2], 614.0);
}
