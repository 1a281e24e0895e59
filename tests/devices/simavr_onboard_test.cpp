// The on-board EKFs (issue 22, thesis chapter 7) on simavr's ATmega328P, fed by the plant simulator
// through the emulated ADC (support/onboard_run.h): each agrees with the host's double-precision
// filter of the same form on the same samples over the thesis's three waveforms, with no sample lost
// and the host watchdog never tripping (the heartbeat is served while the EKF runs). Real time:
// about three minutes; skipped when simavr is not installed.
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

void expectAgrees(const OnboardRunResult& r, const char* form) {
    SCOPED_TRACE(form);
    ASSERT_TRUE(r.ran) << r.error;
    EXPECT_EQ(r.withEstimate, r.samples) << "samples without the board's estimate";
    EXPECT_EQ(r.samplesLost, 0u);
    EXPECT_EQ(r.framesMissed, 0u);
    EXPECT_EQ(r.rejected, 0u);
    EXPECT_EQ(r.watchdogFaults, 0);
    EXPECT_EQ(r.otherFaults, 0);
    // Issue 22: RMSE <= 0.005 mm, max <= 0.02 mm against the host's double-precision form.
    EXPECT_LE(r.deltaRmse_mm, 0.005);
    EXPECT_LE(r.deltaMax_mm, 0.02);
    std::printf("[ onboard  ] %s: %zu samples, delta RMSE %.5f mm max %.5f mm, T RMSE %.4f C, sigma RMSE %.4f MPa, "
                "step mean %.0f max %llu cycles\n",
                form, r.samples, r.deltaRmse_mm, r.deltaMax_mm, r.Trmse_C, r.sigmaRmse_MPa, r.stepCyclesMean,
                r.stepCyclesMax);
}

} // namespace

TEST_P(SimavrOnboard, AgreesWithTheHostFilterOfTheSameForm) {
    const auto results =
        runOnboard(GetParam(), {SerialDaqConfig::Onboard::EkfExplicit, SerialDaqConfig::Onboard::EkfAug});
    ASSERT_EQ(results.size(), 2u);
    expectAgrees(results[0], "ekf-explicit");
    expectAgrees(results[1], "ekf-aug");
}

INSTANTIATE_TEST_SUITE_P(ThesisWaveforms, SimavrOnboard,
                         ::testing::Values("thesis-full", "thesis-partial", "thesis-decaying"),
                         [](const auto& p) {
                             std::string n = p.param;
                             for (char& c : n)
                                 if (c == '-') c = '_';
                             return n;
                         });
