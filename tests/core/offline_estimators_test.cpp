// The offline estimators of issue 25: the RTS smoother of selfsense and the particle filter.
// Simulated thesis-full at 50 Hz with 0.05 ohm noise, the filters on the nominal set while the
// wire's h is x 0.9 (seed 3; the figures of docs/selfsense-estimator.md come from evaluate).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "estimators/estimator.h"
#include "estimators/manifold_smoother.h"
#include "estimators/manifold_ukf.h"
#include "estimators/offline_run.h"
#include "estimators/particle_filter.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

using namespace sma;

namespace {

struct Rec {
    est::EstimationInput in;
    std::vector<double> truth;
};

const Rec& h09Full() {
    static const Rec r = [] {
        Rec out;
        MaterialParams plant = loadParams("thesis-table-3.1");
        plant.convection.scale = 0.9;
        SimulatedExperimentOptions o;
        o.seed = 3;
        o.dt_s = 0.02;
        runSimulatedExperiment(SmaModel(plant, SystemKind::Spring), loadWaveform("thesis-full"), o,
                               [&](const ExperimentRow& x) {
                                   out.in.t.push_back(x.t_s);
                                   out.in.V.push_back(x.V_sma_V);
                                   out.in.R.push_back(x.R_meas_ohm);
                                   out.truth.push_back(x.delta_true_mm);
                               });
        return out;
    }();
    return r;
}

est::RunMetrics score(const std::string& filter) {
    Rec r = h09Full();
    r.in.deltaTrue = &r.truth;
    auto e = est::makeEstimator(filter, loadParams("thesis-table-3.1"), SystemKind::Spring);
    return est::runEstimator(*e, r.in);
}

} // namespace

// Recording a ManifoldUkf's steps for the smoother must not change what it estimates.
TEST(ManifoldStepRecord, RecordingLeavesTheFilterAsItWas) {
    const Rec& r = h09Full();
    const SmaModel model(loadParams("thesis-table-3.1"), SystemKind::Spring);
    est::ManifoldUkf plain(model, est::EstimatorSettings{}), recorded(model, est::EstimatorSettings{});
    std::vector<est::ManifoldStepRecord> steps;
    recorded.setRecorder(&steps);
    for (std::size_t k = 0; k < r.in.t.size(); ++k) {
        const est::Sample s{r.in.t[k], r.in.V[k], r.in.R[k]};
        const double a = plain.step(s).delta_mm, b = recorded.step(s).delta_mm;
        ASSERT_EQ(a, b) << "at t = " << s.t_s;
    }
    ASSERT_EQ(steps.size(), r.in.t.size());
    EXPECT_FALSE(steps.front().linked);
    EXPECT_TRUE(steps.back().linked && steps.back().propagated);
}

// The backward pass handed the record in blocks, last first (as the smoother does, re-running
// each block from a checkpoint), gives what it gives over the whole record at once.
TEST(ManifoldBackwardPass, BlocksGiveTheWholeRecordsResult) {
    const Rec& r = h09Full();
    const SmaModel model(loadParams("thesis-table-3.1"), SystemKind::Spring);
    est::ManifoldUkf f(model, est::EstimatorSettings{});
    std::vector<est::ManifoldStepRecord> steps;
    f.setRecorder(&steps);
    for (std::size_t k = 0; k < r.in.t.size(); ++k) f.step(est::Sample{r.in.t[k], r.in.V[k], r.in.R[k]});
    const std::vector<est::SmoothedStep> whole = est::smoothManifoldSteps(steps);
    est::ManifoldBackwardPass pass;
    std::vector<est::SmoothedStep> part;
    constexpr std::size_t kBlock = 700;  // not a divisor of the record's length
    for (std::size_t j = (steps.size() + kBlock - 1) / kBlock; j-- > 0;) {
        const std::size_t a = j * kBlock, b = std::min(steps.size(), a + kBlock);
        pass.smoothBlock(std::vector<est::ManifoldStepRecord>(steps.begin() + long(a), steps.begin() + long(b)), part);
        ASSERT_EQ(part.size(), b - a);
        for (std::size_t i = a; i < b; ++i) {
            ASSERT_EQ(part[i - a].delta_mm, whole[i].delta_mm) << "step " << i;
            ASSERT_EQ(part[i - a].varDelta, whole[i].varDelta) << "step " << i;
        }
    }
    double moved = 0;  // the backward pass did something: the smoothed output is not the filtered one
    for (std::size_t i = 0; i < steps.size(); ++i) moved = std::max(moved, std::abs(whole[i].delta_mm - steps[i].delta_mm));
    EXPECT_GT(moved, 1e-4);
}

