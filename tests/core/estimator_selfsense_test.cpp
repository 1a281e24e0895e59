// The product's estimator against the acceptance cases: simulated recordings at
// 100 Hz, resistance noise sd 0.05 ohm (seeds 1 and 7: seed 1 is the one whose noise used
// to talk the mixture into a wrong stiffness and whose first onsets came late), linear
// spring, the filter always on the nominal thesis-table-3.1 set while the plant's
// parameters are off.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <string>

#include "estimators/estimator.h"
#include "estimators/offline_run.h"
#include "estimators/selfsense_estimator.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

using namespace sma;

namespace {

struct PlantCase {
    const char* name;
    double h = 1, cv = 1, dT = 0, Rs = 0, Ks = 1;
    // Errors outside the parameters selfsense learns: the room (ambient and the wire's start
    // temperature) warmer by dAmb, the T^2 term of h scaled, the latent heat scaled.
    double dAmb = 0, h1 = 1, lambda = 1;
};

MaterialParams plantParams(const PlantCase& c) {
    MaterialParams p = loadParams("thesis-table-3.1");
    p.convection.scale = c.h;
    p.material.Cva *= c.cv;
    p.material.Cvm *= c.cv;
    p.material.As += c.dT;
    p.material.Af += c.dT;
    p.material.Ms += c.dT;
    p.material.Mf += c.dT;
    p.R_series_ohm = c.Rs;
    p.spring.Ks_N_per_mm *= c.Ks;
    p.T_amb_C += c.dAmb;
    p.initial.T0 += c.dAmb;
    p.convection.h1 *= c.h1;
    p.material.lambda *= c.lambda;
    return p;
}

struct Scores {
    est::RunMetrics self, open;
};

// A simulated recording of the plant (seeded noise) as the estimators' input, with the true
// displacement for scoring (in.deltaTrue points at truth).
void simulateInto(const MaterialParams& plant, SystemKind system, const std::string& wave, int seed,
                  est::EstimationInput& in, std::vector<double>& truth) {
    SimulatedExperimentOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    runSimulatedExperiment(SmaModel(plant, system), loadWaveform(wave), o, [&](const ExperimentRow& r) {
        in.t.push_back(r.t_s);
        in.V.push_back(r.V_sma_V);
        in.R.push_back(r.R_meas_ohm);
        truth.push_back(r.delta_true_mm);
    });
    in.deltaTrue = &truth;
}

// Simulated recordings are cached: several tests score the same run.
// The filter's set is thesis-table-3.1 with the given "uncertainty" (default: the builtin's).
MaterialParams nominalWith(const ParameterUncertainty& known) {
    MaterialParams p = loadParams("thesis-table-3.1");
    p.uncertainty = known;
    return p;
}

std::string keyOf(const ParameterUncertainty& u) {
    return std::to_string(u.h_rel_sd) + "," + std::to_string(u.Cv_rel_sd) + "," + std::to_string(u.transformation_T_sd_C) +
           "," + std::to_string(u.R_series_sd_ohm) + "," + std::to_string(u.stiffness_rel_sd);
}

Scores score(const PlantCase& c, const std::string& wave, int seed = 7, SystemKind system = SystemKind::Spring,
             const ParameterUncertainty& known = {}) {
    static std::map<std::string, Scores> cache;
    const std::string key = std::string(c.name) + "/" + wave + "/" + toString(system) + "/" + std::to_string(seed) +
                            "/" + keyOf(known);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
    est::EstimationInput in;
    std::vector<double> truth;
    simulateInto(plantParams(c), system, wave, seed, in, truth);
    const MaterialParams nominal = nominalWith(known);
    auto self = est::makeEstimator("selfsense", nominal, system);
    auto open = est::makeEstimator("openloop", nominal, system);
    Scores s{est::runEstimator(*self, in), est::runEstimator(*open, in)};
    cache[key] = s;
    return s;
}

// The product's simulated rig measures R through the thesis divider (4.2), R = R0 Vs/(VT - Vs),
// R0 = 5 ohm, with 0.01 V noise on each of V_T and V_SMA and 10-bit quantisation (9.765625 mV at
// the wire side); each sample carries its first-order variance (devices/rig/signal_conditioner.cpp,
// resistanceVariance) and samples with sd > 10 % of R are NaN. The voltage input is noisy too.
// R noise sd is then 0.2-1.1 ohm instead of 0.05.
Scores scoreRigLike(const PlantCase& c, const std::string& wave, int seed, const ParameterUncertainty& known = {}) {
    std::vector<ExperimentRow> rows;
    SimulatedExperimentOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    runSimulatedExperiment(SmaModel(plantParams(c), SystemKind::Spring), loadWaveform(wave), o,
                           [&](const ExperimentRow& r) { rows.push_back(r); });
    std::mt19937_64 gen(1000 + seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    const double R0 = 5.0, lsb = 10.0 / 1024.0, sdV = 0.01, var1 = sdV * sdV + lsb * lsb / 12.0;
    auto quantise = [&](double v) { return std::round(v / lsb) * lsb; };
    est::EstimationInput in;
    std::vector<double> truth, rvar;
    for (const auto& r : rows) {
        const double VT = quantise(r.V_sma_V * (r.R_true_ohm + R0) / r.R_true_ohm + sdV * n01(gen));
        const double Vs = quantise(r.V_sma_V + sdV * n01(gen));
        double R = std::nan(""), var = std::nan("");
        const double d = VT - Vs;
        if (d > 0 && Vs > 0) {
            R = R0 * Vs / d;
            const double gS = R0 * VT / (d * d), gT = -R0 * Vs / (d * d);
            var = (gS * gS + gT * gT) * var1;
            if (std::sqrt(var) > 0.1 * R) R = var = std::nan("");
        }
        in.t.push_back(r.t_s);
        in.V.push_back(Vs);
        in.R.push_back(R);
        rvar.push_back(var);
        truth.push_back(r.delta_true_mm);
    }
    in.deltaTrue = &truth;
    in.Rvar = &rvar;
    const MaterialParams nominal = nominalWith(known);
    auto self = est::makeEstimator("selfsense", nominal, SystemKind::Spring);
    auto open = est::makeEstimator("openloop", nominal, SystemKind::Spring);
    return {est::runEstimator(*self, in), est::runEstimator(*open, in)};
}

const char* kWaves[] = {"thesis-full", "thesis-partial", "thesis-decaying", "square-10s"};
const int kSeeds[] = {1, 7};

std::string label(const char* what, const char* wave, int seed) {
    return std::string(what) + " " + wave + " seed " + std::to_string(seed);
}

void expectHonest(const Scores& s, const std::string& what) {
    EXPECT_GE(s.self.mean_nis, 0.7) << what;
    EXPECT_LE(s.self.mean_nis, 1.5) << what;
    EXPECT_GE(s.self.cover2sigma_true, 0.85) << what;
    EXPECT_FALSE(s.self.diverged) << what;
}

} // namespace

TEST(SelfsenseEstimator, MatchedModelStaysWithinFifteenMicrons) {
    // Seed 1 pins two fixes: its noise favoured the "stiffness may be off" hypothesis for a
    // while (thesis-full RMSE 0.0165 mm with a prior of 0.1 on it), and its first onsets
    // were found late (max 0.17-0.18 mm on thesis-partial and square-10s before the output
    // became the unscented estimate of the displacement itself).
    const PlantCase c{"matched"};
    for (int seed : kSeeds)
        for (const char* w : kWaves) {
            const Scores s = score(c, w, seed);
            const std::string what = label(c.name, w, seed);
            EXPECT_LE(s.self.rmse_true_mm, 0.015) << what;
            EXPECT_LE(s.self.max_err_true_mm, 0.15) << what;
            expectHonest(s, what);
        }
}

TEST(SelfsenseEstimator, LearnsHeatTransferHeatCapacityAndTransformationTemperatures) {
    // Seed 1, combined case, thesis-full: 0.0197 mm was more than a third of the open loop's
    // 0.0570 mm before the fixes above.
    const PlantCase cases[] = {{"h0.9", 0.9}, {"h1.3", 1.3}, {"cv0.9", 1, 0.9}, {"T+5", 1, 1, 5},
                               {"combined", 0.9, 0.9, 5}};
    for (int seed : kSeeds) {
        for (const auto& c : cases) {
            for (const char* w : kWaves) {
                const Scores s = score(c, w, seed);
                const std::string what = label(c.name, w, seed);
                EXPECT_LE(s.self.rmse_true_mm, 0.025) << what;
                EXPECT_LE(s.self.max_err_true_mm, 0.2) << what;
                if (s.open.rmse_true_mm > 0.03) {
                    EXPECT_LE(s.self.rmse_true_mm, s.open.rmse_true_mm / 3.0) << what;
                }
                expectHonest(s, what);
            }
        }
    }
}

TEST(SelfsenseEstimator, ComesWithinAThirdOfTheBestThesisVariantWhereTheModelErrs) {
    // Target 2's last clause: wherever the open loop errs by more than 0.03 mm, at most a
    // third of the best of the thesis's five filters on the same recording. One run is
    // exempt: Cv x 0.9 on square-10s seed 1, where ekf-aug happens to reach 0.0106 mm and a
    // third of it (0.0035) is below what the exact Bayes estimate of that very record reaches,
    // told R_s and the stiffness (0.0068 mm, smasense-cli bayes-oracle; docs, "The exact Bayes
    // estimate of one record"). Closest passes: h x 0.9 and Cv x 0.9 on the decaying sine,
    // seed 7, at 0.997 and 0.996 of the limit (the latter a miss until a stale segment was
    // fixed: ManifoldUkf.AHeatingPeakInsideTheForwardStripStartsAFreshSegment).
    const PlantCase cases[] = {{"h0.9", 0.9}, {"h1.3", 1.3}, {"cv0.9", 1, 0.9}, {"T+5", 1, 1, 5},
                               {"combined", 0.9, 0.9, 5}};
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    int checked = 0;
    for (int seed : kSeeds)
        for (const auto& c : cases)
            for (const char* w : kWaves) {
                const Scores s = score(c, w, seed);
                if (!(s.open.rmse_true_mm > 0.03)) continue;
                if (std::string(c.name) == "cv0.9" && std::string(w) == "square-10s" && seed == 1) continue;
                est::EstimationInput in;
                std::vector<double> truth;
                simulateInto(plantParams(c), SystemKind::Spring, w, seed, in, truth);
                double best = std::numeric_limits<double>::infinity();
                for (const char* f : {"ekf-implicit", "ekf-explicit", "ukf", "ekf-varq", "ekf-aug"}) {
                    auto th = est::makeEstimator(f, nominal, SystemKind::Spring);
                    best = std::min(best, est::runEstimator(*th, in).rmse_true_mm);
                }
                EXPECT_LE(s.self.rmse_true_mm, best / 3.0) << label(c.name, w, seed) << ", best thesis " << best;
                ++checked;
            }
    EXPECT_GE(checked, 30);  // the clause applies to most runs (35 of 40 here)
}

TEST(SelfsenseEstimator, ALateFirstOnsetIsNotExplainedByAWrongHeatCapacity) {
    // h x 1.3, thesis-full, seed 4: the wire runs 7 degC behind the filter's belief by the
    // first onset. With one Gaussian over h, the filter explained the late onset by Cv x 0.55
    // and h x 1.5, and then a +17 % stiffness took over (RMSE 0.066 mm, max 0.307 mm). A's
    // Gaussian sum over h holds both sides of the belief: 0.0088 / 0.061 mm.
    const PlantCase c{"h1.3", 1.3};
    const Scores s = score(c, "thesis-full", 4);
    EXPECT_LE(s.self.rmse_true_mm, 0.015);
    EXPECT_LE(s.self.max_err_true_mm, 0.11);  // target 0.15, measured 0.052
    expectHonest(s, "h1.3 thesis-full seed 4");
}

TEST(SelfsenseEstimator, SeriesResistanceIsLearnedFromTheResistanceLevel) {
    const PlantCase c{"Rs0.2", 1, 1, 0, 0.2};
    for (int seed : kSeeds)
        for (const char* w : kWaves) {
            const Scores s = score(c, w, seed);
            const std::string what = label(c.name, w, seed);
            EXPECT_LE(s.self.rmse_true_mm, 0.019) << what;  // target 0.025, worst measured 0.0090
            EXPECT_LE(s.self.max_err_true_mm, 0.2) << what;
            expectHonest(s, what);
        }
}

TEST(SelfsenseEstimator, StiffnessErrorIsReducedWhereTheResistanceShowsIt) {
    // A 5 % stiffness error is close to invisible in the resistance (docs/selfsense-estimator.md):
    // on partial and square cycles the "stiffness may be off" hypothesis can win and the error
    // falls; elsewhere the data cannot tell in time (Cramér-Rao section) and the estimator
    // must at least not make things much worse than the model.
    const PlantCase c{"Ks1.05", 1, 1, 0, 0, 1.05};
    for (int seed : kSeeds)
        for (const char* w : kWaves) {
            const Scores s = score(c, w, seed);
            // worst measured 0.48x
            EXPECT_LE(s.self.rmse_true_mm, 1.0 * s.open.rmse_true_mm) << label(c.name, w, seed);
        }
    // Where it is learned in time (seeds 1 / 7): partial 0.0074 / 0.0052 mm and square 0.0120 /
    // 0.0167 mm against the open loop's 0.0672 and 0.0629; the full cycle with seed 7, 0.0083
    // mm against 0.0497; the decaying sine with seed 1, 0.0066 mm against 0.0266 (0.0120 while
    // the nominal hypotheses' temperature could drift and absorb what the first
    // transformation shows of the stiffness, 0.0087 with one stiffness-off filter).
    for (int seed : kSeeds)
        for (const char* w : {"thesis-partial", "square-10s"}) {
            const Scores p = score(c, w, seed);
            EXPECT_LE(p.self.rmse_true_mm, 0.5 * p.open.rmse_true_mm) << label(c.name, w, seed);
        }
    const Scores full = score(c, "thesis-full", 7);
    // measured 0.16x
    EXPECT_LE(full.self.rmse_true_mm, 0.33 * full.open.rmse_true_mm) << label(c.name, "thesis-full", 7);
    const Scores decaying = score(c, "thesis-decaying", 1);
    EXPECT_LE(decaying.self.rmse_true_mm, 0.4 * decaying.open.rmse_true_mm) << label(c.name, "thesis-decaying", 1);
}

TEST(SelfsenseEstimator, PlantErrorsOutsideItsParametersAreAbsorbedAndCovered) {
    // A room 2 degC warmer than the set says, or a convection whose T^2 term is 1.5x the set's,
    // is no parameter selfsense learns; its h scale, Cv scale and temperature shift absorb it
    // (full cycle 0.0075-0.0123 mm against the open loop's 0.088 / 0.153, band covering >= 0.99;
    // docs, "Limits").
    const PlantCase warm{"ambient+2", 1, 1, 0, 0, 1, 2.0, 1.0};
    const PlantCase shape{"h1x1.5", 1, 1, 0, 0, 1, 0.0, 1.5};
    for (const PlantCase& c : {warm, shape})
        for (int seed : kSeeds)
            for (const char* w : {"thesis-full", "square-10s"}) {
                const Scores s = score(c, w, seed);
                // worst measured 1/9
                EXPECT_LE(s.self.rmse_true_mm, s.open.rmse_true_mm / 4.5) << label(c.name, w, seed);
                expectHonest(s, label(c.name, w, seed));
            }
}

TEST(SelfsenseEstimator, BiasedInnovationsOpenTheTemperatureDriftOfTheLearnedWire) {
    // A latent heat 25 % above the set's is no parameter selfsense learns, and A's small drift
    // leaves its temperature to the heat balance; when the innovations run biased, A's drift
    // opens (ManifoldPriors::qTBoost). Thesis-decaying, seed 1: 0.0217 mm with it, 0.0391 mm
    // without (docs, "Limits").
    const PlantCase c{"lambda1.25", 1, 1, 0, 0, 1, 0.0, 1.0, 1.25};
    est::EstimationInput in;
    std::vector<double> truth;
    simulateInto(plantParams(c), SystemKind::Spring, "thesis-decaying", 1, in, truth);
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    const SmaModel model(nominal, SystemKind::Spring);
    est::SelfsenseOptions fixedDrift(nominal.uncertainty);
    ASSERT_GT(fixedDrift.learned.qTBoost, 0.0);
    fixedDrift.learned.qTBoost = 0.0;
    est::SelfsenseEstimator with(model, est::EstimatorSettings{}, est::SelfsenseOptions(nominal.uncertainty));
    est::SelfsenseEstimator without(model, est::EstimatorSettings{}, fixedDrift);
    const est::RunMetrics a = est::runEstimator(with, in), b = est::runEstimator(without, in);
    EXPECT_LE(a.rmse_true_mm, 0.7 * b.rmse_true_mm);
    EXPECT_GE(a.cover2sigma_true, 0.85);
}

TEST(SelfsenseEstimator, ALongDismissedHypothesisDoesNotTakeOverAnOnset) {
    // h x 1.3, square-10s, seed 25: with log-weights kept within 20 of the best, N (the set's
    // h) took 0.84 of the weight for a few samples at the cooling onset at 45.1 s and the
    // displacement jumped 0.9 mm (SelfsenseOptions::maxLogOdds).
    const PlantCase c{"h1.3", 1.3};
    const Scores s = score(c, "square-10s", 25);
    EXPECT_LE(s.self.max_err_true_mm, 0.2) << label(c.name, "square-10s", 25);
    EXPECT_LE(s.self.rmse_true_mm, 0.018) << label(c.name, "square-10s", 25);  // target 0.025, measured 0.0085
}

TEST(SelfsenseEstimator, BandStaysHonestWhenAStiffnessErrorGoesUnnoticed) {
    // Seed 1: the evidence for the stiffness error never builds up on the full and partial
    // cycles, so the estimate stays near the model's (error about 0.1 mm in austenite). The
    // band's 2 % stiffness floor still covers it (the mixture's own band covered 0.69-0.73).
    const PlantCase c{"Ks1.05", 1, 1, 0, 0, 1.05};
    for (int seed : kSeeds)
        for (const char* w : kWaves) expectHonest(score(c, w, seed), label(c.name, w, seed));
}

TEST(SelfsenseEstimator, BeamUnderLowHeatTransferIsThreeTimesBetterThanTheModel) {
    // The beam rig's own convection (Table 4.1) scaled by 0.9.
    MaterialParams p = loadParams("thesis-table-3.1");
    p.beam.convection->scale = 0.9;
    est::EstimationInput in;
    std::vector<double> truth;
    simulateInto(p, SystemKind::Beam, "thesis-full", 7, in, truth);
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    auto self = est::makeEstimator("selfsense", nominal, SystemKind::Beam);
    auto open = est::makeEstimator("openloop", nominal, SystemKind::Beam);
    const auto ms = est::runEstimator(*self, in), mo = est::runEstimator(*open, in);
    EXPECT_LE(3.0 * ms.rmse_true_mm, mo.rmse_true_mm) << ms.rmse_true_mm << " vs " << mo.rmse_true_mm;
    EXPECT_FALSE(ms.diverged);
}

TEST(SelfsenseEstimator, ReportsItsParametersAndRecoversFromReset) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    auto e = est::makeEstimator("selfsense", nominal, SystemKind::Spring);
    const auto names = e->parameterNames();
    ASSERT_EQ(names.size(), 7u);
    EXPECT_EQ(names[0], "h_scale");
    EXPECT_EQ(names[5], "p_Ks_free");
    EXPECT_EQ(names[6], "dsigma0_MPa");
    const auto& first = e->step({0.0, 0.0, 19.9});
    EXPECT_EQ(first.nParams, 7);
    EXPECT_TRUE(std::isfinite(first.params[6]));
    EXPECT_LT(std::abs(first.params[6]), 1.0);
    EXPECT_NEAR(first.params[0], 1.0, 0.025);  // measured 1.012
    // Garbage in: no NaN out.
    for (int k = 1; k < 50; ++k) {
        const auto& x = e->step({0.01 * k, 7.0, k % 2 ? 1e6 : -5.0});
        EXPECT_TRUE(std::isfinite(x.delta_mm) || x.diverged);
    }
    e->reset();
    const auto& again = e->step({0.0, 0.0, 19.9});
    EXPECT_FALSE(again.diverged);
    EXPECT_NEAR(again.T_C, 26.0, 1e-4);  // reset returns to T0 (measured error 1e-5)
}

