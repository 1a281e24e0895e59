// Cost of the per-step building blocks at the state sizes the SMA estimators use
// (budget: a full filter step well under 1 ms at 1 kHz on one core).
#include "filters/kalman_unscented.h"
#include "filters/kalman_update.h"
#include "numerics/dogleg_solver.h"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

using namespace sma::kf;

// 2-state EKF scalar measurement update (Joseph form), the thesis EKF's hot path.
void BM_EkfScalarUpdate2(benchmark::State& state)
{
    Gaussian<2> g;
    g.x << 40.0, 150.0;
    g.P << 4.0, 1.0, 1.0, 25.0;
    const RowVec<2> H(0.01, -0.004);
    const Gaussian<2> start = g;
    for (auto _ : state) {
        g = start;  // keep P from collapsing over millions of iterations
        ScalarUpdate<2> u = updateScalar<2>(g, 8.1, 8.0, H, 1e-4);
        benchmark::DoNotOptimize(u);
        benchmark::DoNotOptimize(g);
    }
}
BENCHMARK(BM_EkfScalarUpdate2);

// UKF predict + scalar update with a trivial (mildly nonlinear) model; the
// measurement update reuses the time-update points augmented with Q.
template <int N> void BM_UkfPredictUpdate(benchmark::State& state)
{
    Gaussian<N> g;
    g.x.setConstant(1.0);
    g.P = Mat<N>::Identity() * 0.1;
    const Mat<N> Q = Mat<N>::Identity() * 1e-4;
    const auto f = [](const Vec<N>& x) -> Vec<N> { return 0.99 * x + 0.001 * x.cwiseAbs2(); };
    const auto h = [](const Vec<N>& x) { return x.sum() + 0.01 * x(0) * x(0); };
    const SigmaScheme scheme = SigmaScheme::scaled(0.5, 2.0, 0.0);
    const Gaussian<N> start = g;
    for (auto _ : state) {
        g = start;
        SigmaPoints<N> propagated;
        Health hp = unscentedPredict<N>(g, f, Q, scheme, &propagated);
        SigmaPoints<N, 4 * N + 1> pts;
        augmentWithProcessNoise<N>(propagated, Q, pts);
        ScalarUpdate<N> u = unscentedUpdateScalar(g, pts, 1.0 * N, h, 1e-2);
        benchmark::DoNotOptimize(hp);
        benchmark::DoNotOptimize(u);
        benchmark::DoNotOptimize(g);
    }
}
BENCHMARK_TEMPLATE(BM_UkfPredictUpdate, 4);
BENCHMARK_TEMPLATE(BM_UkfPredictUpdate, 6);

// One dogleg solve of a 2x2 system from a nearby guess (like the implicit time
// update started from the previous state), forward-difference Jacobian.
void BM_Dogleg2x2(benchmark::State& state)
{
    const auto f = [](const Eigen::Vector2d& x) {
        return Eigen::Vector2d(x(0) - 40.0 - 0.01 * (std::tanh(0.1 * (x(1) - 150.0)) + 0.002 * x(0) * x(0)),
                               x(1) - 150.0 - 0.5 * (x(0) - 40.0) + 0.001 * x(1) * x(0));
    };
    const Eigen::Vector2d guess(40.0, 150.0);
    for (auto _ : state) {
        auto r = sma::numerics::solveDogleg<2>(f, guess);
        benchmark::DoNotOptimize(r);
    }
}
BENCHMARK(BM_Dogleg2x2);

} // namespace
