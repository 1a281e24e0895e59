// selfsense's pre-stress hypothesis P (selfsense_estimator.h, prestress_gate.h; docs/decisions.md,
// entry 68): it learns a mounting pre-stress sigma0 off the set's where the first onsets show it, and
// is shut out where the record shows an error it would otherwise take for one (a resistivity).
// Simulated recordings at 100 Hz, 0.05 ohm, the filter on the builtin thesis-table-3.1 set; seeds
// outside those the gate was tuned on (6-10).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "estimators/prestress_gate.h"
#include "estimators/selfsense_estimator.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

using namespace sma;

namespace {

struct PrestressRun {
    double rmse_mm = 0;
    double shift_MPa = 0, shiftSd_MPa = 0, pP = 0;
    double reported_MPa = 0, reportedSd_MPa = 0;  // the estimate's params[6] at the end
    double cover2 = 0;                            // share of samples with the truth inside +-2 sigma
    bool admitted = true;
    bool tested = false;  // P's share of the output no longer held (decision 82)
};

// selfsense (P at its prior, or without P: priorPrestress 0) on a recording of wire; shiftDrift >= 0
// replaces P's drift of the pre-stress shift (MPa^2/s), heldShare >= 0 the share of the output P is held
// to until a transformation has tested the heat balance (1: not held), prior > 0 P's prior probability.
PrestressRun runOn(const MaterialParams& wire, const char* waveform, unsigned seed, bool withP = true,
                   double shiftDrift = -1.0, double heldShare = -1.0, double prior = -1.0) {
    const MaterialParams set = loadParams("thesis-table-3.1");
    PrestressRun out;
    std::vector<ExperimentRow> rows;
    SimulatedExperimentOptions o;
    o.seed = seed;
    runSimulatedExperiment(SmaModel(wire, SystemKind::Spring), loadWaveform(waveform), o,
                           [&](const ExperimentRow& r) { rows.push_back(r); });
    est::SelfsenseOptions opt(set.uncertainty);
    if (!withP) opt.priorPrestress = 0.0;
    if (shiftDrift >= 0) opt.prestress.qLnAc = shiftDrift;
    if (heldShare >= 0) opt.prestressShareUntilTested = heldShare;
    if (prior > 0) opt.priorPrestress = prior;
    est::SelfsenseEstimator ss(SmaModel(set, SystemKind::Spring), est::EstimatorSettings{}, opt);
    double se = 0, inside = 0;
    est::Estimate last;
    for (const ExperimentRow& r : rows) {
        const est::Estimate& e = ss.step(est::Sample{r.t_s, r.V_sma_V, r.R_meas_ohm});
        se += (e.delta_mm - r.delta_true_mm) * (e.delta_mm - r.delta_true_mm);
        if (std::abs(e.delta_mm - r.delta_true_mm) <= 2.0 * e.delta_sd_mm) inside += 1;
        last = e;
    }
    out.cover2 = inside / static_cast<double>(rows.size());
    out.reported_MPa = last.params[6];
    out.reportedSd_MPa = last.paramsSd[6];
    out.rmse_mm = std::sqrt(se / static_cast<double>(rows.size()));
    const est::ManifoldUkf& P = ss.hypothesis(est::SelfsenseEstimator::kPrestress);
    out.shift_MPa = P.sigma0Shift_MPa();
    out.shiftSd_MPa = P.sigma0ShiftSd_MPa();
    out.pP = ss.probabilityPrestress();
    out.admitted = ss.prestressAdmitted();
    out.tested = ss.prestressTested();
    return out;
}

TEST(SelfsensePrestress, PIsTheNominalWireWithSigma0FreeAtTheSetsSpread) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    const est::SelfsenseOptions o(p.uncertainty);
    const est::SelfsenseEstimator ss(SmaModel(p, SystemKind::Spring), est::EstimatorSettings{}, o);
    const est::ManifoldPriors& P = ss.hypothesis(est::SelfsenseEstimator::kPrestress).priors();
    EXPECT_TRUE(P.learnsSigma0());
    EXPECT_EQ(P.sigma0Shift_sd_MPa, p.uncertainty.sigma0_sd_MPa);
    EXPECT_GT(P.qLnAc, 0.0);  // the shift drifts: its onset updates are surer than right (entry 76)
    EXPECT_EQ(P.lnAh_sd, o.nominal.lnAh_sd);  // the set's heat balance, as N
    EXPECT_EQ(P.qT, o.nominal.qT);
    EXPECT_NE(P.constantStates, 0u);
    EXPECT_FALSE(ss.hypothesis(2).priors().learnsSigma0());  // N itself is unchanged
    const auto w = ss.probabilities();
    EXPECT_NEAR(w[est::SelfsenseEstimator::kPrestress], o.priorPrestress, 1e-12);
    double sum = 0;
    for (double x : w) sum += x;
    EXPECT_NEAR(sum, 1.0, 1e-12);
    ParameterUncertainty known = p.uncertainty;
    known.sigma0_sd_MPa = 0.0;  // a set that knows its pre-stress has no P
    EXPECT_EQ(est::SelfsenseOptions(known).priorPrestress, 0.0);
}

