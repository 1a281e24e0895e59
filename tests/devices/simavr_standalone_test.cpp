// The firmware's standalone mode (thesis Fig. 7.7, fw_standalone.h) on simavr's ATmega328P: with
// pin 7 held low from reset (sma_simavr_host --strap-low D7) and no host ever sending a byte, the
// board plays its stored program (thesis-full, the build's default) on the analog drive, runs the
// on-board EKF and streams P and E frames between an M,RUN and an M,END frame; the duty follows
// the program through the rig's drive (volts across the wire, V (R + R0) / R, capped by
// limits.max_voltage_V), and at the program's end the output is 0 V, disconnected. A host frame
// ends it at once, 0 V first. Loopback R = 20 ohm closes the drive like the thesis rig.
// Not tested here: the stop on the temperature limit (150 C on the EKF's estimate), which this
// rig's 10 V ADC range cannot drive the estimate to (docs/devices.md, "Standalone mode").
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/qt_wait.h"
#include "support/raw_pty_client.h"
#include "support/simavr_board.h"

using sma::dev::test::RawPtyClient;
using sma::dev::test::SimavrBoard;

namespace {

constexpr double kSpeed = 2.0;  // simulated seconds per real second

class SimavrStandalone : public ::testing::Test {
protected:
    void SetUp() override {
        QString why;
        if (!SimavrBoard::available(&why)) GTEST_SKIP() << why.toStdString();
    }
};

// Reads the stream (so the pty never fills) until the simulated clock passes t_s; returns the duty
// then. The text read so far is appended to *text.
std::pair<int, bool> dutyAt(SimavrBoard& board, RawPtyClient& pty, double t_s, std::string* text) {
    for (int i = 0; i < 400; ++i) {
        *text += pty.readText(50);
        const auto t = board.simTime_s();
        if (t && *t >= t_s) break;
    }
    const auto d = board.duty();
    return d ? *d : std::pair<int, bool>{-1, false};
}

int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
}

// thesis-full: 0 -> 7 V across the wire in 8 s, held to 11 s, back to 0 V by 19 s, 0 V to 30 s.
// With R = 20 ohm tracked, the set-point is V (20 + 5) / 20, capped at 8 V; 1023 / 20 counts per V.
int expectedDuty(double wireV) { return int(std::lround(std::min(8.0, wireV * 1.25) * 1023.0 / 20.0)); }

} // namespace

TEST_F(SimavrStandalone, StartsWithNoHostFollowsItsProgramAndEndsAtZeroVolts) {
    SimavrBoard board({QStringLiteral("--strap-low"), QStringLiteral("D7"), QStringLiteral("--loopback"),
                       QStringLiteral("20"), QStringLiteral("--speed"), QString::number(kSpeed)});
    ASSERT_TRUE(board.started());
    RawPtyClient pty(board.pty().toStdString());
    ASSERT_TRUE(pty.ok());
    std::string text;
    // The ramp: 3.5 V at 4 s; the PWM follows within a sample and the read-out's latency (the
    // clock runs on while duty? is answered: at most ~0.1 s, 0.09 V of the program).
    const auto ramp = dutyAt(board, pty, 4.0, &text);
    EXPECT_TRUE(ramp.second);
    EXPECT_NEAR(ramp.first, expectedDuty(3.5), 12);
    EXPECT_NE(text.find(",RUN,thesis-full,"), std::string::npos) << text.substr(0, 300);
    // The hold at 7 V: 8.75 V wanted, limits.max_voltage_V = 8 V given.
    const auto hold = dutyAt(board, pty, 10.0, &text);
    EXPECT_EQ(hold.first, expectedDuty(7.0));
    // Past the program's end (30 s): 0 V, the pin disconnected, the run ended on its time.
    const auto after = dutyAt(board, pty, 31.0, &text);
    text += pty.readText(300);
    EXPECT_EQ(after.first, 0);
    EXPECT_FALSE(after.second);
    EXPECT_NE(text.find(",END,TIME,"), std::string::npos);
    // The on-board estimate streamed with every sample: ~3000 of each at 100 Hz.
    EXPECT_GT(count(text, "$P,"), 2800);
    EXPECT_GT(count(text, "$E,"), 2800);
    EXPECT_EQ(count(text, "$F,"), 0) << "no fault: the host watchdog is not armed without a host";
}

TEST_F(SimavrStandalone, AHostFrameEndsTheProgramAtZeroVolts) {
    SimavrBoard board({QStringLiteral("--strap-low"), QStringLiteral("D7"), QStringLiteral("--loopback"),
                       QStringLiteral("20"), QStringLiteral("--speed"), QString::number(kSpeed)});
    ASSERT_TRUE(board.started());
    RawPtyClient pty(board.pty().toStdString());
    ASSERT_TRUE(pty.ok());
    std::string text;
    const auto ramp = dutyAt(board, pty, 5.0, &text);
    EXPECT_GT(ramp.first, 100);
    pty.command('K');  // any valid frame
    text += pty.readText(300);
    const auto d = board.duty();
    ASSERT_TRUE(d.has_value());
    EXPECT_EQ(d->first, 0);
    EXPECT_NE(text.find(",END,HOST,"), std::string::npos);
}

TEST_F(SimavrStandalone, WithoutTheStrapTheBoardWaitsForAHost) {
    SimavrBoard board({QStringLiteral("--loopback"), QStringLiteral("20"), QStringLiteral("--speed"),
                       QString::number(kSpeed)});
    ASSERT_TRUE(board.started());
    RawPtyClient pty(board.pty().toStdString());
    ASSERT_TRUE(pty.ok());
    std::string text;
    const auto d = dutyAt(board, pty, 3.0, &text);
    EXPECT_EQ(d.first, 0);
    EXPECT_EQ(count(text, "$M,"), 0);
    EXPECT_EQ(count(text, "$P,"), 0);
}