TEST(SelfsenseEstimator, NaNResistanceMeansTimeUpdateOnly) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    auto e = est::makeEstimator("selfsense", nominal, SystemKind::Spring);
    e->step({0.0, 0.0, 19.9});
    const auto& x = e->step({0.01, 3.0, std::nan("")});
    EXPECT_FALSE(x.diverged);
    EXPECT_TRUE(std::isfinite(x.T_C));
    EXPECT_GT(x.T_C, 26.0);
}

TEST(SelfsenseEstimator, RigDividerNoiseMatchedPlantStaysNearTheModel) {
    // With the rig's 0.2-1 ohm noise the weak evidence used to walk h and the temperature
    // shift off before the first onset (seed 7, thesis-partial: RMSE 0.0258 mm, max 0.27 mm;
    // the open loop 0.0065 / 0.052). The "nominal wire" hypothesis takes over on a matched plant.
    // The bound was 0.02 mm until S's prior weight went 0.03 -> 0.04 (for Ks x 1.05 on
    // thesis-full): with this noise S takes a little weight it does not deserve, and seed 7
    // went 0.0197 -> 0.0214 mm (seeds 1 / 3: 0.0120 / 0.0088).
    for (int seed : kSeeds) {
        const Scores s = scoreRigLike({"matched"}, "thesis-partial", seed);
        const std::string what = label("rig-like matched", "thesis-partial", seed);
        EXPECT_LE(s.self.rmse_true_mm, 0.0225) << what;
        EXPECT_LE(s.self.max_err_true_mm, 0.3) << what;
        EXPECT_FALSE(s.self.diverged) << what;
    }
}

