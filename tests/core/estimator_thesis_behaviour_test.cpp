// Behaviour of the five thesis estimators beyond accuracy: divergence handling and reset,
// missing measurements, irregular sample spacing, and what each variant's own equations
// promise (implicit root of 3.47-3.48, the slip-9 Jacobian, the ukf's sigma-point modes,
// ekf-varq's time-varying Q, ekf-aug's parameters). Plant: Table 3.1, spring, noise sd
// 0.05 Ω, seed 42, 100 Hz.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "estimators/estimator.h"
#include "estimators/offline_run.h"
#include "estimators/thesis_ekf_aug.h"
#include "estimators/thesis_ekf_explicit.h"
#include "estimators/thesis_ekf_implicit.h"
#include "estimators/thesis_ekf_varq.h"
#include "estimators/thesis_ukf.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

namespace sma::est {
namespace {

const MaterialParams& tableParams() {
    static const MaterialParams p = loadParams("thesis-table-3.1");
    return p;
}

const std::vector<ExperimentRow>& rows(const std::string& waveform, double hScale = 1.0) {
    static std::map<std::pair<std::string, double>, std::vector<ExperimentRow>> cache;
    const auto key = std::make_pair(waveform, hScale);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    MaterialParams p = tableParams();
    p.convection.scale = hScale;
    const SmaModel plant(p, SystemKind::Spring);
    SimulatedExperimentOptions opt;
    opt.seed = 42;
    std::vector<ExperimentRow> out;
    runSimulatedExperiment(plant, loadWaveform(waveform), opt, [&](const ExperimentRow& r) { out.push_back(r); });
    return cache.emplace(key, std::move(out)).first->second;
}

Sample sampleOf(const ExperimentRow& r) { return Sample{r.t_s, r.V_sma_V, r.R_meas_ohm}; }

bool allFinite(const Estimate& e) {
    for (double v : {e.t_s, e.T_C, e.sigma_MPa, e.xi, e.xiS, e.delta_mm, e.delta_sd_mm, e.R_pred_ohm, e.innov_ohm,
                     e.nis, e.P_T, e.P_sigma})
        if (!std::isfinite(v)) return false;
    for (double v : e.params)
        if (!std::isfinite(v)) return false;
    return true;
}

struct Score {
    double rmse = 0, maxErr = 0;
};

Score score(Estimator& e, const std::vector<ExperimentRow>& rs) {
    EstimationInput in;
    std::vector<double> truth;
    for (const auto& r : rs) {
        in.t.push_back(r.t_s);
        in.V.push_back(r.V_sma_V);
        in.R.push_back(r.R_meas_ohm);
        truth.push_back(r.delta_true_mm);
    }
    in.deltaTrue = &truth;
    const RunMetrics m = runEstimator(e, in);
    return {m.rmse_true_mm, m.max_err_true_mm};
}

const char* const kThesisFilters[] = {"ekf-implicit", "ekf-explicit", "ukf", "ekf-varq", "ekf-aug"};

class ThesisEstimatorBehaviour : public testing::TestWithParam<const char*> {
protected:
    std::unique_ptr<Estimator> make(const EstimatorSettings& s = {}) const {
        return makeEstimator(GetParam(), tableParams(), SystemKind::Spring, s);
    }
};

TEST_P(ThesisEstimatorBehaviour, NonFiniteVoltageSaysDivergedHoldsAFiniteStateAndResetRecovers) {
    auto e = make();
    const auto& rs = rows("thesis-full");
    Estimate lastGood;
    for (size_t k = 0; k < 1000; ++k) lastGood = e->step(sampleOf(rs[k]));
    ASSERT_FALSE(lastGood.diverged);
    Sample bad = sampleOf(rs[1000]);
    bad.V_sma_V = NAN;
    const Estimate d = e->step(bad);
    EXPECT_TRUE(d.diverged);
    EXPECT_EQ(d.health, kf::Health::Diverged);
    EXPECT_TRUE(allFinite(d));
    EXPECT_TRUE(e->diagnostics().diverged);
    // Sticky until reset, holding the last good state.
    const Estimate later = e->step(sampleOf(rs[1001]));
    EXPECT_TRUE(later.diverged);
    EXPECT_DOUBLE_EQ(later.T_C, lastGood.T_C);
    EXPECT_DOUBLE_EQ(later.sigma_MPa, lastGood.sigma_MPa);
    EXPECT_TRUE(allFinite(later));

    // reset() gives exactly the run of a fresh estimator.
    e->reset();
    EXPECT_FALSE(e->diagnostics().diverged);
    auto fresh = make();
    for (size_t k = 0; k < rs.size(); k += 1) {
        const Estimate a = e->step(sampleOf(rs[k]));
        const Estimate b = fresh->step(sampleOf(rs[k]));
        ASSERT_FALSE(a.diverged) << "at " << k;
        ASSERT_EQ(a.delta_mm, b.delta_mm) << "at " << k;
        ASSERT_EQ(a.P_sigma, b.P_sigma) << "at " << k;
    }
}

TEST_P(ThesisEstimatorBehaviour, AbsurdResistanceSaysDivergedWithoutNaN) {
    auto e = make();
    const auto& rs = rows("thesis-full");
    bool diverged = false, finite = true;
    for (size_t k = 0; k < 2000; ++k) {
        Sample s = sampleOf(rs[k]);
        if (k == 1500) s.R_meas_ohm = 1e6;
        const Estimate& est = e->step(s);
        diverged = diverged || est.diverged;
        finite = finite && allFinite(est);
    }
    EXPECT_TRUE(diverged);
    EXPECT_TRUE(finite);
}

TEST_P(ThesisEstimatorBehaviour, MissingResistanceIsATimeUpdateOnly) {
    auto withGap = make();
    auto withData = make();
    const auto& rs = rows("thesis-full");
    for (size_t k = 0; k < rs.size(); ++k) {
        const Sample s = sampleOf(rs[k]);
        const Estimate a = withData->step(s);
        Sample g = s;
        if (k % 4 == 3) g.R_meas_ohm = NAN;
        const Estimate b = withGap->step(g);
        ASSERT_TRUE(allFinite(b));
        ASSERT_FALSE(b.diverged);
        if (k == 603) {  // mid-way through heating: same history up to here but every 4th sample
            EXPECT_EQ(b.health, kf::Health::Skipped);
            EXPECT_EQ(b.innov_ohm, 0.0);
            EXPECT_EQ(b.nis, 0.0);
            EXPECT_TRUE(std::isfinite(b.R_pred_ohm));
            // Without the update the covariance is larger than with it.
            EXPECT_GT(b.P_T + b.P_sigma, a.P_T + a.P_sigma);
        }
    }
    const Score sc = [&] {
        // Accuracy with a quarter of the measurements missing.
        withGap->reset();
        EstimationInput in;
        std::vector<double> truth;
        for (size_t k = 0; k < rs.size(); ++k) {
            in.t.push_back(rs[k].t_s);
            in.V.push_back(rs[k].V_sma_V);
            in.R.push_back(k % 4 == 3 ? NAN : rs[k].R_meas_ohm);
            truth.push_back(rs[k].delta_true_mm);
        }
        in.deltaTrue = &truth;
        const RunMetrics m = runEstimator(*withGap, in);
        return Score{m.rmse_true_mm, m.max_err_true_mm};
    }();
    EXPECT_LE(sc.rmse, 0.03);  // worst measured 0.0150
    EXPECT_LE(sc.maxErr, 0.09);  // worst measured 0.043
}

TEST_P(ThesisEstimatorBehaviour, IrregularSampleSpacingUsesTheActualIntervals) {
    // thesis-partial with a third of the samples dropped at random and a 0.5 s gap every
    // ~10 s: intervals from 10 ms to 0.5 s (longer ones are integrated in sub-steps).
    const auto& all = rows("thesis-partial");
    std::vector<ExperimentRow> kept;
    std::uint32_t lcg = 12345;
    for (size_t k = 0; k < all.size(); ++k) {
        lcg = lcg * 1664525u + 1013904223u;
        const bool gap = k % 997 < 50;
        if (k == 0 || (!gap && (lcg >> 16) % 3 != 0)) kept.push_back(all[k]);
    }
    ASSERT_LT(kept.size(), all.size() * 3 / 4);
    auto e = make();
    const Score sc = score(*e, kept);
    EXPECT_LE(sc.rmse, 0.036);  // worst measured 0.0176
    EXPECT_LE(sc.maxErr, 0.16);  // worst measured 0.076
}

TEST_P(ThesisEstimatorBehaviour, TheJacobianCarriesTheCovarianceForward) {
    // docs/thesis-errata.md slip 9: perturbing the root finder's guess gives J ~ 0, and then P- would
    // be just Q = q I after every step. With no measurements for 100 steps of rest the
    // initial covariance (1e-2) is carried forward (J_TT ~ 0.98 per step, 0.01 * 0.98^200
    // ~ 3e-4), far above the 1e-6 a zero Jacobian leaves.
    auto e = make();
    const auto& rs = rows("thesis-full");
    Estimate est;
    for (size_t k = 0; k < 100; ++k) {
        Sample s = sampleOf(rs[k]);
        s.R_meas_ohm = NAN;
        est = e->step(s);
    }
    EXPECT_GT(est.P_T, 1.7e-4);  // measured 3.6e-4 .. 4.1e-4
    EXPECT_LT(est.P_T, 8.5e-4);
}

INSTANTIATE_TEST_SUITE_P(Thesis, ThesisEstimatorBehaviour, testing::ValuesIn(kThesisFilters),
                         [](const testing::TestParamInfo<const char*>& i) {
                             std::string s = i.param;
                             for (char& c : s)
                                 if (c == '-') c = '_';
                             return s;
                         });

TEST(ThesisEkfImplicit, TimeUpdateIsTheRootOfTheDifferenceEquationsAtTheNewPoint) {
    // With no measurement the posterior is the prior, so consecutive estimates must satisfy
    // 3.47-3.48: x_k - x_{k-1} = dt f(x_k, V_k), rates at the new point. The first 5 s of
    // thesis-full are passive heating (the fractions stay at the initial values).
    const SmaModel model(tableParams(), SystemKind::Spring);
    ThesisEkfImplicit e(model, {});
    const auto& rs = rows("thesis-full");
    const WireState init = model.initialState();
    Estimate prev = e.step(Sample{rs[0].t_s, rs[0].V_sma_V, NAN});
    double worst = 0;
    for (size_t k = 1; k < 500; ++k) {
        const Estimate cur = e.step(Sample{rs[k].t_s, rs[k].V_sma_V, NAN});
        ASSERT_EQ(cur.zone, 0);
        const double dt = rs[k].t_s - rs[k - 1].t_s;
        const ModelRates f = model.rates(cur.T_C, cur.sigma_MPa, Transformation::Passive, init.mem, rs[k].V_sma_V);
        worst = std::max(worst, std::abs(cur.T_C - prev.T_C - dt * f.dT));
        worst = std::max(worst, std::abs(cur.sigma_MPa - prev.sigma_MPa - dt * f.dsigma));
        prev = cur;
    }
    EXPECT_LT(worst, 1e-9);
    EXPECT_GT(prev.T_C, 30.0);  // it did heat
}

TEST(ThesisEkfImplicit, DoglegConvergesOnEveryStepOfTheThesisRuns) {
    const SmaModel model(tableParams(), SystemKind::Spring);
    for (const char* w : {"thesis-full", "thesis-partial", "thesis-decaying"}) {
        ThesisEkfImplicit e(model, {});
        for (const auto& r : rows(w)) ASSERT_FALSE(e.step(sampleOf(r)).diverged);
        EXPECT_EQ(e.unconverged(), 0) << w;
        EXPECT_EQ(e.solves(), 3 * static_cast<long long>(rows(w).size() - 1)) << w;
        // A few dogleg iterations per solve, not the iteration limit.
        EXPECT_LT(static_cast<double>(e.evaluations()) / e.solves(), 10.0) << w;  // measured 5.0
    }
}

TEST(ThesisEkfImplicit, AStepWithNoImplicitRootAcrossTheEndOfAFastTransformationIsTakenExplicitly) {
    // On the beam a square wave drives the wire through the whole strip in a few samples; the
    // step across the end of the reverse transformation, where the latent-heat term and F5
    // drop out, has no root of 3.47-3.48. That used to stop the filter for good at 0.1 s.
    const SmaModel plant(tableParams(), SystemKind::Beam);
    SimulatedExperimentOptions opt;
    opt.seed = 2;
    std::vector<ExperimentRow> rs;
    runSimulatedExperiment(plant, loadWaveform("square-10s"), opt, [&](const ExperimentRow& r) { rs.push_back(r); });
    ThesisEkfImplicit e(plant, {});
    for (const auto& r : rs) ASSERT_FALSE(e.step(sampleOf(r)).diverged) << "t " << r.t_s;
    EXPECT_GT(e.explicitSteps(), 0);
    // A handful of boundary steps, not a filter that gave up on its scheme.
    EXPECT_LT(e.explicitSteps(), static_cast<long long>(rs.size() / 50));
    ThesisEkfImplicit again(plant, {});
    const Score sc = score(again, rs);
    EXPECT_LT(sc.rmse, 1.2);  // mm, of an 18 mm stroke (measured 0.56); the frozen filter gave 9.7
}

TEST(ThesisEkfExplicit, LinearisedJacobianMatchesTheFiniteDifferenceOfTheStepMap) {
    const SmaModel model(tableParams(), SystemKind::Spring);
    for (const char* w : {"thesis-full", "thesis-decaying"}) {
        ThesisEkfExplicit fast(model, {});
        ThesisEkfExplicit fd(model, {}, ExplicitEkfOptions{true});
        double worstDelta = 0, meanRelP = 0, nisA = 0, nisB = 0;
        for (const auto& r : rows(w)) {
            const Estimate a = fast.step(sampleOf(r));
            const Estimate b = fd.step(sampleOf(r));
            worstDelta = std::max(worstDelta, std::abs(a.delta_mm - b.delta_mm));
            meanRelP += std::abs(a.P_sigma - b.P_sigma) / b.P_sigma / rows(w).size();
            nisA += a.nis;
            nisB += b.nis;
        }
        EXPECT_LT(worstDelta, 1.5e-4) << w;  // measured 6.1e-5
        // A changes along the step in the transformation zones, so P differs by a few %
        // there; the innovations are the same.
        EXPECT_LT(meanRelP, 0.05) << w;
        EXPECT_NEAR(nisA / rows(w).size(), nisB / rows(w).size(), 1e-5) << w;  // measured 4.2e-6
    }
}

TEST(ThesisUkf, ReusedAndRegeneratedSigmaPointsBothWorkAndDiffer) {
    const SmaModel model(tableParams(), SystemKind::Spring);
    EstimatorSettings regen;
    regen.regenerateSigmaPoints = true;
    ThesisUkf reuse(model, {});
    ThesisUkf fresh(model, regen);
    double diff = 0;
    for (const auto& r : rows("thesis-partial")) {
        const Estimate a = reuse.step(sampleOf(r));
        const Estimate b = fresh.step(sampleOf(r));
        ASSERT_FALSE(a.diverged);
        ASSERT_FALSE(b.diverged);
        diff = std::max(diff, std::abs(a.P_sigma - b.P_sigma) + std::abs(a.delta_mm - b.delta_mm));
    }
    // The modes are different computations (P_Y and P_XY with or without Q) ...
    EXPECT_GT(diff, 1e-12);
    // ... that agree closely at q = 1e-6.
    EXPECT_LT(diff, 1e-4);  // measured 4.1e-5
}

TEST(ThesisEkfVarq, ProcessNoiseFollowsTheParameterSensitivityAndCpShrinksWithData) {
    const SmaModel model(tableParams(), SystemKind::Spring);
    const VarqPrior prior;
    ThesisEkfVarq e(model, {}, prior);
    const double q = EstimatorSettings{}.q;
    const double cp0 = prior.hScale_sd * prior.hScale_sd + 4 * prior.temp_sd_C * prior.temp_sd_C;
    EXPECT_NEAR(e.parameterCovariance().trace(), cp0, 1e-9 * cp0);
    double maxQT = 0;
    const auto& rs = rows("thesis-full");
    for (size_t k = 0; k < rs.size(); ++k) {
        e.step(sampleOf(rs[k]));
        const double QT = e.lastQ()(0, 0);
        if (k > 0 && k < 50) {
            EXPECT_LT(QT, 1.1 * q) << k;  // at rest: T ~ ambient, Jp ~ 0
        }
        maxQT = std::max(maxQT, QT);
    }
    EXPECT_GT(maxQT, 10000 * q);  // measured 21700 q                           // heating: the h uncertainty shows
    EXPECT_LT(e.lastQ()(0, 0), 1.1 * q);                 // back at rest at the end
    EXPECT_LT(e.parameterCovariance().trace(), 0.8 * cp0);  // the transformations informed Cp
    EXPECT_TRUE(e.sensitivity().allFinite());
}

TEST(ThesisEkfAug, ReportsItsParametersAndLearnsAHeatTransferError) {
    const SmaModel model(tableParams(), SystemKind::Spring);
    ThesisEkfAug matched(model, {});
    EXPECT_EQ(matched.parameterNames(), (std::vector<std::string>{"alpha1", "alpha2"}));
    Estimate last;
    for (const auto& r : rows("thesis-decaying")) last = matched.step(sampleOf(r));
    EXPECT_EQ(last.nParams, 2);
    EXPECT_LT(std::abs(last.params[0]), 4e-5);  // alpha1 stays near 0 with the right model
    EXPECT_LT(std::abs(last.params[1]), 0.0055);  // measured 1.8e-5 and 0.0027

    // Plant h x 0.9: alpha1 turns negative (less convection at temperature) and the
    // augmented filter beats the plain explicit EKF by far.
    ThesisEkfAug aug(model, {});
    ThesisEkfExplicit plain(model, {});
    const auto& rs = rows("thesis-decaying", 0.9);
    const Score sa = score(aug, rs);
    const Score sp = score(plain, rs);
    Estimate a;
    aug.reset();
    for (const auto& r : rs) a = aug.step(sampleOf(r));
    EXPECT_LT(a.params[0], -1e-3);
    EXPECT_LT(sa.rmse, 0.12 * sp.rmse);  // measured 0.058x
}

} // namespace
} // namespace sma::est