// prepare() on two threads gives what it gives on one (the hypotheses are independent until
// the mixture weighs them, and each runs on one thread at a time).
TEST(SmootherEstimator, TwoThreadsGiveTheSameEstimates) {
    Rec r = h09Full();
    r.in.deltaTrue = &r.truth;
    const MaterialParams p = loadParams("thesis-table-3.1");
    auto one = est::makeEstimator("smoother", p, SystemKind::Spring);
    auto two = est::makeEstimator("smoother", p, SystemKind::Spring);
    one->setWorkerThreads(1);
    two->setWorkerThreads(2);
    std::vector<double> d1, s1;
    est::runEstimator(*one, r.in, [&](std::size_t, const est::Estimate& e) {
        d1.push_back(e.delta_mm);
        s1.push_back(e.delta_sd_mm);
    });
    std::size_t n = 0;
    est::runEstimator(*two, r.in, [&](std::size_t k, const est::Estimate& e) {
        ASSERT_EQ(e.delta_mm, d1[k]) << "sample " << k;
        ASSERT_EQ(e.delta_sd_mm, s1[k]) << "sample " << k;
        ++n;
    });
    EXPECT_EQ(n, r.in.t.size());
}

// The whole record beats the causal filter on a mismatched wire (measured at 100 Hz over the
// evaluate matrix: 1.6-2.3x; here 1.3x is the bar), and its band still holds the truth.
TEST(SmootherEstimator, BeatsSelfsenseOnAMismatchedWire) {
    const est::RunMetrics self = score("selfsense"), smooth = score("smoother");
    EXPECT_FALSE(smooth.diverged);
    EXPECT_LT(smooth.rmse_true_mm, self.rmse_true_mm / 1.3) << "selfsense " << self.rmse_true_mm;
    EXPECT_GT(smooth.cover2sigma_true, 0.8);
    EXPECT_LT(smooth.cover1sigma_true, 0.995);  // not the selfsense floors: a band that says something
}

// Fed samples it was not prepared for (a live stream), the smoother is selfsense.
TEST(SmootherEstimator, UnpreparedIsSelfsense) {
    const Rec& r = h09Full();
    const MaterialParams p = loadParams("thesis-table-3.1");
    auto sm = est::makeEstimator("smoother", p, SystemKind::Spring);
    auto ss = est::makeEstimator("selfsense", p, SystemKind::Spring);
    for (std::size_t k = 0; k < 200; ++k) {
        const est::Sample s{r.in.t[k], r.in.V[k], r.in.R[k]};
        ASSERT_EQ(sm->step(s).delta_mm, ss->step(s).delta_mm);
    }
}

// The particle filter (fewer particles than the default, to keep the test short) is
// deterministic and learns the wire: far better than the open loop on h x 0.9.
TEST(ParticleFilter, DeterministicAndBetterThanTheOpenLoop) {
    Rec r = h09Full();
    r.in.deltaTrue = &r.truth;
    const SmaModel model(loadParams("thesis-table-3.1"), SystemKind::Spring);
    est::ParticleFilterOptions o;
    o.particles = 256;
    est::ParticleFilter a(model, est::EstimatorSettings{}, o), b(model, est::EstimatorSettings{}, o);
    const est::RunMetrics ma = est::runEstimator(a, r.in), mb = est::runEstimator(b, r.in);
    EXPECT_EQ(ma.rmse_true_mm, mb.rmse_true_mm);
    const est::RunMetrics open = score("openloop");
    EXPECT_LT(ma.rmse_true_mm, open.rmse_true_mm / 3.0) << "open loop " << open.rmse_true_mm;
    EXPECT_THROW(est::ParticleFilter(model, est::EstimatorSettings{}, est::ParticleFilterOptions{1}), std::invalid_argument);
}