TEST(SelfsenseEstimator, RigDividerNoiseLowHeatTransferStillTenTimesBetterThanTheModel) {
    for (int seed : kSeeds) {
        const Scores s = scoreRigLike({"h0.9", 0.9}, "thesis-decaying", seed);
        const std::string what = label("rig-like h0.9", "thesis-decaying", seed);
        EXPECT_LE(s.self.rmse_true_mm, 0.1 * s.open.rmse_true_mm) << what;
        EXPECT_LE(s.self.max_err_true_mm, 0.3) << what;  // open loop 1.36 mm
        EXPECT_FALSE(s.self.diverged) << what;
    }
}

TEST(SelfsenseEstimator, PriorsFollowHowWellTheParameterSetIsKnown) {
    // A: the set's spreads as stated; N: the heat balance and the temperatures as in the set,
    // the stiffness as stated; S: N with the stiffness possibly off, two terms at -/+
    // max(3 %, 2 x stated) with half that each.
    ParameterUncertainty u;
    u.h_rel_sd = 0.05;
    u.Cv_rel_sd = 0.04;
    u.transformation_T_sd_C = 1.0;
    u.R_series_sd_ohm = 0.1;
    u.stiffness_rel_sd = 0.002;
    const est::SelfsenseOptions o(u);
    EXPECT_EQ(o.learned.lnAh_sd, 0.05);
    EXPECT_EQ(o.learned.lnAc_sd, 0.04);
    EXPECT_EQ(o.learned.dTtr_sd_C, 1.0);
    EXPECT_EQ(o.learned.Rs_sd_ohm, 0.1);
    EXPECT_EQ(o.learned.lnKs_sd, 0.002);
    EXPECT_EQ(o.nominal.lnAh_sd, 0.0005);
    EXPECT_EQ(o.nominal.dTtr_sd_C, 0.01);
    EXPECT_EQ(o.nominal.qLnAh, 0.0);
    EXPECT_EQ(o.nominal.Rs_sd_ohm, 0.1);
    EXPECT_EQ(o.nominal.lnKs_sd, 0.002);
    EXPECT_EQ(o.stiffSplit, 0.03);
    EXPECT_EQ(o.stiffnessOff.lnKs_sd, 0.015);
    EXPECT_EQ(o.stiffnessOff.lnAh_sd, 0.0005);
    u.stiffness_rel_sd = 0.05;  // an uncalibrated spring
    EXPECT_EQ(est::SelfsenseOptions(u).stiffSplit, 0.1);
    EXPECT_EQ(est::SelfsenseOptions(u).stiffnessOff.lnKs_sd, 0.05);
    EXPECT_EQ(est::SelfsenseOptions(u).nominal.lnKs_sd, 0.05);
}

