// When `estimate` calls a filter's result suspect (estimators/suspect_result.h): the mean NIS
// outside the chi-square 99 % band, a 2-sigma coverage of the truth below 0.5.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimators/suspect_result.h"

using namespace sma::est;

TEST(SuspectResult, TheNisBandIsTheChiSquare99PercentBandOfTheMean) {
    // Large n: 1 +- 2.576 sqrt(2 / n); n = 1: chi2_1's 0.5 % and 99.5 % points.
    const auto [lo, hi] = meanNisBand99(20000);
    EXPECT_NEAR(lo, 1 - 2.5758 * std::sqrt(2.0 / 20000), 2e-3);
    EXPECT_NEAR(hi, 1 + 2.5758 * std::sqrt(2.0 / 20000), 2e-3);
    const auto [lo1, hi1] = meanNisBand99(1);
    EXPECT_NEAR(lo1, 3.927e-5, 1e-7);
    EXPECT_NEAR(hi1, 7.879, 1e-3);
}

TEST(SuspectResult, AConsistentFiltersNisStaysInTheBand) {
    // The mean of n squared standard normals is in the band ~99 % of the time.
    std::mt19937_64 rng(5);
    std::normal_distribution<double> z;
    int outside = 0;
    for (int trial = 0; trial < 400; ++trial) {
        RunMetrics m;
        m.nis_count = 3000;
        double s = 0;
        for (long long k = 0; k < m.nis_count; ++k) s += std::pow(z(rng), 2);
        m.mean_nis = s / double(m.nis_count);
        outside += suspectResultWarnings(m).empty() ? 0 : 1;
    }
    EXPECT_LE(outside, 12);  // expected 4 of 400
}

TEST(SuspectResult, AMeanNisOf23AndALowCoverageAreWarnings) {
    RunMetrics m;
    m.mean_nis = 23;
    m.nis_count = 6000;
    m.cover2sigma_true = 0.31;
    const auto w = suspectResultWarnings(m);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_NE(w[0].find("mean NIS 23"), std::string::npos) << w[0];
    EXPECT_NE(w[0].find("too narrow"), std::string::npos) << w[0];
    EXPECT_NE(w[1].find("coverage"), std::string::npos) << w[1];
    m.mean_nis = 0.5;  // too wide a band
    m.cover2sigma_true = 0.5;
    const auto w2 = suspectResultWarnings(m);
    ASSERT_EQ(w2.size(), 1u);
    EXPECT_NE(w2[0].find("too wide"), std::string::npos) << w2[0];
}

TEST(SuspectResult, NoFiguresNoWarnings) {
    RunMetrics m;  // the open loop: no NIS; no truth: no coverage
    EXPECT_TRUE(suspectResultWarnings(m).empty());
}
