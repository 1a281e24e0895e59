// Finite-difference Jacobians against analytic ones.
#include "numerics/numeric_jacobian.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sma::numerics {
namespace {

using V3 = Eigen::Vector3d;

// f: R^3 -> R^2 with components of very different magnitude (like °C and MPa).
Eigen::Vector2d f(const V3& x)
{
    return Eigen::Vector2d(std::sin(x(0)) * x(1) + x(2) * x(2), 1e3 * std::exp(0.01 * x(1)) - x(0) * x(2));
}
Eigen::Matrix<double, 2, 3> fJacobian(const V3& x)
{
    Eigen::Matrix<double, 2, 3> J;
    J << std::cos(x(0)) * x(1), std::sin(x(0)), 2 * x(2),
         -x(2), 10.0 * std::exp(0.01 * x(1)), -x(0);
    return J;
}

// Bound on a difference quotient's error: truncation (second/third derivatives
// are O(1) here) plus round-off of |f| over the step.
double tolerance(double fi, double xj, double relStep, double order)
{
    const double h = relStep * std::max(std::abs(xj), 1.0);
    return 4.0 * std::numeric_limits<double>::epsilon() * std::abs(fi) / h + 10.0 * std::pow(h, order);
}

TEST(NumericJacobian, ForwardDifferenceMatchesTheAnalyticJacobian)
{
    const V3 x(0.7, 150.0, -3.0);
    const Eigen::Vector2d fx = f(x);
    const Eigen::Matrix<double, 2, 3> J = jacobianForward<3>(f, x);
    const Eigen::Matrix<double, 2, 3> exact = fJacobian(x);
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 3; ++j)
            EXPECT_NEAR(J(i, j), exact(i, j), tolerance(fx(i), x(j), kForwardStep, 1.0)) << i << "," << j;
    // Reusing a known f(x) gives the same result.
    EXPECT_EQ(jacobianForward<3>(f, x, fx), J);
}

TEST(NumericJacobian, CentralDifferenceMatchesTheAnalyticJacobianMoreClosely)
{
    const V3 x(0.7, 150.0, -3.0);
    const Eigen::Vector2d fx = f(x);
    const Eigen::Matrix<double, 2, 3> C = jacobianCentral<3>(f, x);
    const Eigen::Matrix<double, 2, 3> exact = fJacobian(x);
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 3; ++j)
            EXPECT_NEAR(C(i, j), exact(i, j), tolerance(fx(i), x(j), kCentralStep, 2.0)) << i << "," << j;
    const double fwd = (jacobianForward<3>(f, x) - exact).cwiseAbs().maxCoeff();
    const double ctr = (C - exact).cwiseAbs().maxCoeff();
    EXPECT_LT(ctr, 0.1 * fwd);
}

TEST(NumericJacobian, ScalarFunctionGivesAGradientRow)
{
    const auto g = [](const V3& x) { return x(0) * x(1) * x(2); };
    const Eigen::Matrix<double, 1, 3> H = jacobianCentral<3>(g, V3(1.0, 2.0, 3.0));
    EXPECT_NEAR(H(0), 6.0, 1e-9);
    EXPECT_NEAR(H(1), 3.0, 1e-9);
    EXPECT_NEAR(H(2), 2.0, 1e-9);
}

TEST(NumericJacobian, StepScalesWithTheComponentSoLargeStatesAreResolved)
{
    // At sigma ~ 1e6 an absolute step of 1.5e-8 would vanish in round-off.
    const auto g = [](const Eigen::Vector2d& x) { return Eigen::Vector2d(x(0) * x(0), x(1)); };
    const Eigen::Matrix2d J = jacobianForward<2>(g, Eigen::Vector2d(1e6, 0.0));
    EXPECT_NEAR(J(0, 0), 2e6, 1.0);
    EXPECT_NEAR(J(1, 1), 1.0, 1e-7);
}

} // namespace
} // namespace sma::numerics