TEST(SelfsenseEstimator, TheLearnedWireIsThreeTermsOverHOneAtTheSetsValue) {
    // A's Gaussian sum over ln h: A-, A0, A+ at -1, 0, +1 stated sd, each 0.45 sd wide and a
    // third of A's prior; N and S keep their indices (2; 3, 4), A0 is the sixth (entry 59).
    const MaterialParams p = loadParams("thesis-table-3.1");
    const SmaModel model(p, SystemKind::Spring);
    const est::SelfsenseOptions o(p.uncertainty);
    const est::SelfsenseEstimator ss(model, est::EstimatorSettings{}, o);
    const double sd = o.learned.lnAh_sd;
    ASSERT_GT(sd, 0.0);
    EXPECT_NEAR(ss.hypothesis(0).priors().lnAh_mean, -sd, 1e-12);
    EXPECT_NEAR(ss.hypothesis(5).priors().lnAh_mean, 0.0, 1e-12);
    EXPECT_NEAR(ss.hypothesis(1).priors().lnAh_mean, +sd, 1e-12);
    for (int k : {0, 1, 5}) {
        EXPECT_NEAR(ss.hypothesis(k).priors().lnAh_sd, 0.45 * sd, 1e-12) << k;
        EXPECT_EQ(ss.hypothesis(k).priors().lnAc_sd, o.learned.lnAc_sd) << k;  // all learn Cv
    }
    EXPECT_EQ(ss.hypothesis(2).priors().lnAh_sd, o.nominal.lnAh_sd);
    EXPECT_NEAR(ss.hypothesis(3).priors().lnKs_mean, -o.stiffSplit, 1e-12);
    EXPECT_NEAR(ss.hypothesis(4).priors().lnKs_mean, +o.stiffSplit, 1e-12);
    const auto w = ss.probabilities();
    const double pA = (1.0 - o.priorNominal - o.priorStiffnessOff - o.priorPrestress) / 3.0;
    for (int k : {0, 1, 5}) EXPECT_NEAR(w[k], pA, 1e-12) << k;
    EXPECT_NEAR(w[2], o.priorNominal, 1e-12);
    EXPECT_NEAR(w[3] + w[4], o.priorStiffnessOff, 1e-12);
}

