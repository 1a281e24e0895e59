// The simplex search behind the heat fit (4.4.4).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <functional>

#include "calibration/nelder_mead.h"

namespace sma::cal {
namespace {

using Fn = std::function<double(const std::vector<double>&)>;

// Exact values whatever the cutoff.
BatchObjective serial(const Fn& f) {
    return [f](const std::vector<std::vector<double>>& xs, const std::vector<double>&, std::vector<double>& fs) {
        for (std::size_t i = 0; i < xs.size(); ++i) fs[i] = f(xs[i]);
    };
}

double rosenbrock(const std::vector<double>& x) {
    return 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2);
}
double rosenbrockCut(const std::vector<double>& x, double) { return rosenbrock(x); }

TEST(CalibrationNelderMead, FindsTheRosenbrockMinimum) {
    NelderMeadOptions o;
    o.xTol = 1e-8;
    o.fTol = 1e-12;
    o.initialStep = 0.5;
    const NelderMeadResult r = nelderMead(serial(rosenbrock), {-1.2, 1.0}, o);
    EXPECT_TRUE(r.converged) << r.stopReason;
    EXPECT_NEAR(r.x[0], 1.0, 1e-5);
    EXPECT_NEAR(r.x[1], 1.0, 1e-5);
    for (std::size_t i = 1; i < r.history.size(); ++i) EXPECT_LE(r.history[i], r.history[i - 1]);
    EXPECT_EQ(r.history.size(), static_cast<std::size_t>(r.iterations) + 1);
}

TEST(CalibrationNelderMead, MinimisesASixDimensionalQuadratic) {
    auto f = [](const std::vector<double>& x) {
        double s = 0;
        for (std::size_t i = 0; i < x.size(); ++i) s += (i + 1.0) * (x[i] - 0.1 * i) * (x[i] - 0.1 * i);
        return s;
    };
    NelderMeadOptions o;
    o.xTol = 1e-7;
    o.fTol = 1e-12;
    const NelderMeadResult r = nelderMead(serial(f), std::vector<double>(6, 1.0), o);
    for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(r.x[i], 0.1 * i, 1e-4);
}

TEST(CalibrationNelderMead, ParallelSpeculationDoesNotChangeThePath) {
    NelderMeadOptions serialOpt, parallelOpt;
    parallelOpt.parallelism = 2;
    std::vector<PointObjective> workers(2, PointObjective(rosenbrockCut));
    const NelderMeadResult a = nelderMead(serial(rosenbrock), {-1.2, 1.0}, serialOpt);
    const NelderMeadResult b = nelderMead(parallelBatch(workers), {-1.2, 1.0}, parallelOpt);
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.history, b.history);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_GT(b.evaluations, a.evaluations);
}

TEST(CalibrationNelderMead, StoppingAboveTheCutoffDoesNotChangeThePath) {
    // An objective that returns only "more than the cutoff" whenever it may.
    BatchObjective lazy = [](const std::vector<std::vector<double>>& xs, const std::vector<double>& cut,
                             std::vector<double>& fs) {
        for (std::size_t i = 0; i < xs.size(); ++i) {
            const double f = rosenbrock(xs[i]);
            fs[i] = f > cut[i] ? std::nextafter(cut[i], INFINITY) : f;
        }
    };
    NelderMeadOptions o;
    o.parallelism = 2;
    const NelderMeadResult a = nelderMead(serial(rosenbrock), {-1.2, 1.0}, o);
    const NelderMeadResult b = nelderMead(lazy, {-1.2, 1.0}, o);
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.history, b.history);
}

TEST(CalibrationNelderMead, NonFiniteValuesAreTreatedAsWorseThanAnything) {
    auto f = [](const std::vector<double>& x) { return x[0] < 0 ? NAN : (x[0] - 1) * (x[0] - 1); };
    NelderMeadOptions o;
    o.initialStep = 2.0;
    const NelderMeadResult r = nelderMead(serial(f), {0.5}, o);
    EXPECT_NEAR(r.x[0], 1.0, 1e-3);
}

TEST(CalibrationNelderMead, IterationLimitStopsTheSearchAndSaysSo) {
    NelderMeadOptions o;
    o.maxIterations = 5;
    o.restarts = 0;
    const NelderMeadResult r = nelderMead(serial(rosenbrock), {-1.2, 1.0}, o);
    EXPECT_EQ(r.iterations, 5);
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.stopReason, "max iterations");
}

TEST(CalibrationNelderMead, ExceptionsFromAnyWorkerPropagate) {
    std::atomic<int> calls{0};
    PointObjective throwing = [&](const std::vector<double>& x, double) -> double {
        if (++calls > 4) throw std::runtime_error("stop");
        return x[0] * x[0];
    };
    std::vector<PointObjective> workers(2, throwing);
    NelderMeadOptions o;
    o.parallelism = 2;
    EXPECT_THROW(nelderMead(parallelBatch(workers), {1.0, 1.0}, o), std::runtime_error);
}

} // namespace
} // namespace sma::cal
