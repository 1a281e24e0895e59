// On a linear-Gaussian model the EKF (exact Jacobians) and the UKF (any valid
// sigma scheme; points regenerated, or reused from the time update with the
// process noise added) are the Kalman filter. These tests pin that down to 1e-9
// at every step, against the independent LinearKalman reference.
#include "filters/kalman_unscented.h"
#include "filters/kalman_update.h"
#include "filters/linear_kalman.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace sma::kf {
namespace {

template <int N> struct LinearModel {
    Mat<N> F;
    Mat<N> Q;
    RowVec<N> H;
    double R;
    Gaussian<N> prior;
};

// Constant-velocity model sampled at dt = 0.01 s: position in mm, velocity in mm/s,
// white-acceleration process noise, position measured.
LinearModel<2> constantVelocity()
{
    LinearModel<2> m;
    const double dt = 0.01, q = 4.0;
    m.F << 1.0, dt, 0.0, 1.0;
    m.Q << q * dt * dt * dt / 3, q * dt * dt / 2, q * dt * dt / 2, q * dt;
    m.H << 1.0, 0.0;
    m.R = 0.05 * 0.05;
    m.prior.x << 0.5, -1.0;
    m.prior.P << 1.0, 0.1, 0.1, 4.0;
    return m;
}

// A 4-state model: two coupled damped oscillators plus noise, measured through a
// mix of the states (like the resistance mixing temperature and stress).
LinearModel<4> coupledOscillators()
{
    LinearModel<4> m;
    m.F << 0.99, 0.05, 0.01, 0.00,
          -0.20, 0.97, 0.00, 0.02,
           0.00, 0.01, 0.98, 0.04,
           0.03, 0.00, -0.15, 0.96;
    Mat<4> G;
    G << 0.1, 0.0, 0.0, 0.0,
         0.02, 0.2, 0.0, 0.0,
         0.0, 0.01, 0.05, 0.0,
         0.01, 0.0, 0.02, 0.1;
    m.Q = G * G.transpose();
    m.H << 1.0, 0.0, 0.5, 0.0;
    m.R = 0.01;
    m.prior.x << 1.0, 0.0, -1.0, 0.5;
    m.prior.P = Mat<4>::Identity() * 0.5;
    m.prior.P(0, 2) = m.prior.P(2, 0) = 0.1;
    return m;
}

// A truth trajectory and its measurements with fixed-seed Gaussian noise.
template <int N> std::vector<double> simulate(const LinearModel<N>& m, int steps, unsigned seed)
{
    std::mt19937 rng(seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    const Mat<N> Lq = m.Q.llt().matrixL();
    Vec<N> x = m.prior.x;
    std::vector<double> z;
    for (int k = 0; k < steps; ++k) {
        Vec<N> w;
        for (int i = 0; i < N; ++i) w(i) = n01(rng);
        x = m.F * x + Lq * w;
        z.push_back((m.H * x).value() + std::sqrt(m.R) * n01(rng));
    }
    return z;
}

constexpr double kTol = 1e-9;
constexpr int kSteps = 200;

template <int N, int M>
void expectSame(const LinearKalman<N, M>& ref, const Gaussian<N>& g, int step, const char* phase)
{
    ASSERT_LE((ref.x() - g.x).cwiseAbs().maxCoeff(), kTol) << phase << " step " << step;
    ASSERT_LE((ref.P() - g.P).cwiseAbs().maxCoeff(), kTol) << phase << " step " << step;
}

template <int N> void runEkf(const LinearModel<N>& m)
{
    const std::vector<double> z = simulate(m, kSteps, 42);
    LinearKalman<N> ref(m.prior.x, m.prior.P);
    Gaussian<N> g = m.prior;
    FilterDiagnostics diag;
    for (int k = 0; k < kSteps; ++k) {
        ref.predict(m.F, m.Q);
        ASSERT_EQ(predictLinearized<N>(g, m.F * g.x, m.F, m.Q, &diag), Health::Ok);
        expectSame(ref, g, k, "predict");
        ref.update(Vec<1>::Constant(z[k]), m.H, Mat<1>::Constant(m.R));
        const ScalarUpdate<N> u = updateScalar<N>(g, z[k], (m.H * g.x).value(), m.H, m.R, &diag);
        ASSERT_EQ(u.health, Health::Ok);
        expectSame(ref, g, k, "update");
        EXPECT_NEAR(u.innovation, ref.innovation()(0), kTol);
        EXPECT_NEAR(u.S, ref.S()(0, 0), kTol);
        EXPECT_NEAR(u.nis, u.innovation * u.innovation / ref.S()(0, 0), kTol);
    }
    EXPECT_EQ(diag.recoveries, 0);
    EXPECT_FALSE(diag.diverged);
}

enum class Mode { Regenerate, ReuseWithProcessNoise };

template <int N> void runUkf(const LinearModel<N>& m, const SigmaScheme& scheme, Mode mode)
{
    const std::vector<double> z = simulate(m, kSteps, 7);
    LinearKalman<N> ref(m.prior.x, m.prior.P);
    Gaussian<N> g = m.prior;
    FilterDiagnostics diag;
    const auto f = [&](const Vec<N>& x) -> Vec<N> { return m.F * x; };
    const auto h = [&](const Vec<N>& x) { return (m.H * x).value(); };
    for (int k = 0; k < kSteps; ++k) {
        ref.predict(m.F, m.Q);
        SigmaPoints<N> propagated;
        ASSERT_EQ(unscentedPredict<N>(g, f, m.Q, scheme, &propagated, &diag), Health::Ok);
        expectSame(ref, g, k, "predict");
        ref.update(Vec<1>::Constant(z[k]), m.H, Mat<1>::Constant(m.R));
        ScalarUpdate<N> u;
        if (mode == Mode::Regenerate) {
            u = unscentedUpdateScalar<N>(g, z[k], h, m.R, scheme, &diag);
        } else {
            SigmaPoints<N, 4 * N + 1> pts;
            ASSERT_EQ(augmentWithProcessNoise<N>(propagated, m.Q, pts, &diag), Health::Ok);
            u = unscentedUpdateScalar(g, pts, z[k], h, m.R, &diag);
        }
        ASSERT_EQ(u.health, Health::Ok);
        expectSame(ref, g, k, "update");
        EXPECT_NEAR(u.innovation, ref.innovation()(0), kTol);
        EXPECT_NEAR(u.S, ref.S()(0, 0), kTol);
    }
    EXPECT_EQ(diag.recoveries, 0);
}

TEST(KalmanLinearEquivalence, EkfEqualsLinearKalmanOnConstantVelocity) { runEkf(constantVelocity()); }
TEST(KalmanLinearEquivalence, EkfEqualsLinearKalmanOnCoupledOscillators) { runEkf(coupledOscillators()); }

TEST(KalmanLinearEquivalence, UkfThesisSchemeRegeneratedPointsEqualsLinearKalman)
{
    runUkf(constantVelocity(), SigmaScheme::thesis(3.0 - 2), Mode::Regenerate);
    runUkf(coupledOscillators(), SigmaScheme::thesis(3.0 - 4), Mode::Regenerate);
}

TEST(KalmanLinearEquivalence, UkfThesisSchemeReusedPointsEqualsLinearKalman)
{
    runUkf(constantVelocity(), SigmaScheme::thesis(3.0 - 2), Mode::ReuseWithProcessNoise);
    runUkf(coupledOscillators(), SigmaScheme::thesis(3.0 - 4), Mode::ReuseWithProcessNoise);
}

TEST(KalmanLinearEquivalence, UkfScaledSchemeRegeneratedPointsEqualsLinearKalman)
{
    runUkf(constantVelocity(), SigmaScheme::scaled(0.5, 2.0, 0.0), Mode::Regenerate);
    runUkf(coupledOscillators(), SigmaScheme::scaled(0.5, 2.0, 0.0), Mode::Regenerate);
    // A very small alpha puts huge opposite-sign weights on the points; the
    // shifted weighted sums must still be exact.
    runUkf(coupledOscillators(), SigmaScheme::scaled(1e-3, 2.0, 0.0), Mode::Regenerate);
}

TEST(KalmanLinearEquivalence, UkfScaledSchemeReusedPointsEqualsLinearKalman)
{
    runUkf(constantVelocity(), SigmaScheme::scaled(0.5, 2.0, 0.0), Mode::ReuseWithProcessNoise);
    runUkf(coupledOscillators(), SigmaScheme::scaled(0.5, 2.0, 1.0), Mode::ReuseWithProcessNoise);
}

// The literal thesis reading (5.10 on the bare propagated points) leaves Q out of
// P_Y and P_XY: it is the KF only when Q = 0, and visibly not otherwise.
TEST(KalmanLinearEquivalence, LiteralPointReuseMissesProcessNoiseInTheGain)
{
    for (const bool withNoise : {false, true}) {
        LinearModel<2> m = constantVelocity();
        if (!withNoise) m.Q.setZero();
        LinearKalman<2> ref(m.prior.x, m.prior.P);
        Gaussian<2> g = m.prior;
        const auto f = [&](const Vec<2>& x) -> Vec<2> { return m.F * x; };
        const auto h = [&](const Vec<2>& x) { return (m.H * x).value(); };
        double maxDiff = 0.0;
        for (int k = 0; k < 50; ++k) {
            ref.predict(m.F, m.Q);
            SigmaPoints<2> propagated;
            unscentedPredict<2>(g, f, m.Q, SigmaScheme::thesis(1.0), &propagated);
            ref.update(Vec<1>::Constant(0.3), m.H, Mat<1>::Constant(m.R));
            unscentedUpdateScalar(g, propagated, 0.3, h, m.R);
            maxDiff = std::max(maxDiff, (ref.P() - g.P).cwiseAbs().maxCoeff());
        }
        if (withNoise)
            EXPECT_GT(maxDiff, 1e-6);
        else
            EXPECT_LT(maxDiff, kTol);
    }
}

TEST(KalmanLinearEquivalence, VectorUpdateEqualsLinearKalmanWithTwoMeasurements)
{
    LinearModel<4> m = coupledOscillators();
    MatMN<2, 4> H;
    H << 1.0, 0.0, 0.5, 0.0, 0.0, 1.0, 0.0, -0.3;
    Mat<2> R;
    R << 0.01, 0.002, 0.002, 0.04;
    LinearKalman<4, 2> ref(m.prior.x, m.prior.P);
    Gaussian<4> g = m.prior;
    std::mt19937 rng(3);
    std::normal_distribution<double> n01(0.0, 1.0);
    for (int k = 0; k < kSteps; ++k) {
        ref.predict(m.F, m.Q);
        predictLinearized<4>(g, m.F * g.x, m.F, m.Q);
        const Vec<2> z(n01(rng), n01(rng));
        ref.update(z, H, R);
        const Update<4, 2> u = update<4, 2>(g, z, H * g.x, H, R);
        ASSERT_EQ(u.health, Health::Ok);
        expectSame(ref, g, k, "update");
        const Vec<2> nu = ref.innovation();
        EXPECT_NEAR(u.nis, nu.dot(ref.S().inverse() * nu), kTol);
    }
}

} // namespace
} // namespace sma::kf