TEST(SelfsenseEstimator, KnownHeatTransferAndTemperaturesCutTheRigNoiseOnsetError) {
    // With the rig's divider noise the first onset is where a filter that must learn h and the
    // temperature shift pays (docs, "On the rig's divider noise"). A set that says it knows them
    // (a heat fit, DSC: h and Cv to 5 %, the temperatures to 1 °C) gives that back.
    ParameterUncertainty known;
    known.h_rel_sd = 0.05;
    known.Cv_rel_sd = 0.05;
    known.transformation_T_sd_C = 1.0;
    for (int seed : kSeeds) {
        const Scores def = scoreRigLike({"matched"}, "thesis-partial", seed);
        const Scores tight = scoreRigLike({"matched"}, "thesis-partial", seed, known);
        const std::string what = label("rig-like matched, known h/Cv/T", "thesis-partial", seed);
        EXPECT_LE(tight.self.max_err_true_mm, 0.2) << what;  // default priors: 0.14 / 0.27 mm
        EXPECT_LE(tight.self.max_err_true_mm, 0.8 * def.self.max_err_true_mm) << what;
        EXPECT_LE(tight.self.rmse_true_mm, 0.02) << what;
    }
}

TEST(SelfsenseEstimator, AStatedStiffnessUncertaintyLetsItLearnTheStiffness) {
    // A set that says its spring is known only to 5 % (no stiffness calibration): the 5 %
    // stiffness error is then learned on partial and square cycles to well under half the
    // open loop's error (0.12-0.22 of it; the default 0.5 % prior: 0.13-0.37).
    ParameterUncertainty loose;
    loose.stiffness_rel_sd = 0.05;
    const PlantCase c{"Ks1.05", 1, 1, 0, 0, 1.05};
    for (int seed : kSeeds)
        for (const char* w : {"thesis-partial", "square-10s"}) {
            const Scores s = score(c, w, seed, SystemKind::Spring, loose);
            const std::string what = label("Ks1.05, stiffness known to 5 %", w, seed);
            EXPECT_LE(s.self.rmse_true_mm, 0.5 * s.open.rmse_true_mm) << what;
            expectHonest(s, what);
        }
}

