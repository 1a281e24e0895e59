// Per-step code must not touch the heap (hours at 1 kHz). The binary's counting
// operator new (allocation_counter.cpp) is read before and after the EKF, UKF,
// dogleg and Dormand-Prince steps.
// Fixed-size Eigen objects never allocate; this catches std::vector,
// std::function or std::string sneaking into a step.
#include "filters/kalman_unscented.h"
#include "filters/kalman_update.h"
#include "numerics/dogleg_solver.h"
#include "numerics/runge_kutta.h"

#include <gtest/gtest.h>

#include "allocation_counter.h"

namespace sma::kf {
namespace {

TEST(NoAllocation, FilterAndSolverStepsDoNotAllocate)
{
    Gaussian<6> g;
    g.P = Mat<6>::Identity();
    Mat<6> F = Mat<6>::Identity();
    F(0, 1) = 0.01;
    const Mat<6> Q = Mat<6>::Identity() * 1e-4;
    RowVec<6> H = RowVec<6>::Zero();
    H(0) = 1.0;
    H(2) = 0.5;
    FilterDiagnostics diag;
    const auto f = [&](const Vec<6>& x) -> Vec<6> { return F * x + 0.01 * x.cwiseAbs2(); };
    const auto h = [&](const Vec<6>& x) { return (H * x).value() + 0.1 * x(1) * x(1); };
    const auto residual = [](const Eigen::Vector2d& x) {
        return Eigen::Vector2d(x(0) * x(0) + x(1) - 3.0, x(0) - x(1) * x(1) + 1.0);
    };
    const auto rhs = [](double /*t*/, const Eigen::Vector2d& y) { return Eigen::Vector2d(y(1), -y(0)); };

    const long before = sma::test::allocationCount();
    double sink = 0.0;
    for (int k = 0; k < 100; ++k) {
        predictLinearized<6>(g, F * g.x, F, Q, &diag);
        sink += updateScalar<6>(g, 0.1, (H * g.x).value(), H, 0.01, &diag).nis;
        SigmaPoints<6> propagated;
        unscentedPredict<6>(g, f, Q, SigmaScheme::thesis(0.0), &propagated, &diag);
        SigmaPoints<6, 25> augmented;
        augmentWithProcessNoise<6>(propagated, Q, augmented, &diag);
        sink += unscentedUpdateScalar(g, augmented, 0.1, h, 0.01, &diag).nis;
        sink += unscentedUpdateScalar<6>(g, 0.1, h, 0.01, SigmaScheme::scaled(0.5), &diag).nis;
        sink += numerics::solveDogleg<2>(residual, Eigen::Vector2d(1.0, 1.0)).x(0);
        sink += numerics::dopriStep<2>(rhs, 0.0, Eigen::Vector2d(1.0, 0.0), 1e-3)(0);
    }
    const long after = sma::test::allocationCount();
    EXPECT_EQ(after - before, 0);
    EXPECT_TRUE(std::isfinite(sink));
    // The counter itself works (so the test can fail).
    static int* volatile probe = nullptr;
    probe = new int(3);
    EXPECT_EQ(sma::test::allocationCount(), after + 1);
    delete probe;
}

} // namespace
} // namespace sma::kf

// Every SMA estimator's step() (the live path: hours at up to 1 kHz) after construction.
#include "estimators/estimator.h"
#include "model/material_params.h"

namespace sma::est {
namespace {

TEST(NoAllocation, EstimatorStepsDoNotAllocate)
{
    const MaterialParams p = loadParams("thesis-table-3.1");
    for (const auto& name : estimatorNames()) {
        auto e = makeEstimator(name, p, SystemKind::Spring);
        e->step({0.0, 0.0, 19.9});  // first sample outside the count
        const long before = sma::test::allocationCount();
        double sink = 0.0;
        for (int k = 1; k <= 1500; ++k) {
            // A 0 -> 7 V ramp through the reverse zone, a NaN resistance now and then.
            const double t = 0.01 * k, V = std::min(7.0, 0.7 * t);
            const double R = (k % 97 == 0) ? std::nan("") : 19.9 - (t > 6.0 ? 0.15 * (t - 6.0) : 0.0);
            sink += e->step({t, V, R}).delta_mm;
        }
        EXPECT_EQ(sma::test::allocationCount() - before, 0) << name;
        EXPECT_TRUE(std::isfinite(sink)) << name;
    }
}

} // namespace
} // namespace sma::est