TEST(SelfsensePrestress, LearnsAPreStressEightMPaOffTheSetsFromAFullCycle) {
    // Without P selfsense's error is the open loop's (0.28 mm RMSE, the band at 0.2 coverage,
    // no warning: issue 19). Measured here: shift 7.8 / -8.1 MPa (sd 0.34), P's weight 1.00,
    // 0.051 / 0.037 mm.
    for (double d : {+8.0, -8.0}) {
        MaterialParams wire = loadParams("thesis-table-3.1");
        wire.initial.sigma0 += d;
        const PrestressRun r = runOn(wire, "thesis-full", 12);
        EXPECT_TRUE(r.admitted) << d;
        EXPECT_NEAR(r.shift_MPa, d, 1.5) << d;
        EXPECT_LT(r.shiftSd_MPa, 1.5) << d;
        EXPECT_GT(r.pP, 0.5) << d;
        EXPECT_LT(r.rmse_mm, 0.09) << d;
        // What the estimate reports (params "dsigma0_MPa"): the mixture's shift and its spread.
        EXPECT_NEAR(r.reported_MPa, d, 1.5) << d;
        EXPECT_LT(r.reportedSd_MPa, 2.0) << d;
    }
}

TEST(SelfsensePrestress, KeepsTheTruthInsideItsBandOnADecayingSineOnceThePreStressIsLearned) {
    // P learns +-8 MPa on the decaying sine within ~1 MPa, but without a drift its onset updates
    // claimed 0.24 MPa (seeds 6-10), and the band (0.044 mm of delta per MPa) held the truth on
    // 0.31-0.68 of the samples on 6 of issue 19's 20 runs of seeds 6-15. With the drift it is honest
    // (docs/decisions.md, entry 76). Measured here (seed 15, held out): inside +-2 sigma 0.90 / 0.91 for
    // +8 / -8 MPa (0.31 / 0.32 without the drift), 0.043 / 0.055 mm (0.046 / 0.059), shift 8.5 / -7.4 MPa
    // at sd 0.69.
    for (double d : {+8.0, -8.0}) {
        MaterialParams wire = loadParams("thesis-table-3.1");
        wire.initial.sigma0 += d;
        const PrestressRun r = runOn(wire, "thesis-decaying", 15);
        const PrestressRun still = runOn(wire, "thesis-decaying", 15, true, 0.0);
        EXPECT_TRUE(r.admitted) << d;
        EXPECT_GT(r.pP, 0.5) << d;
        EXPECT_GE(r.cover2, 0.85) << d;
        EXPECT_LT(r.rmse_mm, 0.07) << d;  // within 1/3 of the open loop's 0.34 mm, as without the drift
        EXPECT_LT(still.cover2, 0.5) << d;  // the drift is what keeps it
    }
}

TEST(SelfsensePrestress, AResistivityErrorIsNotTakenForAPreStress) {
    // Both resistivities 2 % low: P alone explained it by a pre-stress of ~15 MPa (thesis-partial
    // 0.034 -> 0.22 mm, decision 63). The gate shuts P out (here its shift, pinned at 12.6 and
    // 17.8 MPa, beyond 1.2 stated sd), and selfsense is what it is without P.
    MaterialParams wire = loadParams("thesis-table-3.1");
    wire.material.rhoA *= 0.98;
    wire.material.rhoM *= 0.98;
    for (const char* wave : {"thesis-partial", "thesis-full"}) {
        const PrestressRun with = runOn(wire, wave, 12);
        const PrestressRun without = runOn(wire, wave, 12, false);
        EXPECT_FALSE(with.admitted) << wave;
        EXPECT_LT(with.pP, 1e-6) << wave;
        EXPECT_LE(with.rmse_mm, 1.02 * without.rmse_mm) << wave;
    }
}

TEST(SelfsensePrestress, StaysOutOfTheWayOnTheMatchedWire) {
    const MaterialParams wire = loadParams("thesis-table-3.1");
    for (const char* wave : {"thesis-full", "square-10s"}) {
        const PrestressRun with = runOn(wire, wave, 13);
        const PrestressRun without = runOn(wire, wave, 13, false);
        EXPECT_TRUE(with.admitted) << wave;
        EXPECT_LT(std::abs(with.shift_MPa), 3.0) << wave;
        EXPECT_LE(with.rmse_mm, 1.02 * without.rmse_mm + 1e-4) << wave;
    }
}

