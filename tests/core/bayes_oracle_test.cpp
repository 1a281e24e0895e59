// The exact Bayes oracle (analysis/bayes_oracle.h): on a wire off the filter's set it must
// learn the parameter the record shows, beat the open-loop model by far, report R_s and the
// stiffness as known, give consistent halves, and refuse settings it cannot work with.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "analysis/bayes_oracle.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform.h"

using namespace sma;

namespace {

// A 6 s heating pulse through the whole reverse transformation and back: short, so the
// oracle's ~1000 plant runs take about a second, but with transformations to learn from.
Waveform pulse() {
    return Waveform::pwl({{0.0, 0.0}, {0.1, 7.0}, {3.0, 7.0}, {3.1, 0.0}, {6.0, 0.0}}, 6.0);
}

analysis::OracleSettings small() {
    analysis::OracleSettings s;
    s.samplesPerStage = 256;
    s.stages = 2;
    s.finalSamples = 512;
    s.threads = 2;
    return s;
}

double openLoopRmse(const MaterialParams& plant, const MaterialParams& nominal, const Waveform& w) {
    SimulatedExperimentOptions o;
    o.noiseR_ohm = 0;
    o.noiseLaser_mm = 0;
    std::vector<double> a, b;
    runSimulatedExperiment(SmaModel(plant, SystemKind::Spring), w, o, [&](const ExperimentRow& r) { a.push_back(r.delta_true_mm); });
    runSimulatedExperiment(SmaModel(nominal, SystemKind::Spring), w, o, [&](const ExperimentRow& r) { b.push_back(r.delta_true_mm); });
    double se = 0;
    for (std::size_t k = 0; k < a.size(); ++k) se += (a[k] - b[k]) * (a[k] - b[k]);
    return std::sqrt(se / static_cast<double>(a.size()));
}

} // namespace

TEST(BayesOracle, LearnsTheHeatTransferOfAWireOffTheSetAndBeatsTheOpenLoop) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    MaterialParams plant = nominal;
    plant.convection.scale *= 0.9;
    const Waveform w = pulse();
    const analysis::OracleResult r = analysis::bayesOracle(plant, nominal, SystemKind::Spring, w, 3, {}, small());
    const double ol = openLoopRmse(plant, nominal, w);
    EXPECT_GT(ol, 0.05);  // the case is a real model error
    EXPECT_LT(r.rmse_mm, 0.2 * ol) << "open loop " << ol;
    EXPECT_NEAR(r.truth(analysis::kLnH), std::log(0.9), 1e-9);
    EXPECT_LT(r.posteriorSd(analysis::kLnH), nominal.uncertainty.h_rel_sd / 6);  // measured 1/3.5
    EXPECT_LT(std::abs(r.posteriorMean(analysis::kLnH) - std::log(0.9)), 3 * r.posteriorSd(analysis::kLnH) + 0.01);
    EXPECT_EQ(r.runs, 2u * 256u + 512u);
    EXPECT_EQ(r.t_s.size(), r.delta_mm.size());
    EXPECT_GT(r.minEss, 1.0);
    // The two halves of the final samples are independent estimates of the same integral.
    EXPECT_NEAR(r.rmseHalves_mm[0], r.rmseHalves_mm[1], 0.25 * r.rmse_mm + 1e-4);
}

TEST(BayesOracle, TakesTheSeriesResistanceAsKnown) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    MaterialParams plant = nominal;
    plant.R_series_ohm += 0.2;
    const analysis::OracleResult r = analysis::bayesOracle(plant, nominal, SystemKind::Spring, pulse(), 1, {}, small());
    EXPECT_NEAR(r.truth(analysis::kRs), 0.2, 1e-9);
    EXPECT_EQ(r.posteriorMean(analysis::kRs), r.truth(analysis::kRs));
    EXPECT_EQ(r.posteriorSd(analysis::kRs), 0.0);
    // Told the leads, the oracle does far better than the model that ignores them.
    const double ol = openLoopRmse(plant, nominal, pulse());
    EXPECT_LT(r.rmse_mm, 0.5 * ol) << "open loop " << ol;
}

