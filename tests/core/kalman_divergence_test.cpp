// A filter never silently emits garbage: bad input is skipped, a step that would
// produce non-finite numbers is undone and reported as Diverged, the diverged
// flag is sticky until clear(), and repairs are counted and logged.
#include "filters/kalman_unscented.h"
#include "filters/kalman_update.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

namespace sma::kf {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Gaussian<2> prior()
{
    Gaussian<2> g;
    g.x << 40.0, 150.0;  // e.g. T in °C, sigma in MPa
    g.P << 4.0, 1.0, 1.0, 25.0;
    return g;
}

void expectUnchanged(const Gaussian<2>& before, const Gaussian<2>& after)
{
    EXPECT_EQ(before.x, after.x);
    EXPECT_EQ(before.P, after.P);
}

struct SinkLog {
    int calls = 0;
    DiagnosticEvent last;
};
void recordEvent(void* context, const DiagnosticEvent& e)
{
    auto* log = static_cast<SinkLog*>(context);
    ++log->calls;
    log->last = e;
}

TEST(KalmanDivergence, NonFiniteMeasurementIsSkippedAndTheFilterStaysHealthy)
{
    Gaussian<2> g = prior();
    const Gaussian<2> before = g;
    FilterDiagnostics diag;
    const ScalarUpdate<2> u = updateScalar<2>(g, kNaN, 8.0, RowVec<2>(0.01, -0.004), 0.01, &diag);
    EXPECT_EQ(u.health, Health::Skipped);
    expectUnchanged(before, g);
    EXPECT_EQ(diag.skipped, 1);
    EXPECT_FALSE(diag.diverged);
}

TEST(KalmanDivergence, NonFinitePredictionIsReportedAsDivergedAndTheBeliefIsKept)
{
    Gaussian<2> g = prior();
    const Gaussian<2> before = g;
    FilterDiagnostics diag;
    SinkLog log;
    diag.sink = &recordEvent;
    diag.sinkContext = &log;
    const ScalarUpdate<2> u = updateScalar<2>(g, 8.1, kNaN, RowVec<2>(0.01, -0.004), 0.01, &diag);
    EXPECT_EQ(u.health, Health::Diverged);
    expectUnchanged(before, g);
    EXPECT_TRUE(diag.diverged);
    EXPECT_EQ(diag.divergences, 1);
    ASSERT_EQ(log.calls, 1);
    EXPECT_EQ(log.last.health, Health::Diverged);
    EXPECT_STREQ(log.last.stage, "updateScalar");
    EXPECT_NE(std::strlen(log.last.what), 0u);
}

TEST(KalmanDivergence, DivergedFlagIsStickyUntilCleared)
{
    Gaussian<2> g = prior();
    FilterDiagnostics diag;
    Mat<2> F = Mat<2>::Identity();
    F(0, 1) = kInf;
    EXPECT_EQ(predictLinearized<2>(g, g.x, F, Mat<2>::Identity(), &diag), Health::Diverged);
    // A later healthy step does not hide the earlier divergence...
    EXPECT_EQ(predictLinearized<2>(g, g.x, Mat<2>::Identity(), Mat<2>::Identity(), &diag), Health::Ok);
    EXPECT_TRUE(diag.diverged);
    // ...until the owner resets.
    diag.clear();
    EXPECT_FALSE(diag.diverged);
    EXPECT_EQ(diag.divergences, 0);
}

TEST(KalmanDivergence, CovarianceOverflowInPredictIsUndone)
{
    Gaussian<2> g = prior();
    const Gaussian<2> before = g;
    FilterDiagnostics diag;
    const Mat<2> F = Mat<2>::Identity() * 1e200;  // P grows to 1e400: inf
    EXPECT_EQ(predictLinearized<2>(g, g.x, F, Mat<2>::Identity(), &diag), Health::Diverged);
    expectUnchanged(before, g);
    EXPECT_TRUE(diag.diverged);
}

TEST(KalmanDivergence, NonPositiveInnovationVarianceIsDiverged)
{
    Gaussian<2> g = prior();
    const Gaussian<2> before = g;
    const ScalarUpdate<2> u = updateScalar<2>(g, 8.1, 8.0, RowVec<2>(0.0, 0.0), 0.0);
    EXPECT_EQ(u.health, Health::Diverged);
    expectUnchanged(before, g);
}

TEST(KalmanDivergence, IndefinitePriorIsRepairedInTheUpdateAndCounted)
{
    Gaussian<2> g;
    g.x << 1.0, 2.0;
    g.P << 1.0, 0.0, 0.0, -0.5;  // broken upstream
    FilterDiagnostics diag;
    const ScalarUpdate<2> u = updateScalar<2>(g, 1.5, 1.0, RowVec<2>(1.0, 0.0), 0.1, &diag);
    EXPECT_EQ(u.health, Health::Recovered);
    EXPECT_EQ(Eigen::LLT<Mat<2>>(g.P).info(), Eigen::Success);
    EXPECT_EQ(diag.recoveries, 1);
    EXPECT_EQ(diag.last.health, Health::Recovered);
    EXPECT_NEAR(diag.last.value, -0.5, 1e-12);  // the eigenvalue that was clamped
    EXPECT_FALSE(diag.diverged);
}

TEST(KalmanDivergence, UnscentedPredictWithANonFiniteSigmaPointIsUndone)
{
    Gaussian<2> g = prior();
    const Gaussian<2> before = g;
    FilterDiagnostics diag;
    const auto f = [](const Vec<2>& x) -> Vec<2> {
        // The model blows up above 42 °C (only some sigma points get there).
        return x(0) > 42.0 ? Vec<2>(kNaN, x(1)) : x;
    };
    EXPECT_EQ(unscentedPredict<2>(g, f, Mat<2>::Identity(), SigmaScheme::thesis(1.0), nullptr, &diag),
              Health::Diverged);
    expectUnchanged(before, g);
    EXPECT_TRUE(diag.diverged);
}

TEST(KalmanDivergence, SigmaPointsFromAnIndefiniteCovarianceAreSpreadFromARepairedOne)
{
    Gaussian<2> g;
    g.P << 1.0, 2.0, 2.0, 1.0;
    SigmaPoints<2> pts;
    FilterDiagnostics diag;
    EXPECT_EQ(generateSigmaPoints<2>(g, SigmaScheme::thesis(1.0), pts, &diag), Health::Recovered);
    EXPECT_TRUE(pts.X.allFinite());
    EXPECT_EQ(diag.recoveries, 1);
}

TEST(KalmanDivergence, InvalidSigmaSchemeIsRejected)
{
    SigmaPoints<2> pts;
    EXPECT_EQ(generateSigmaPoints<2>(prior(), SigmaScheme::thesis(-2.0), pts), Health::Diverged);
}

TEST(KalmanDivergence, ResetAfterDivergenceGivesAWorkingFilterAgain)
{
    const Gaussian<2> initial = prior();
    Gaussian<2> g = initial;
    FilterDiagnostics diag;
    updateScalar<2>(g, 8.0, kInf, RowVec<2>(0.01, 0.0), 0.01, &diag);
    ASSERT_TRUE(diag.diverged);
    g = initial;  // what an estimator's reset() does
    diag.clear();
    const ScalarUpdate<2> u = updateScalar<2>(g, 8.0, 7.9, RowVec<2>(0.01, 0.0), 0.01, &diag);
    EXPECT_EQ(u.health, Health::Ok);
    EXPECT_FALSE(diag.diverged);
    EXPECT_GT(u.nis, 0.0);
}

} // namespace
} // namespace sma::kf