TEST(SelfsensePrestress, LearnsAPreStressOnTheSquareWaveWithinItsFirstCycles) {
    // On the square wave a pre-stress's evidence against A (whose temperature shift copies the onsets'
    // shift to 0.13 degC for 8 MPa) comes a little per cycle: at P's prior of 9e-5 issue 19's records
    // held a 0.2-0.35 mm error for 20-30 s (0.13-0.32 mm RMSE on 4 of 10 runs of seeds 6-10 against the
    // target's 1/3 of the open loop's 0.31 mm). At 1e-3 P wins within the first cycles (decision 82).
    // Measured here (seed 13, not tuned on): 0.059 / 0.057 mm for +8 / -8 MPa, P's weight 1.00 at the
    // end, shift 6.8 / -8.6 MPa at sd 0.60, inside +-2 sigma 0.96 / 0.97; at the old prior 0.091 / 0.075 mm.
    for (double d : {+8.0, -8.0}) {
        MaterialParams wire = loadParams("thesis-table-3.1");
        wire.initial.sigma0 += d;
        const PrestressRun r = runOn(wire, "square-10s", 13);
        const PrestressRun before =
            runOn(wire, "square-10s", 13, true, -1.0, -1.0, est::SelfsenseOptions{}.prestressShareUntilTested);
        EXPECT_TRUE(r.admitted) << d;
        EXPECT_TRUE(r.tested) << d;
        EXPECT_GT(r.pP, 0.5) << d;
        EXPECT_LT(r.rmse_mm, 0.07) << d;
        EXPECT_LT(r.rmse_mm, 0.85 * before.rmse_mm) << d;
        EXPECT_GE(r.cover2, 0.85) << d;
    }
}

TEST(SelfsensePrestress, HoldsItsShareUntilATransformationHasTestedTheHeatBalance) {
    // At the first onset a heat-balance error looks like a pre-stress: a wire whose Cv is 10 % low
    // heats faster and transforms early, which P (the set's h and Cv) explains by a lower sigma0 better
    // than A does by its Cv, until the reverse transformation that follows shows P's heat balance to be
    // wrong. Until then P's share of the output is held at its old prior (decision 82). Measured here
    // (seed 13): 0.0039 mm held, as without P (0.0039); 0.0078 mm with P's share not held (0.0143 at a
    // prior of 3e-3).
    MaterialParams wire = loadParams("thesis-table-3.1");
    wire.material.Cva *= 0.9;
    wire.material.Cvm *= 0.9;
    const PrestressRun held = runOn(wire, "thesis-decaying", 13);
    const PrestressRun open = runOn(wire, "thesis-decaying", 13, true, -1.0, 1.0);
    const PrestressRun without = runOn(wire, "thesis-decaying", 13, false);
    EXPECT_TRUE(held.tested);
    EXPECT_LT(held.pP, 1e-6);
    EXPECT_LE(held.rmse_mm, 1.1 * without.rmse_mm);
    EXPECT_GT(open.rmse_mm, 1.5 * without.rmse_mm);  // what the hold is for
}

// The mixture without P as the gate sees it: its NIS, zone and a learned h driftSds of the set's
// stated spread off (the others at the set's values).
est::Estimate withoutP(double nis, int zone, double driftSds) {
    est::Estimate e;
    e.nis = nis;
    e.zone = zone;
    e.nParams = 5;
    e.params = {std::exp(driftSds * loadParams("thesis-table-3.1").uncertainty.h_rel_sd), 1.0, 0.0, 0.0, 1.0, 0.0, 0.0};
    return e;
}

TEST(PrestressGate, ShutsPOutWhenAMonitorRulePassesItsLimitAndForGood) {
    const MaterialParams set = loadParams("thesis-table-3.1");
    est::PrestressGate g(set);
    const est::Estimate calm = withoutP(1.2, 0, 2.9);  // level 1.2 < 1.24, drift 2.9 sd
    for (int k = 0; k < 2000; ++k) g.observe(calm, 0.0, 1.0);
    EXPECT_TRUE(g.open());
    for (int k = 0; k < 300 && g.open(); ++k) g.observe(withoutP(1.4, 0, 0.0), 0.0, 1.0);
    EXPECT_FALSE(g.open()) << "the level rule";
    for (int k = 0; k < 1000; ++k) g.observe(withoutP(1.0, 0, 0.0), 0.0, 1.0);
    EXPECT_FALSE(g.open()) << "out for the record";
    g.reset();
    EXPECT_TRUE(g.open());
    g.observe(withoutP(1.0, 1, 3.1), 0.0, 1.0);
    EXPECT_FALSE(g.open()) << "the drift rule";
    g.reset();
    for (int k = 0; k < 99; ++k) g.observe(withoutP(3.0, 1, 0.0), 0.0, 1.0);
    EXPECT_TRUE(g.open()) << "the NIS window is not full yet";
    g.observe(withoutP(3.0, 1, 0.0), 0.0, 1.0);
    EXPECT_FALSE(g.open()) << "the NIS rule";
}

TEST(PrestressGate, ShutsPOutWhenItsPinnedShiftRunsBeyondTheStatedSpread) {
    est::PrestressGate g(loadParams("thesis-table-3.1"));
    const est::Estimate calm = withoutP(1.0, 1, 0.0);
    g.observe(calm, 1.4, 0.5);  // beyond 1.2 sd but not yet pinned (an onset transient)
    EXPECT_TRUE(g.open());
    g.observe(calm, 0.9, 0.1);  // pinned, inside
    EXPECT_TRUE(g.open());
    g.observe(calm, -1.25, 0.1);
    EXPECT_FALSE(g.open());
}

} // namespace