// The smoothed estimate weighs every sample by the weights after the whole record: at the last
// sample it is the causal estimate itself (the same draws, the same weights), before it the
// record's end also informs the samples before (the heat transfer learned at the end of the
// cooling corrects the heating), and it costs the final pass again.
TEST(BayesOracle, SmoothedGivesEverySampleTheWholeRecord) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    MaterialParams plant = nominal;
    plant.convection.scale *= 0.9;
    analysis::OracleSettings set = small();
    const analysis::OracleResult causal = analysis::bayesOracle(plant, nominal, SystemKind::Spring, pulse(), 3, {}, set);
    EXPECT_TRUE(causal.smoothedDelta_mm.empty());
    set.smoothed = true;
    const analysis::OracleResult r = analysis::bayesOracle(plant, nominal, SystemKind::Spring, pulse(), 3, {}, set);
    ASSERT_EQ(r.smoothedDelta_mm.size(), r.delta_mm.size());
    EXPECT_EQ(r.runs, causal.runs + 512u);
    EXPECT_NEAR(r.rmse_mm, causal.rmse_mm, 1e-9);  // the causal figures are untouched
    EXPECT_NEAR(r.smoothedDelta_mm.back(), r.delta_mm.back(), 1e-9);
    EXPECT_NEAR(r.smoothedEss, r.ess.back(), 1e-6 * r.ess.back());
    double differ = 0;
    for (std::size_t k = 0; k < r.delta_mm.size(); ++k) differ = std::max(differ, std::abs(r.smoothedDelta_mm[k] - r.delta_mm[k]));
    EXPECT_GT(differ, 1e-4);  // earlier samples do get the later data
    EXPECT_LT(r.smoothedRmse_mm, 0.2 * openLoopRmse(plant, nominal, pulse()));
    EXPECT_NEAR(r.smoothedRmseHalves_mm[0], r.smoothedRmseHalves_mm[1], 0.5 * r.smoothedRmse_mm + 1e-4);
}

TEST(BayesOracle, RefusesSettingsItCannotWorkWith) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    analysis::RecordSettings noNoise;
    noNoise.noiseR_ohm = 0;
    EXPECT_THROW(analysis::bayesOracle(p, p, SystemKind::Spring, pulse(), 1, noNoise, small()), std::invalid_argument);
    analysis::OracleSettings few = small();
    few.finalSamples = 4;
    EXPECT_THROW(analysis::bayesOracle(p, p, SystemKind::Spring, pulse(), 1, {}, few), std::invalid_argument);
    EXPECT_THROW(analysis::bayesOracle(p, p, SystemKind::Spring, Waveform{}, 1, {}, small()), std::invalid_argument);
    MaterialParams known = p;
    known.uncertainty.h_rel_sd = 0;
    EXPECT_THROW(analysis::bayesOracle(p, known, SystemKind::Spring, pulse(), 1, {}, small()), std::invalid_argument);
}

namespace {
// The record simulate writes for (plant, pulse, seed), as bayesOracleOnRecord takes it.
analysis::OracleRecord recordOf(const MaterialParams& plant, std::uint64_t seed) {
    SimulatedExperimentOptions o;
    o.seed = seed;
    analysis::OracleRecord r;
    runSimulatedExperiment(SmaModel(plant, SystemKind::Spring), pulse(), o, [&](const ExperimentRow& x) {
        r.t_s.push_back(x.t_s);
        r.V.push_back(x.V_sma_V);
        r.R.push_back(x.R_meas_ohm);
        r.deltaTrue_mm.push_back(x.delta_true_mm);
    });
    return r;
}
} // namespace

TEST(BayesOracle, OnARecordedRunItIsTheOracleOfTheSameRecord) {
    // The pulse is linear between its samples, so its recorded volts drive the oracle's runs
    // exactly as the waveform does: the same record gives the same estimate.
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    MaterialParams plant = nominal;
    plant.convection.scale *= 0.9;
    const analysis::OracleResult a = analysis::bayesOracle(plant, nominal, SystemKind::Spring, pulse(), 3, {}, small());
    const analysis::OracleResult b =
        analysis::bayesOracleOnRecord(plant, nominal, SystemKind::Spring, recordOf(plant, 3), {}, small());
    EXPECT_NEAR(b.rmse_mm, a.rmse_mm, 1e-9 + 1e-6 * a.rmse_mm);
    EXPECT_NEAR(b.maxErr_mm, a.maxErr_mm, 1e-9 + 1e-6 * a.maxErr_mm);
}