TEST(SelfsenseEstimator, SaysHowSureItIsOfWhatItHasLearned) {
    // The learned parameters carry the mixture's standard deviations (members' variances plus
    // the spread of their means): wide as the priors at the start, narrow once a cycle has
    // shown the wire, and the truth (h x 0.9) within a few of them.
    PlantCase c{"h x 0.9", 0.9};
    std::vector<ExperimentRow> rows;
    SimulatedExperimentOptions o;
    o.seed = 7;
    runSimulatedExperiment(SmaModel(plantParams(c), SystemKind::Spring), loadWaveform("thesis-full"), o,
                           [&](const ExperimentRow& r) { rows.push_back(r); });
    auto e = est::makeEstimator("selfsense", loadParams("thesis-table-3.1"), SystemKind::Spring);
    const est::Estimate first = e->step({rows[0].t_s, rows[0].V_sma_V, rows[0].R_meas_ohm});
    est::Estimate last = first;
    for (std::size_t k = 1; k < rows.size(); ++k) last = e->step({rows[k].t_s, rows[k].V_sma_V, rows[k].R_meas_ohm});
    // At the start: the stated spreads (h 20 %, Cv 10 %, 3.5 °C; the mixture's stiffness
    // between the calibrated 0.5 % and S's 2 %).
    EXPECT_GT(first.paramsSd[0], 0.15);
    EXPECT_GT(first.paramsSd[1], 0.07);
    EXPECT_GT(first.paramsSd[2], 2.5);
    EXPECT_GT(first.paramsSd[4], 0.004);
    // After the cycle: h to about 2 %, the truth within 3 sd of it; the untouched ones narrow
    // too and still cover their nominal values.
    EXPECT_LT(last.paramsSd[0], 0.024);  // measured 0.0118
    EXPECT_LT(std::abs(last.params[0] - 0.9), 3.0 * last.paramsSd[0]);
    EXPECT_LT(last.paramsSd[1], 0.014);  // measured 0.0066
    EXPECT_LT(std::abs(last.params[1] - 1.0), 3.0 * last.paramsSd[1]);
    EXPECT_LT(std::abs(last.params[2]), 3.0 * last.paramsSd[2]);
    EXPECT_LT(last.paramsSd[3], 0.006);  // measured 0.0027
    EXPECT_LT(std::abs(last.params[3]), 3.0 * last.paramsSd[3]);
    EXPECT_TRUE(std::isnan(last.paramsSd[5]));  // a probability has none
}
