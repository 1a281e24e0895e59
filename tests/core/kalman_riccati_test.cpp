// solveDare against closed forms, and the steady state of the filters (linear
// reference, EKF machinery, UKF) against solveDare.
#include "filters/kalman_unscented.h"
#include "filters/kalman_update.h"
#include "filters/linear_kalman.h"
#include "filters/riccati.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace sma::kf {
namespace {

double relDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

// Scalar random walk x' = x + w, z = x + v: P^2 - Q P - Q R = 0.
TEST(Dare, RandomWalkMatchesTheClosedForm)
{
    for (const double Q : {1e-6, 1e-2, 1.0, 100.0}) {
        const double R = 0.3;
        const Eigen::MatrixXd one = Eigen::MatrixXd::Identity(1, 1);
        const DareResult d = solveDare(one, one, one * Q, one * R);
        ASSERT_TRUE(d.converged);
        EXPECT_NEAR(d.P(0, 0), 0.5 * (Q + std::sqrt(Q * Q + 4 * Q * R)), 1e-12 * (1 + Q));
        EXPECT_LT(d.relativeResidual, 1e-13);
    }
}

// A scalar stable AR(1) x' = a x + w, z = x + v: P = a^2 P R / (P + R) + Q.
TEST(Dare, StableScalarModelMatchesTheClosedForm)
{
    const double a = 0.8, Q = 0.5, R = 2.0;
    // P (P + R) = a^2 P R + Q (P + R)  =>  P^2 + (R - a^2 R - Q) P - Q R = 0
    const double b = R - a * a * R - Q;
    const double expected = 0.5 * (-b + std::sqrt(b * b + 4 * Q * R));
    const DareResult d = solveDare(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Identity(1, 1),
                                   Eigen::MatrixXd::Constant(1, 1, Q), Eigen::MatrixXd::Constant(1, 1, R));
    EXPECT_NEAR(d.P(0, 0), expected, 1e-13);
}

TEST(Dare, ConvergesQuadraticallyOnAnUnstableFourStateModel)
{
    Eigen::MatrixXd A(4, 4);
    A << 1.02, 0.1, 0.0, 0.0,
         0.0, 1.0, 0.1, 0.0,
         0.0, 0.0, 0.95, 0.2,
         0.05, 0.0, -0.2, 0.97;
    Eigen::MatrixXd H(1, 4);
    H << 1.0, 0.0, 0.3, 0.0;
    const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(4, 4) * 1e-3;
    const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, 1e-2);
    const DareResult d = solveDare(A, H, Q, R);
    EXPECT_TRUE(d.converged);
    EXPECT_LT(d.iterations, 30);
    EXPECT_LT(d.relativeResidual, 1e-12);
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(d.P).info(), Eigen::Success);
}

TEST(Dare, RejectsMismatchedDimensionsNamingTheArgument)
{
    const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2);
    try {
        solveDare(A, Eigen::MatrixXd::Identity(1, 3), A, Eigen::MatrixXd::Identity(1, 1));
        FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("H is 1x3"), std::string::npos) << e.what();
    }
    EXPECT_THROW(solveDare(A, Eigen::MatrixXd::Identity(1, 2), A, Eigen::MatrixXd::Zero(1, 1)),
                 std::invalid_argument);
}

struct CvModel {
    Mat<2> F, Q;
    RowVec<2> H;
    double R;
};
CvModel constantVelocity()
{
    CvModel m;
    const double dt = 0.01, q = 4.0;
    m.F << 1.0, dt, 0.0, 1.0;
    m.Q << q * dt * dt * dt / 3, q * dt * dt / 2, q * dt * dt / 2, q * dt;
    m.H << 1.0, 0.0;
    m.R = 0.05 * 0.05;
    return m;
}

// The covariance recursion does not depend on the data, so the filters are run
// on z = 0; after enough steps P- and P+ must be the DARE solution.
TEST(SteadyState, FiltersConvergeToTheDareSolution)
{
    const CvModel m = constantVelocity();
    const DareResult d = solveDare(m.F, m.H, m.Q, Eigen::MatrixXd::Constant(1, 1, m.R));
    ASSERT_TRUE(d.converged);
    const Eigen::MatrixXd posterior = posteriorFromPrior(d.P, m.H, Eigen::MatrixXd::Constant(1, 1, m.R));

    LinearKalman<2> ref(Vec<2>::Zero(), Mat<2>::Identity() * 10.0);
    Gaussian<2> ekf, ukf;
    ekf.P = ukf.P = Mat<2>::Identity() * 10.0;
    const auto f = [&](const Vec<2>& x) -> Vec<2> { return m.F * x; };
    const auto h = [&](const Vec<2>& x) { return (m.H * x).value(); };
    Mat<2> refPrior, ekfPrior, ukfPrior;
    for (int k = 0; k < 5000; ++k) {
        ref.predict(m.F, m.Q);
        refPrior = ref.P();
        ref.update(Vec<1>::Zero(), m.H, Mat<1>::Constant(m.R));

        predictLinearized<2>(ekf, m.F * ekf.x, m.F, m.Q);
        ekfPrior = ekf.P;
        updateScalar<2>(ekf, 0.0, (m.H * ekf.x).value(), m.H, m.R);

        unscentedPredict<2>(ukf, f, m.Q, SigmaScheme::scaled(0.5));
        ukfPrior = ukf.P;
        unscentedUpdateScalar<2>(ukf, 0.0, h, m.R, SigmaScheme::scaled(0.5));
    }
    EXPECT_LT(relDiff(refPrior, d.P), 1e-9);
    EXPECT_LT(relDiff(ekfPrior, d.P), 1e-9);
    EXPECT_LT(relDiff(ukfPrior, d.P), 1e-9);
    EXPECT_LT(relDiff(ref.P(), posterior), 1e-9);
    EXPECT_LT(relDiff(ekf.P, posterior), 1e-9);
    EXPECT_LT(relDiff(ukf.P, posterior), 1e-9);
}

} // namespace
} // namespace sma::kf