TEST(BayesOracle, OnARecordTheSamplesWithoutRAndTheirOwnVarianceWeighAsTheyShould) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    MaterialParams plant = nominal;
    plant.convection.scale *= 0.9;
    analysis::OracleRecord r = recordOf(plant, 3);
    const analysis::OracleResult full = analysis::bayesOracleOnRecord(plant, nominal, SystemKind::Spring, r, {}, small());
    // No R at all, or an infinite variance everywhere: the record says nothing, the prior stays.
    analysis::OracleRecord blind = r;
    for (double& x : blind.R) x = NAN;
    const analysis::OracleResult none = analysis::bayesOracleOnRecord(plant, nominal, SystemKind::Spring, blind, {}, small());
    EXPECT_GT(none.rmse_mm, 3 * full.rmse_mm);
    EXPECT_NEAR(none.posteriorSd(analysis::kLnH), nominal.uncertainty.h_rel_sd, 0.3 * nominal.uncertainty.h_rel_sd);
    analysis::OracleRecord noisy = r;
    noisy.Rvar.assign(r.R.size(), 1e6);
    const analysis::OracleResult vague = analysis::bayesOracleOnRecord(plant, nominal, SystemKind::Spring, noisy, {}, small());
    EXPECT_NEAR(vague.posteriorSd(analysis::kLnH), none.posteriorSd(analysis::kLnH), 0.2 * none.posteriorSd(analysis::kLnH));
    // A record off the 100 Hz grid cannot be judged sample by sample.
    analysis::OracleRecord uneven = r;
    uneven.t_s[5] += 0.004;
    EXPECT_THROW(analysis::bayesOracleOnRecord(plant, nominal, SystemKind::Spring, uneven, {}, small()), std::invalid_argument);
    uneven.t_s.pop_back();
    EXPECT_THROW(analysis::bayesOracleOnRecord(plant, nominal, SystemKind::Spring, uneven, {}, small()), std::invalid_argument);
}

TEST(BayesOracle, ItsBandIsThePosteriorSpreadOfTheDisplacement) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    MaterialParams plant = nominal;
    plant.convection.scale *= 0.9;
    analysis::OracleSettings set = small();
    set.smoothed = true;
    const analysis::OracleResult r = analysis::bayesOracle(plant, nominal, SystemKind::Spring, pulse(), 3, {}, set);
    ASSERT_EQ(r.deltaSd_mm.size(), r.delta_mm.size());
    ASSERT_EQ(r.smoothedDeltaSd_mm.size(), r.delta_mm.size());
    // At rest before the pulse every draw has the same displacement: no spread.
    EXPECT_NEAR(r.deltaSd_mm.front(), 0.0, 1e-9);
    double sdMax = 0;
    std::size_t in1 = 0, in2 = 0;
    for (std::size_t k = 0; k < r.delta_mm.size(); ++k) {
        ASSERT_TRUE(std::isfinite(r.deltaSd_mm[k]) && r.deltaSd_mm[k] >= 0) << k;
        sdMax = std::max(sdMax, r.deltaSd_mm[k]);
        const double e = std::abs(r.delta_mm[k] - r.deltaTrue_mm[k]);
        in1 += e <= r.deltaSd_mm[k] ? 1 : 0;
        in2 += e <= 2 * r.deltaSd_mm[k] ? 1 : 0;
    }
    // Before the onset the draws disagree on when it comes: a spread of tens of µm at least.
    EXPECT_GT(sdMax, 0.01);
    const double n = static_cast<double>(r.delta_mm.size());
    EXPECT_DOUBLE_EQ(r.cover1sigma, static_cast<double>(in1) / n);
    EXPECT_DOUBLE_EQ(r.cover2sigma, static_cast<double>(in2) / n);
    EXPECT_LE(r.cover1sigma, r.cover2sigma);
    // Given the whole record the spread is smaller where the later samples tell (the last sample
    // is the same in both).
    EXPECT_NEAR(r.smoothedDeltaSd_mm.back(), r.deltaSd_mm.back(), 1e-9);
    double causalSum = 0, smoothSum = 0;
    for (std::size_t k = 0; k < r.delta_mm.size(); ++k) {
        causalSum += r.deltaSd_mm[k];
        smoothSum += r.smoothedDeltaSd_mm[k];
    }
    EXPECT_LT(smoothSum, causalSum);
}
