// Process-noise sweep (4.3.3b / 4.4.3): grid, parallel runs, pick of the minimum.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <thread>

#include "calibration/q_sweep.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

namespace sma::cal {
namespace {

// Reports the measured displacement plus an offset that depends on q only, so the RMSE of a
// run is known exactly: |0.01 (log10 q + 4)^2| mm, smallest at q = 1e-4. Diverges for q > 0.1.
class FakeFilter final : public est::Estimator {
public:
    FakeFilter(double q, const std::vector<double>& meas) : q_(q), meas_(meas) {}
    std::string name() const override { return "fake"; }
    void reset() override { k_ = 0; }
    const est::Estimate& step(const est::Sample& s) override {
        e_.t_s = s.t_s;
        e_.delta_mm = meas_[k_++] + offset(q_);
        e_.diverged = q_ > 0.1;
        return e_;
    }
    static double offset(double q) { return 0.01 * (std::log10(q) + 4) * (std::log10(q) + 4); }

private:
    double q_;
    const std::vector<double>& meas_;
    std::size_t k_ = 0;
    est::Estimate e_;
};

est::EstimationInput fakeInput(std::vector<double>& meas) {
    est::EstimationInput in;
    for (int k = 0; k < 400; ++k) {
        in.t.push_back(0.01 * k);
        in.V.push_back(1.0);
        in.R.push_back(18.0);
        meas.push_back(std::sin(0.05 * k));
    }
    in.deltaMeas = &meas;
    return in;
}

TEST(CalibrationQSweep, DefaultGridIsOneE8ToOneWithThreePointsADecade) {
    const std::vector<double> g = logGrid(1e-8, 1.0, 3);
    ASSERT_EQ(g.size(), 25u);
    EXPECT_DOUBLE_EQ(g.front(), 1e-8);
    EXPECT_NEAR(g.back(), 1.0, 1e-12);
    EXPECT_NEAR(g[1] / g[0], std::pow(10.0, 1.0 / 3.0), 1e-12);
    EXPECT_THROW(logGrid(0.0, 1.0, 3), std::invalid_argument);
    EXPECT_THROW(logGrid(1.0, 0.1, 3), std::invalid_argument);
}

TEST(CalibrationQSweep, PicksTheSmallestRmseOnBothWorkersAndReportsEveryPoint) {
    std::vector<double> meas;
    const est::EstimationInput in = fakeInput(meas);
    std::mutex mu;
    std::set<std::thread::id> threads;
    EstimatorFactory factory = [&](double q) {
        {
            std::lock_guard<std::mutex> lock(mu);
            threads.insert(std::this_thread::get_id());
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));  // a run long enough to share out
        return std::make_unique<FakeFilter>(q, meas);
    };
    int reports = 0;
    double lastFraction = 0;
    bool forward = true;
    CalibrationControl control;
    control.onProgress = [&](const CalibrationProgress& p) {
        ++reports;
        forward = forward && p.fraction > lastFraction;
        lastFraction = p.fraction;
    };
    const QSweepResult r = sweepQ(in, factory, {}, control, "fake.csv");
    ASSERT_EQ(r.grid.size(), 25u);
    EXPECT_NEAR(r.best_q, 1e-4, 1e-16);
    EXPECT_NEAR(r.best_rmse_mm, 0.0, 1e-12);
    for (const auto& p : r.grid) {
        if (p.q > 0.1) {
            EXPECT_TRUE(p.diverged);
            continue;
        }
        EXPECT_NEAR(p.rmse_mm, FakeFilter::offset(p.q), 1e-9) << "q " << p.q;
        EXPECT_NEAR(p.rmse_thesis_mm, p.rmse_mm * std::sqrt(2.0 / 401.0), 1e-12) << "slip 14";
    }
    EXPECT_EQ(reports, 25);
    EXPECT_TRUE(forward);
    EXPECT_DOUBLE_EQ(lastFraction, 1.0);
    EXPECT_GE(threads.size(), 2u) << "the grid runs on two workers";
    EXPECT_FALSE(r.qInsensitive);
    const json::Value j = toJson(r);
    EXPECT_EQ(j.find("grid")->size(), 25u);
    EXPECT_TRUE(j.find("best_q")->isNumber());
    EXPECT_TRUE(j.find("best_rmse_mm")->isNumber());
}

TEST(CalibrationQSweep, ABestQAtTheGridsEdgeIsAWarningNamingTheOptionThatWidensIt) {
    std::vector<double> meas;
    const est::EstimationInput in = fakeInput(meas);
    EstimatorFactory factory = [&](double q) { return std::make_unique<FakeFilter>(q, meas); };
    QSweepOptions o;  // the optimum (1e-4) below the grid, above it, inside it
    o.qMin = 1e-3;
    o.qMax = 1e-1;
    QSweepResult r = sweepQ(in, factory, o, {}, "fake.csv");
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("lower edge"), std::string::npos) << r.warnings[0];
    EXPECT_NE(r.warnings[0].find("--q-min"), std::string::npos) << r.warnings[0];
    EXPECT_EQ(r.warnings[0].rfind("fake.csv: ", 0), 0u) << r.warnings[0];
    EXPECT_EQ(toJson(r).find("warnings")->size(), 1u);
    o.qMin = 1e-8;
    o.qMax = 1e-5;
    r = sweepQ(in, factory, o, {}, "fake.csv");
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("--q-max"), std::string::npos) << r.warnings[0];
    o.qMax = 1e-2;
    EXPECT_TRUE(sweepQ(in, factory, o, {}, "fake.csv").warnings.empty());
}

