// Powell-hybrid dogleg solver on the Moré-Garbow-Hillstrom test problems (ACM
// TOMS 7, 1981) from their standard starting points, plus the cases the SMA
// implicit time update meets: a good initial guess, a kinked residual, a model
// that returns NaN away from the root, and systems without a root.
#include "numerics/dogleg_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sma::numerics {
namespace {

using V2 = Eigen::Vector2d;

TEST(Dogleg, SolvesRosenbrockFromTheStandardStart)
{
    const auto f = [](const V2& x) { return V2(10.0 * (x(1) - x(0) * x(0)), 1.0 - x(0)); };
    const SolveResult<2> r = solveDogleg<2>(f, V2(-1.2, 1.0));
    ASSERT_EQ(r.status, SolveStatus::Converged) << solveStatusName(r.status);
    EXPECT_NEAR(r.x(0), 1.0, 1e-10);
    EXPECT_NEAR(r.x(1), 1.0, 1e-10);
    EXPECT_LE(r.residualNorm, 1e-10);
}

TEST(Dogleg, SolvesPowellsBadlyScaledFunction)
{
    const auto f = [](const V2& x) {
        return V2(1e4 * x(0) * x(1) - 1.0, std::exp(-x(0)) + std::exp(-x(1)) - 1.0001);
    };
    const SolveResult<2> r = solveDogleg<2>(f, V2(0.0, 1.0));
    ASSERT_EQ(r.status, SolveStatus::Converged) << solveStatusName(r.status);
    EXPECT_NEAR(r.x(0), 1.098159e-05, 1e-11);
    EXPECT_NEAR(r.x(1), 9.106146, 1e-6);
}

// Freudenstein-Roth: root (5, 4); from the standard start (0.5, -2) descent
// methods (MINPACK's hybrd included) are drawn into the local minimizer of
// ||f|| at (11.4128, -0.89681) with ||f||^2 = 48.9842. The solver must say so
// (Stalled there) rather than claim convergence; from a start in the root's
// basin it converges.
const auto freudensteinRoth = [](const V2& x) {
    return V2(-13.0 + x(0) + ((5.0 - x(1)) * x(1) - 2.0) * x(1),
              -29.0 + x(0) + ((x(1) + 1.0) * x(1) - 14.0) * x(1));
};

TEST(Dogleg, FreudensteinRothFromTheStandardStartStallsCleanlyAtTheKnownLocalMinimum)
{
    const SolveResult<2> r = solveDogleg<2>(freudensteinRoth, V2(0.5, -2.0));
    EXPECT_EQ(r.status, SolveStatus::Stalled) << solveStatusName(r.status);
    EXPECT_NEAR(r.x(0), 11.4128, 1e-3);
    EXPECT_NEAR(r.x(1), -0.89681, 1e-4);
    EXPECT_NEAR(r.residualNorm * r.residualNorm, 48.9842, 1e-3);
    EXPECT_TRUE(r.x.allFinite());
}

TEST(Dogleg, SolvesFreudensteinRothFromStartsInTheRootsBasin)
{
    for (const V2& start : {V2(6.0, 3.0), V2(0.5, 2.0), V2(15.0, 6.0)}) {
        const SolveResult<2> r = solveDogleg<2>(freudensteinRoth, start);
        ASSERT_EQ(r.status, SolveStatus::Converged) << "start " << start.transpose();
        EXPECT_NEAR(r.x(0), 5.0, 1e-10);
        EXPECT_NEAR(r.x(1), 4.0, 1e-10);
    }
}

TEST(Dogleg, SolvesHelicalValleyInThreeDimensions)
{
    using V3 = Eigen::Vector3d;
    const auto f = [](const V3& x) {
        const double pi = 3.14159265358979323846;
        const double theta = (x(0) > 0 ? 0.0 : 0.5) + std::atan(x(1) / x(0)) / (2.0 * pi);
        return V3(10.0 * (x(2) - 10.0 * theta), 10.0 * (std::hypot(x(0), x(1)) - 1.0), x(2));
    };
    const SolveResult<3> r = solveDogleg<3>(f, V3(-1.0, 0.0, 0.0));
    ASSERT_EQ(r.status, SolveStatus::Converged) << solveStatusName(r.status);
    EXPECT_NEAR(r.x(0), 1.0, 1e-9);
    EXPECT_NEAR(r.x(1), 0.0, 1e-9);
    EXPECT_NEAR(r.x(2), 0.0, 1e-9);
}

TEST(Dogleg, ReportsStalledOnASystemWithNoRoot)
{
    // ||f|| >= 1 everywhere; its minimum (0, 0) is not a root.
    const auto f = [](const V2& x) { return V2(x(0) * x(0) + x(1) * x(1) + 1.0, x(0) - x(1)); };
    const SolveResult<2> r = solveDogleg<2>(f, V2(1.0, 2.0));
    EXPECT_EQ(r.status, SolveStatus::Stalled) << solveStatusName(r.status);
    EXPECT_FALSE(r.converged());
    EXPECT_NEAR(r.residualNorm, 1.0, 1e-6);
    EXPECT_TRUE(r.x.allFinite());
}

TEST(Dogleg, ReportsStalledOnInconsistentLinearEquations)
{
    const auto f = [](const V2& x) { return V2(x(0) - x(1) - 1.0, x(0) - x(1) + 1.0); };
    const SolveResult<2> r = solveDogleg<2>(f, V2(1.0, 2.0));
    EXPECT_EQ(r.status, SolveStatus::Stalled);
    EXPECT_NEAR(r.residualNorm, std::sqrt(2.0), 1e-9);  // the least-squares optimum
}

TEST(Dogleg, ReportsNonFiniteWhenTheStartingResidualIsNotFinite)
{
    const auto f = [](const V2& x) { return V2(std::log(x(0)), x(1)); };
    const SolveResult<2> r = solveDogleg<2>(f, V2(-1.0, 0.0));
    EXPECT_EQ(r.status, SolveStatus::NonFinite);
}

TEST(Dogleg, BacksOffFromStepsIntoARegionWhereTheModelIsUndefined)
{
    // A Newton step from x0 = 0.1 lands at negative x(0), where log is NaN.
    const auto f = [](const V2& x) { return V2(std::log(x(0)) - 1.0, x(1) - x(0)); };
    const SolveResult<2> r = solveDogleg<2>(f, V2(0.1, 0.0));
    ASSERT_EQ(r.status, SolveStatus::Converged);
    EXPECT_NEAR(r.x(0), std::exp(1.0), 1e-10);
}

TEST(Dogleg, ConvergesAcrossAKinkInTheResidual)
{
    // Piecewise-linear like the clamped phase kinetics: slope changes at x0 = 1,
    // root at x0 = 6.1 / 5.1 just past the kink.
    const auto f = [](const V2& x) {
        return V2(x(0) + 4.0 * std::max(0.0, x(0) - 1.0) + 0.1 * x(1) - 2.1, x(1) - x(0));
    };
    for (const V2& start : {V2(0.9, 0.9), V2(1.0, 1.0), V2(3.0, 3.0), V2(-5.0, 2.0)}) {
        const SolveResult<2> r = solveDogleg<2>(f, start);
        ASSERT_EQ(r.status, SolveStatus::Converged) << "start " << start.transpose();
        EXPECT_NEAR(r.x(0), 6.1 / 5.1, 1e-12);
        EXPECT_LE(r.iterations, 10);
    }
}

TEST(Dogleg, IsCheapFromAGoodInitialGuess)
{
    // The implicit SMA time update starts from the previous state: a 2x2 solve
    // from a guess ~1e-3 off must take a handful of iterations.
    const auto f = [](const V2& x) { return V2(x(0) * x(0) + x(1) - 3.0, x(0) - x(1) * x(1) + 1.0); };
    const SolveResult<2> r = solveDogleg<2>(f, V2(1.2288, 1.4916));
    ASSERT_EQ(r.status, SolveStatus::Converged);
    EXPECT_LE(r.iterations, 4);
    EXPECT_LE(r.evaluations, 4 * 3);
}

TEST(Dogleg, UserJacobianGivesTheSameRootWithFewerEvaluations)
{
    const auto f = [](const V2& x) { return V2(10.0 * (x(1) - x(0) * x(0)), 1.0 - x(0)); };
    const auto J = [](const V2& x) {
        Eigen::Matrix2d j;
        j << -20.0 * x(0), 10.0, -1.0, 0.0;
        return j;
    };
    const SolveResult<2> fd = solveDogleg<2>(f, V2(-1.2, 1.0));
    const SolveResult<2> an = solveDogleg<2>(f, J, V2(-1.2, 1.0));
    ASSERT_EQ(an.status, SolveStatus::Converged);
    EXPECT_NEAR(an.x(0), 1.0, 1e-12);
    EXPECT_LT(an.evaluations, fd.evaluations);
}

TEST(Dogleg, StopsAtTheIterationLimit)
{
    DoglegOptions opt;
    opt.maxIterations = 3;
    const auto f = [](const V2& x) {
        return V2(1e4 * x(0) * x(1) - 1.0, std::exp(-x(0)) + std::exp(-x(1)) - 1.0001);
    };
    const SolveResult<2> r = solveDogleg<2>(f, V2(0.0, 1.0), opt);
    EXPECT_EQ(r.status, SolveStatus::MaxIterations);
    EXPECT_EQ(r.iterations, 3);
}

} // namespace
} // namespace sma::numerics