// Resample-move (docs/decisions.md, entry 62): with the Metropolis-Hastings move the final cloud is
// a sample of the posterior - the learned h within 3 sd of the wire's 0.9, with the spread one
// record leaves (the exact posterior's ~1 %, bayes-oracle) - while resampling alone copies a few
// prior draws until the spread is gone and the truth is many "sd" away; the re-runs stay within
// the budget, and the filter beats its copy-only form.
TEST(ParticleFilter, MoveKeepsTheCloudSpreadOverThePosterior) {
    Rec r = h09Full();
    r.in.deltaTrue = &r.truth;
    const SmaModel model(loadParams("thesis-table-3.1"), SystemKind::Spring);
    est::ParticleFilterOptions o;
    o.particles = 128;
    est::ParticleFilter moved(model, est::EstimatorSettings{}, o);
    o.moveSteps = 0;
    est::ParticleFilter copied(model, est::EstimatorSettings{}, o);
    est::Estimate endMoved, endCopied;
    const est::RunMetrics mm = est::runEstimator(moved, r.in, [&](std::size_t, const est::Estimate& e) { endMoved = e; });
    const est::RunMetrics mc = est::runEstimator(copied, r.in, [&](std::size_t, const est::Estimate& e) { endCopied = e; });
    const double samples = double(r.in.t.size());
    EXPECT_GE(moved.moves(), 4);
    EXPECT_GT(moved.acceptance(), 0.1);
    EXPECT_LT(moved.acceptance(), 0.8);
    EXPECT_LE(moved.rerunSamples(), est::ParticleFilterOptions{}.moveBudget * samples);
    EXPECT_EQ(copied.moves(), 0);
    const double hM = endMoved.params[0], sdM = endMoved.paramsSd[0];
    EXPECT_LT(std::abs(hM - 0.9), 3.0 * sdM) << "h " << hM << " +- " << sdM;
    EXPECT_GT(sdM, 0.003);
    EXPECT_LT(sdM, 0.03);
    const double hC = endCopied.params[0], sdC = endCopied.paramsSd[0];
    EXPECT_LT(sdC, sdM / 3.0) << "h " << hC << " +- " << sdC;
    EXPECT_LT(mm.rmse_true_mm, mc.rmse_true_mm) << "copy-only " << mc.rmse_true_mm;
}

// A component the set states as known (sd 0) stays at the set's value through the moves, and
// the filter stays finite.
TEST(ParticleFilter, AParameterStatedAsKnownIsNotMoved) {
    Rec r = h09Full();
    r.in.deltaTrue = &r.truth;
    MaterialParams set = loadParams("thesis-table-3.1");
    set.uncertainty.stiffness_rel_sd = 0.0;
    const SmaModel model(set, SystemKind::Spring);
    est::ParticleFilterOptions o;
    o.particles = 64;
    est::ParticleFilter pf(model, est::EstimatorSettings{}, o);
    est::Estimate end;
    const est::RunMetrics m = est::runEstimator(pf, r.in, [&](std::size_t, const est::Estimate& e) { end = e; });
    EXPECT_GE(pf.moves(), 4);
    EXPECT_TRUE(std::isfinite(m.rmse_true_mm));
    EXPECT_EQ(end.params[4], 1.0);
    EXPECT_EQ(end.paramsSd[4], 0.0);
    EXPECT_GT(end.paramsSd[0], 0.0);  // h still moved
}

