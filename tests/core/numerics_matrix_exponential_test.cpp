// Transition-matrix helpers against closed forms: the thesis's second-order
// series (6.30), Eigen's expm, and Van Loan's process-noise discretization.
#include "numerics/matrix_exponential.h"

#include <gtest/gtest.h>

namespace sma::numerics {
namespace {

TEST(MatrixExponential, SecondOrderSeriesMatchesExpmToThirdOrderInDt)
{
    Eigen::Matrix2d A;
    A << -2.0, 1.0, 0.5, -3.0;
    for (const double dt : {1e-2, 1e-3}) {
        const Eigen::Matrix2d exact = expm<2>(Eigen::Matrix2d(A * dt));
        const double err = (expmSecondOrder<2>(A, dt) - exact).cwiseAbs().maxCoeff();
        const double third = (A * dt * A * dt * A * dt).cwiseAbs().maxCoeff() / 6.0;
        EXPECT_LT(err, 1.5 * third);
        EXPECT_GT(err, 0.5 * third);
    }
}

TEST(MatrixExponential, ExpmOfANilpotentMatrixIsExact)
{
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
    N(0, 1) = 2.0;
    N(1, 2) = 3.0;  // N^3 = 0: e^N = I + N + N^2/2
    const Eigen::Matrix3d expected = Eigen::Matrix3d::Identity() + N + 0.5 * N * N;
    EXPECT_LT((expm<3>(N) - expected).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(MatrixExponential, VanLoanDiscretizesWhiteAccelerationExactly)
{
    // x = [position, velocity], white acceleration of intensity q:
    // F = [[1, dt], [0, 1]], Qd = q [[dt^3/3, dt^2/2], [dt^2/2, dt]].
    Eigen::Matrix2d A;
    A << 0.0, 1.0, 0.0, 0.0;
    Eigen::Matrix2d Qc = Eigen::Matrix2d::Zero();
    const double q = 4.0, dt = 0.01;
    Qc(1, 1) = q;
    const Discretized<2> d = discretizeVanLoan<2>(A, Qc, dt);
    Eigen::Matrix2d F, Qd;
    F << 1.0, dt, 0.0, 1.0;
    Qd << q * dt * dt * dt / 3, q * dt * dt / 2, q * dt * dt / 2, q * dt;
    EXPECT_LT((d.F - F).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((d.Qd - Qd).cwiseAbs().maxCoeff(), 1e-15);
}

} // namespace
} // namespace sma::numerics