TEST(CalibrationQSweep, DivergedRunsAreNeverPicked) {
    std::vector<double> meas;
    const est::EstimationInput in = fakeInput(meas);
    QSweepOptions o;
    o.grid = {0.5, 1.0, 1e-2};  // the first two diverge although their RMSE is computed
    const QSweepResult r = sweepQ(in, [&](double q) { return std::make_unique<FakeFilter>(q, meas); }, o);
    EXPECT_EQ(r.best_q, 1e-2);
    o.grid = {0.5, 1.0};
    EXPECT_THROW(sweepQ(in, [&](double q) { return std::make_unique<FakeFilter>(q, meas); }, o),
                 std::invalid_argument);
}

TEST(CalibrationQSweep, CancelFlagStopsTheSweep) {
    std::vector<double> meas;
    const est::EstimationInput in = fakeInput(meas);
    std::atomic<bool> cancel{false};
    CalibrationControl control;
    control.cancel = &cancel;
    control.onProgress = [&](const CalibrationProgress&) { cancel = true; };
    EXPECT_THROW(sweepQ(in, [&](double q) { return std::make_unique<FakeFilter>(q, meas); }, {}, control),
                 CalibrationCancelled);
}

TEST(CalibrationQSweep, RecordingWithoutMeasuredDisplacementIsRejectedNamingTheFile) {
    std::vector<double> meas;
    est::EstimationInput in = fakeInput(meas);
    in.deltaMeas = nullptr;
    try {
        sweepQ(in, [&](double q) { return std::make_unique<FakeFilter>(q, meas); }, {}, {}, "run.csv");
        FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("run.csv"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("delta_meas_mm"), std::string::npos) << e.what();
    }
}

// A simulated thesis-full run whose plant has h x 0.9: the filter's model is off, so Q matters.
est::EstimationInput simulatedMismatch(std::vector<double>& meas, std::vector<double>& truth) {
    MaterialParams plant = loadParams("thesis-table-3.1");
    plant.convection.scale = 0.9;
    est::EstimationInput in;
    SimulatedExperimentOptions opt;
    opt.seed = 3;
    runSimulatedExperiment(SmaModel(plant, SystemKind::Spring), loadWaveform("thesis-full"), opt,
                           [&](const ExperimentRow& r) {
                               in.t.push_back(r.t_s);
                               in.V.push_back(r.V_sma_V);
                               in.R.push_back(r.R_meas_ohm);
                               meas.push_back(r.delta_meas_mm);
                               truth.push_back(r.delta_true_mm);
                           });
    in.deltaMeas = &meas;
    in.deltaTrue = &truth;
    return in;
}

TEST(CalibrationQSweep, FilterThatIgnoresQIsReportedAsQInsensitive) {
    std::vector<double> meas, truth;
    const est::EstimationInput in = simulatedMismatch(meas, truth);
    QSweepOptions o;
    o.grid = {1e-6, 1e-3, 1.0};
    const QSweepResult r =
        sweepQ(in, "openloop", loadParams("thesis-table-3.1"), SystemKind::Spring, {}, o, {}, "sim");
    EXPECT_EQ(r.filter, "openloop");
    EXPECT_TRUE(r.qInsensitive);
}

TEST(CalibrationQSweep, MinimumOfTheDefaultGridLiesWithinADecadeOfTheFineGridsBest) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    // The thesis EKF uses Q = q I (4.3.3); selfsense and openloop ignore settings.q.
    try {
        est::makeEstimator("ekf-explicit", nominal, SystemKind::Spring, {});
    } catch (const std::invalid_argument&) {
        GTEST_SKIP() << "makeEstimator does not offer 'ekf-explicit' yet (the thesis filters are being added): "
                        "no registered filter uses settings.q, so the sweep's minimum cannot be checked";
    }
    std::vector<double> meas, truth;
    const est::EstimationInput in = simulatedMismatch(meas, truth);
    const QSweepResult coarse = sweepQ(in, "ekf-explicit", nominal, SystemKind::Spring, {}, {}, {}, "sim");
    QSweepOptions fineGrid;
    fineGrid.perDecade = 8;
    const QSweepResult fine = sweepQ(in, "ekf-explicit", nominal, SystemKind::Spring, {}, fineGrid, {}, "sim");
    EXPECT_FALSE(coarse.qInsensitive);
    EXPECT_LE(std::abs(std::log10(coarse.best_q) - std::log10(fine.best_q)), 1.0)
        << "coarse best " << coarse.best_q << ", fine best " << fine.best_q;
    EXPECT_GE(coarse.best_rmse_mm, fine.best_rmse_mm - 1e-12);
    std::cout << "[ measured ] ekf-explicit: best q " << coarse.best_q << " (rmse " << coarse.best_rmse_mm
              << " mm) on 3/decade, " << fine.best_q << " (rmse " << fine.best_rmse_mm << " mm) on 8/decade, "
              << coarse.seconds + fine.seconds << " s\n";
}

} // namespace
} // namespace sma::cal
