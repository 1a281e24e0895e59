// The firmware's safety and link tests of simavr_daq_test.cpp again with the on-board EKF running
// (issue 22: handshake, hard maximum duty, host watchdog, loss detection), for both forms: the
// estimator steps in the main loop, so none of them may depend on the loop being idle. Loopback
// R = 20 ohm closes the drive like the thesis rig, so the EKF sees the wire heat.
#include <gtest/gtest.h>

#include <QElapsedTimer>

#include "devices/daq/serial_daq.h"
#include "support/daq_sink.h"
#include "support/qt_wait.h"
#include "support/raw_pty_client.h"
#include "support/simavr_board.h"

using namespace sma::dev;
using namespace sma::dev::proto;
using Sink = sma::dev::test::DaqSink;
using sma::dev::test::RawPtyClient;
using sma::dev::test::SimavrBoard;
using sma::dev::test::spin;
using sma::dev::test::waitUntil;

namespace {

class SimavrDaqWithEstimator : public ::testing::TestWithParam<SerialDaqConfig::Onboard> {
protected:
    void SetUp() override {
        QString why;
        if (!SimavrBoard::available(&why)) GTEST_SKIP() << why.toStdString();
    }
    SerialDaqConfig config(const QString& port) const {
        SerialDaqConfig cfg;
        cfg.port = port;
        cfg.onboard = GetParam();
        return cfg;
    }
    std::uint32_t features() const { return GetParam() == SerialDaqConfig::Onboard::EkfAug ? 0x5u : 0x3u; }
};

} // namespace

TEST_P(SimavrDaqWithEstimator, StreamsEstimatesHeartbeatServedAndTheHardMaximumHolds) {
    SimavrBoard board({"--loopback", "20"});
    ASSERT_TRUE(board.started());
    SerialDaq daq(config(board.pty()));
    Sink sink(&daq);
    daq.open();
    ASSERT_TRUE(waitUntil([&] { return sink.info.has_value(); }, 5000));
    daq.startStreaming(100);
    daq.setOutput(300.0 / 1023.0);
    ASSERT_TRUE(waitUntil([&] { return sink.outputs.size() == 1; }, 2000));
    EXPECT_EQ(board.duty()->first, 300);
    daq.setOutput(0.95);  // above the hard maximum: clamped to 512
    ASSERT_TRUE(waitUntil([&] { return sink.outputs.size() == 2; }, 2000));
    EXPECT_TRUE(sink.outputs[1].second) << "clamped";
    EXPECT_EQ(board.duty()->first, 512);
    ASSERT_TRUE(waitUntil([&] { return sink.samples.size() >= 300; }, 8000));
    std::size_t withEstimate = 0;
    for (const RawSample& s : sink.samples) withEstimate += s.onboard.known() ? 1 : 0;
    EXPECT_GE(withEstimate + 1, sink.samples.size()) << "every sample carries the board's estimate";
    EXPECT_GT(sink.samples.back().onboard.T_C, 30.0) << "the EKF sees the wire heat";
    EXPECT_FALSE(sink.has(FaultKind::DeviceWatchdog)) << "heartbeats served while the EKF steps";
    daq.setOutput(0.0);
    ASSERT_TRUE(waitUntil([&] { return sink.outputs.size() == 3; }, 2000));
    const auto d = board.duty();
    EXPECT_EQ(d->first, 0);
    EXPECT_FALSE(d->second);
}

TEST_P(SimavrDaqWithEstimator, WatchdogZeroesTheOutputWhenTheHostFallsSilent) {
    SimavrBoard board({"--loopback", "20"});
    ASSERT_TRUE(board.started());
    RawPtyClient host(board.pty().toStdString());
    ASSERT_TRUE(host.ok());
    host.read(100);  // banner
    host.command(cmd::Hello, features());
    host.command(cmd::Go);
    host.command(cmd::Output, 400);
    host.read(100);
    EXPECT_EQ(board.duty()->first, 400);
    // Silent from here: by 450 ms the firmware has zeroed the output and said so.
    std::vector<std::string> faults;
    for (int i = 0; i < 9 && faults.empty(); ++i)
        for (auto& [seq, m] : host.read(50))
            if (auto* f = std::get_if<FaultMsg>(&m)) faults.push_back(f->code);
    ASSERT_EQ(faults.size(), 1u);
    EXPECT_EQ(faults[0], "WDT");
    const auto d = board.duty();
    EXPECT_EQ(d->first, 0);
    EXPECT_FALSE(d->second);
}

TEST_P(SimavrDaqWithEstimator, DriverDetectsTheBoardVanishingWithin250ms) {
    SimavrBoard board({"--loopback", "20"});
    ASSERT_TRUE(board.started());
    SerialDaq daq(config(board.pty()));
    Sink sink(&daq);
    daq.open();
    ASSERT_TRUE(waitUntil([&] { return sink.info.has_value(); }, 5000));
    daq.startStreaming(100);
    ASSERT_TRUE(waitUntil([&] { return sink.samples.size() >= 20; }, 3000));
    QElapsedTimer t;
    t.start();
    board.kill();
    ASSERT_TRUE(waitUntil([&] { return sink.has(FaultKind::Lost); }, 1000));
    EXPECT_LT(t.elapsed(), 250);
    EXPECT_EQ(daq.state(), SerialDaq::State::Closed);
}

INSTANTIATE_TEST_SUITE_P(Forms, SimavrDaqWithEstimator,
                         ::testing::Values(SerialDaqConfig::Onboard::EkfExplicit, SerialDaqConfig::Onboard::EkfAug),
                         [](const auto& p) {
                             return std::string(p.param == SerialDaqConfig::Onboard::EkfAug ? "ekf_aug" : "ekf_explicit");
                         });
