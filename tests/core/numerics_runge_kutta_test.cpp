// Dormand-Prince 5(4) and RK4: convergence order, polynomial exactness, the
// embedded error estimate, and the adaptive driver.
#include "numerics/runge_kutta.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sma::numerics {
namespace {

using V1 = Eigen::Matrix<double, 1, 1>;

// y' = -y + sin t, y(0) = 1  =>  y = 1.5 e^-t + (sin t - cos t) / 2.
const auto forcedDecay = [](double t, const V1& y) { return V1(-y(0) + std::sin(t)); };
double forcedDecayExact(double t) { return 1.5 * std::exp(-t) + 0.5 * (std::sin(t) - std::cos(t)); }

template <class Step> double globalError(Step step, double h, double T)
{
    V1 y(1.0);
    const int n = static_cast<int>(std::lround(T / h));
    for (int k = 0; k < n; ++k) y = step(k * h, y, h);
    return std::abs(y(0) - forcedDecayExact(T));
}

TEST(DormandPrince, IsFifthOrderOnAForcedLinearDecay)
{
    const auto step = [](double t, const V1& y, double h) { return dopriStep<1>(forcedDecay, t, y, h); };
    const double e1 = globalError(step, 0.1, 4.0);
    const double e2 = globalError(step, 0.05, 4.0);
    const double e3 = globalError(step, 0.025, 4.0);
    EXPECT_NEAR(e1 / e2, 32.0, 4.0) << e1 << " " << e2;
    EXPECT_NEAR(e2 / e3, 32.0, 3.0) << e2 << " " << e3;
    EXPECT_LT(e3, 1e-11);
}

TEST(RungeKutta4, IsFourthOrderOnAForcedLinearDecay)
{
    const auto step = [](double t, const V1& y, double h) { return rk4Step<1>(forcedDecay, t, y, h); };
    const double e1 = globalError(step, 0.1, 4.0);
    const double e2 = globalError(step, 0.05, 4.0);
    EXPECT_NEAR(e1 / e2, 16.0, 2.0);
}

// y' = p(t): a 5th-order method integrates polynomials of degree <= 4 exactly,
// even in one huge step; degree 5 it does not. The embedded 4th-order solution
// is exact to degree 3, so the error estimate vanishes there and not at degree 4.
TEST(DormandPrince, IsExactOnPolynomialsUpToDegreeFour)
{
    const double t0 = 0.3, h = 1.7;
    for (int degree = 0; degree <= 5; ++degree) {
        const auto f = [degree](double t, const V1&) { return V1(std::pow(t, degree)); };
        V1 err;
        const V1 y = dopriStep<1>(f, t0, V1(2.0), h, &err);
        const double exact = 2.0 + (std::pow(t0 + h, degree + 1) - std::pow(t0, degree + 1)) / (degree + 1);
        if (degree <= 4) {
            EXPECT_NEAR(y(0), exact, 1e-13 * std::abs(exact)) << "degree " << degree;
        } else {
            EXPECT_GT(std::abs(y(0) - exact), 1e-6) << "degree 5 should not be exact";
        }
        if (degree <= 3)
            EXPECT_NEAR(err(0), 0.0, 1e-13 * std::abs(exact)) << "degree " << degree;
        else
            EXPECT_GT(std::abs(err(0)), 1e-6) << "degree " << degree;
    }
}

TEST(DormandPrince, EmbeddedErrorEstimateShrinksLikeHToTheFifth)
{
    V1 errBig, errSmall;
    dopriStep<1>(forcedDecay, 0.5, V1(1.0), 0.2, &errBig);
    dopriStep<1>(forcedDecay, 0.5, V1(1.0), 0.1, &errSmall);
    EXPECT_NEAR(errBig(0) / errSmall(0), 32.0, 5.0);
}

TEST(DormandPrince, WorksOnVectorSystems)
{
    // Harmonic oscillator: one period returns to the start.
    using V2 = Eigen::Vector2d;
    const auto f = [](double, const V2& y) { return V2(y(1), -y(0)); };
    V2 y(1.0, 0.0);
    const double pi = 3.14159265358979323846;
    const int n = 200;
    for (int k = 0; k < n; ++k) y = dopriStep<2>(f, 0.0, y, 2 * pi / n);
    EXPECT_NEAR(y(0), 1.0, 1e-10);
    EXPECT_NEAR(y(1), 0.0, 1e-10);
}

TEST(DopriIntegrate, MeetsItsToleranceWithAdaptiveSteps)
{
    DopriOptions opt;
    opt.relTol = 1e-10;
    opt.absTol = 1e-12;
    const IntegrateResult<1> r = dopriIntegrate<1>(forcedDecay, 0.0, V1(1.0), 10.0, opt);
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.t, 10.0);
    EXPECT_NEAR(r.y(0), forcedDecayExact(10.0), 1e-8);
    EXPECT_GT(r.accepted, 5);
    EXPECT_LT(r.accepted, 1000);
}

TEST(DopriIntegrate, IntegratesBackwardsInTime)
{
    const IntegrateResult<1> r = dopriIntegrate<1>(forcedDecay, 3.0, V1(forcedDecayExact(3.0)), 1.0);
    ASSERT_TRUE(r.ok);
    EXPECT_NEAR(r.y(0), forcedDecayExact(1.0), 1e-7);
}

TEST(DopriIntegrate, GivesUpCleanlyWhenTheRightHandSideIsNotFinite)
{
    const auto f = [](double t, const V1& y) {
        return V1(t > 0.5 ? std::numeric_limits<double>::quiet_NaN() : -y(0));
    };
    const IntegrateResult<1> r = dopriIntegrate<1>(f, 0.0, V1(1.0), 1.0);
    EXPECT_FALSE(r.ok);
    EXPECT_LE(r.t, 0.5 + 1e-9);
    EXPECT_TRUE(r.y.allFinite());
}

} // namespace
} // namespace sma::numerics
