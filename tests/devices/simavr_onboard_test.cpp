// The on-board EKFs (issue 22, thesis chapter 7) on simavr's ATmega328P, fed by the plant simulator
// through the emulated ADC (support/onboard_run.h): each agrees with the host's double-precision
// filter of the same form on the same samples over the thesis's three waveforms, every sample that
// arrives carries the board's estimate, and the host watchdog never trips (the heartbeat is served
// while the EKF runs), and neither form skips a sample (their steps, at most ~4.7 and ~5.9 ms in
// the transformation zones, fit the 10 ms period with the loop's other work). The host's filter of
// ekf-aug's form takes the board's curvature term at a zone's first steps
// (est::makeOnboardFormEstimator; docs/decisions.md 80); smaonboard-bench prints the figures
// (docs/devices.md).
// Real time: about five minutes; skipped when simavr is not installed.
#include <gtest/gtest.h>

#include "support/onboard_run.h"
#include "support/simavr_board.h"

using sma::dev::SerialDaqConfig;
using sma::dev::test::OnboardRunResult;
using sma::dev::test::runOnboard;
using sma::dev::test::SimavrBoard;

namespace {

class SimavrOnboard : public ::testing::TestWithParam<const char*> {
protected:
    void SetUp() override {
        QString why;
        if (!SimavrBoard::available(&why)) GTEST_SKIP() << why.toStdString();
    }
};

// agreement: whether the 0.005 mm RMSE / 0.02 mm max against the host's form are asserted.
void expectAgrees(const OnboardRunResult& r, const char* form, bool agreement) {
    SCOPED_TRACE(form);
    ASSERT_TRUE(r.ran) << r.error;
    // Every sample carries the board's estimate but perhaps the last (the stop releases the sample
    // the driver holds for its E frame) and those whose E frame the pty bridge damaged: it drops
    // bytes when other processes starve the emulator (tests/devices/CMakeLists.txt), counted in
    // rejected; a minutes-long run under load sees one or two.
    EXPECT_LE(r.rejected, 3u);
    EXPECT_GE(r.withEstimate + 1 + r.rejected, r.samples) << "samples without the board's estimate";
    EXPECT_EQ(r.watchdogFaults, 0);
    EXPECT_EQ(r.otherFaults, 0);
    // Skipped by the board itself, from its own steps in simulated time (a gap in the sample
    // numbers the host sees may also be frames the pty bridge lost while the host was starved).
    EXPECT_EQ(r.boardSkipped, 0) << "samples the board skipped";
    // Issue 22: RMSE <= 0.005 mm, max <= 0.02 mm against the host's double-precision form.
    if (agreement) {
        EXPECT_LE(r.deltaRmse_mm, 0.005);
        EXPECT_LE(r.deltaMax_mm, 0.02);
    }
    std::printf("[ onboard  ] %s: %zu samples (%lld skipped by the board, %llu gaps seen), delta RMSE %.5f mm max %.5f mm at %.2f s, T RMSE %.4f C, sigma RMSE %.4f MPa, "
                "step mean %.0f max %llu cycles\n",
                form, r.samples, r.boardSkipped, (unsigned long long)r.samplesLost, r.deltaRmse_mm, r.deltaMax_mm, r.deltaMaxAt_s, r.Trmse_C, r.sigmaRmse_MPa, r.stepCyclesMean,
                r.stepCyclesMax);
}

} // namespace

TEST_P(SimavrOnboard, AgreesWithTheHostFilterOfTheSameForm) {
    const auto results =
        runOnboard(GetParam(), {SerialDaqConfig::Onboard::EkfExplicit, SerialDaqConfig::Onboard::EkfAug});
    ASSERT_EQ(results.size(), 2u);
    expectAgrees(results[0], "ekf-explicit", true);
    // ekf-aug's thesis-partial entry at 62.2 s was 0.15 mm apart on some runs (decisions 71-75); with
    // the curvature term on both sides it is within the bounds (docs/decisions.md 80).
    expectAgrees(results[1], "ekf-aug", true);
}

INSTANTIATE_TEST_SUITE_P(ThesisWaveforms, SimavrOnboard,
                         ::testing::Values("thesis-full", "thesis-partial", "thesis-decaying"),
                         [](const auto& p) {
                             std::string n = p.param;
                             for (char& c : n)
                                 if (c == '-') c = '_';
                             return n;
                         });
