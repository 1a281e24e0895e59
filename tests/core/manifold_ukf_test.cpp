// One selfsense hypothesis, ManifoldUkf: its stress solve must land on the constitutive
// manifold (the invariant C of B.1 integrated, fixed by the initial state) in the passive
// zone, where the spring's shortcut takes a single Newton step, in a transformation strip
// and with the beam, whose strain is not affine in sigma.
#include <gtest/gtest.h>

#include <cmath>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "estimators/manifold_ukf.h"
#include "estimators/selfsense_estimator.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

using namespace sma;

namespace {

double invariantResidual(const SmaModel& model, double T, double sigma, Transformation status,
                         const PhaseMemory& mem) {
    const WireState w0 = model.initialState();
    const double C0 = model.invariantC(w0.T, w0.sigma, w0.xi, w0.xiS);
    const PhaseFractions f = model.fractions(T, sigma, status, mem);
    return model.invariantC(T, sigma, f.xi, f.xiS) - C0;
}

void expectOnManifold(SystemKind kind) {
    const SmaModel model(loadParams("thesis-table-3.1"), kind);
    const est::ManifoldUkf ukf(model, est::EstimatorSettings{});
    const WireState w0 = model.initialState();
    const auto& m = model.material();
    // Passive: 15 °C warmer than the start, below As; guesses far off either side.
    for (double guess : {w0.sigma - 40.0, w0.sigma + 40.0}) {
        const double T = w0.T + 15.0;
        const double s = ukf.sigmaOnManifold(T, {}, Transformation::Passive, w0.mem, guess);
        EXPECT_NEAR(invariantResidual(model, T, s, Transformation::Passive, w0.mem), 0.0, 1e-9)  /* measured 1.7e-10 */
            << "passive, guess " << guess;
    }
    // Inside the reverse strip: between As and Af in the material's frame at that stress.
    const double T = 0.5 * (m.As + m.Af) + w0.sigma / m.CA;
    const double s = ukf.sigmaOnManifold(T, {}, Transformation::Reverse, w0.mem, w0.sigma);
    EXPECT_NEAR(invariantResidual(model, T, s, Transformation::Reverse, w0.mem), 0.0, 2e-8);  // measured 8e-9
    const PhaseFractions f = model.fractions(T, s, Transformation::Reverse, w0.mem);
    EXPECT_LT(f.xi, w0.xi);  // the point really is transforming
}

TEST(ManifoldUkf, StressSolveLandsOnTheManifoldWithTheSpring) { expectOnManifold(SystemKind::Spring); }

TEST(ManifoldUkf, StressSolveLandsOnTheManifoldWithTheBeam) { expectOnManifold(SystemKind::Beam); }

TEST(ManifoldUkf, PassiveBeamSolveIsWithinItsToleranceOfTheRoot) {
    // The beam's passive solve accepts a Newton step without a confirming evaluation when the
    // strain table's curvature bound puts it within 1e-6 MPa of the root (the general loop's own
    // test returns within 1e-5). Against a bisection to 1e-11 MPa, from guesses near and far,
    // at several temperatures and stiffness scales: within 1e-5 MPa everywhere.
    const SmaModel model(loadParams("thesis-table-6.1"), SystemKind::Beam);
    const est::ManifoldUkf ukf(model, est::EstimatorSettings{});
    const WireState w0 = model.initialState();
    double worst = 0;
    for (double k : {0.95, 1.0, 1.05}) {
        ModelAdjust a;
        a.stiffScale = k;
        const double C0 = model.invariantC(w0.T, w0.sigma, w0.xi, w0.xiS, a);
        for (double T : {20.0, 26.0, 31.0, 38.0}) {
            const auto g = [&](double s) { return model.invariantC(T, s, w0.xi, w0.xiS, a) - C0; };
            double lo = w0.sigma - 100.0, hi = w0.sigma + 100.0;
            ASSERT_LT(g(lo), 0.0);
            ASSERT_GT(g(hi), 0.0);
            while (hi - lo > 1e-11) ((g(0.5 * (lo + hi)) > 0) ? hi : lo) = 0.5 * (lo + hi);
            const double root = 0.5 * (lo + hi);
            for (double off : {0.0, 0.01, -0.3, 1.0, -3.0, 10.0, -30.0}) {
                const double s = ukf.sigmaOnManifold(T, a, Transformation::Passive, w0.mem, root + off);
                worst = std::max(worst, std::abs(s - root));
                EXPECT_NEAR(s, root, 1e-5) << "k " << k << ", T " << T << ", guess root + " << off;
            }
        }
    }
    std::printf("passive beam solve: worst distance to the root %.3g MPa\n", worst);
}

TEST(ManifoldUkf, StressSolveConvergesWhereTheDetwinnedFractionSaturates) {
    // A wire met in a run (combined plant error, thesis-partial): fully martensitic, in the
    // forward strip, with its stress-induced fraction near where it saturates at 1. Plain
    // Newton cycled there between two points 75 MPa apart and returned one of them, 500 MPa
    // off the manifold. The solve must land on the manifold from any guess, and from the
    // wire's own stress on the root next to it (here the law has more than one: the memory's
    // forward kinetics make xiS fall again above ~80 MPa, so g is not monotone).
    const SmaModel model(loadParams("thesis-table-3.1"), SystemKind::Spring);
    const est::ManifoldUkf ukf(model, est::EstimatorSettings{});
    ModelAdjust a;
    a.dTtr_C = 4.85;
    const PhaseMemory mem{79.604, 53.662, 1.0, 0.748, 0.0};
    const double T = 58.505, own = 79.626;
    const WireState w0 = model.initialState();
    const double C0 = model.invariantC(w0.T, w0.sigma, w0.xi, w0.xiS);
    for (double guess : {own, 40.0, 133.6, 200.0}) {
        const double s = ukf.sigmaOnManifold(T, a, Transformation::Forward, mem, guess);
        const PhaseFractions f = model.fractions(T, s, Transformation::Forward, mem, a);
        EXPECT_NEAR(model.invariantC(T, s, f.xi, f.xiS, a) - C0, 0.0, 1e-5)  /* measured 3.6e-6 */ << "guess " << guess;
        if (guess == own) {
            EXPECT_NEAR(s, own, 0.06);  // measured 0.027
        }
    }
}

TEST(ManifoldUkf, AHeatingPeakInsideTheForwardStripStartsAFreshSegment) {
    // The decaying sine's last cycles heat a fully martensitic wire that stays inside the
    // forward strip (passive while heating) and start cooling there: the plant begins a fresh
    // forward segment at the peak, so its displacement is continuous. The filter's mean once
    // picked up the previous cycle's segment at that point instead (kept for hypotheses that
    // lag behind a mean leaving a zone), which set xiS to where that old segment's law puts
    // the point: the displacement jumped 0.02 mm in one sample at 55.4 s and took 1.5 s to
    // come back. The error may grow only as fast as the wire moves.
    const MaterialParams p = loadParams("thesis-table-3.1");
    const SmaModel model(p, SystemKind::Spring);
    std::vector<ExperimentRow> rows;
    SimulatedExperimentOptions o;
    o.seed = 1;
    runSimulatedExperiment(model, loadWaveform("thesis-decaying"), o,
                           [&](const ExperimentRow& r) { rows.push_back(r); });
    est::ManifoldUkf ukf(model, est::EstimatorSettings{});
    double prevErr = 0, worstLateJump = 0;
    for (const ExperimentRow& r : rows) {
        const est::Estimate& e = ukf.step({r.t_s, r.V_sma_V, r.R_meas_ohm});
        const double err = e.delta_mm - r.delta_true_mm;
        // After 40 s the cycles are minor ones that never leave martensite (xi = 1).
        if (r.t_s > 40.0) worstLateJump = std::max(worstLateJump, std::abs(err - prevErr));
        prevErr = err;
    }
    EXPECT_LT(worstLateJump, 0.001);  // measured 4.3e-4
}

TEST(ManifoldUkf, TheBandKeepsTheSpreadATransformationLeftThroughThePassiveStretchAfterIt) {
    // In a passive step every sigma point takes the mean's segment memory, so the cloud's
    // spread of delta falls to its elastic part once the forward transformation ends, while the
    // error in the fractions it left is frozen with them. The band keeps the variance of the
    // transformation's last step until the next one (holdTransformationBand); without it the
    // band at rest fell to a fifth of that (thesis-full, matched, no floor).
    const MaterialParams p = loadParams("thesis-table-3.1");
    const SmaModel model(p, SystemKind::Spring);
    std::vector<ExperimentRow> rows;
    SimulatedExperimentOptions o;
    o.seed = 2;
    runSimulatedExperiment(model, loadWaveform("thesis-full"), o, [&](const ExperimentRow& r) { rows.push_back(r); });
    auto restToExit = [&](bool hold) {
        est::ManifoldPriors pr;
        pr.deltaFloor_mm = 0.0;
        pr.holdTransformationBand = hold;
        est::ManifoldUkf ukf(model, est::EstimatorSettings{}, pr);
        double exitSd = NAN, restMin = INFINITY;
        int lastZone = 0;
        for (const ExperimentRow& r : rows) {
            const est::Estimate& e = ukf.step({r.t_s, r.V_sma_V, r.R_meas_ohm});
            if (e.zone == 2) exitSd = e.delta_sd_mm;
            else if (e.zone == 0 && lastZone != 1 && std::isfinite(exitSd)) restMin = std::min(restMin, e.delta_sd_mm);
            if (e.zone != 0) lastZone = e.zone;
        }
        EXPECT_TRUE(std::isfinite(exitSd) && std::isfinite(restMin)) << "no forward transformation seen";
        return restMin / exitSd;
    };
    EXPECT_GE(restToExit(true), 1.0 - 1e-12);
    EXPECT_LT(restToExit(false), 0.5);
}

TEST(ManifoldUkf, AWireThatStopsHeatingInsideTheReverseStripGoesPassiveAtOnce) {
    // Square 10 s on a wire with h x 1.3: each 5 s of heating ends before the reverse
    // transformation is complete (xi ~ 0.13). The plant classifies the zone at every sub-step
    // (6.2.1): once the net power is negative the wire is passive and its fractions freeze. The
    // filter once settled the mean and its points under the reverse law at the cooler
    // temperature of the first sample after the switch-off (xi 0.131 -> 0.151 at 15.00 s, seed
    // 21): the displacement was ~0.06 mm low until the forward transformation began.
    MaterialParams p = loadParams("thesis-table-3.1");
    const SmaModel filterModel(p, SystemKind::Spring);
    p.convection.scale *= 1.3;
    const SmaModel plant(p, SystemKind::Spring);
    std::vector<ExperimentRow> rows;
    SimulatedExperimentOptions o;
    o.seed = 21;
    runSimulatedExperiment(plant, loadWaveform("square-10s"), o, [&](const ExperimentRow& r) { rows.push_back(r); });
    est::ManifoldUkf ukf(filterModel, est::EstimatorSettings{});
    double xiHeating = NAN, worstRise = 0, worstErr = 0;
    int passiveAfterSwitchOff = 0, lastZone = 0;
    for (const ExperimentRow& r : rows) {
        const est::Estimate& e = ukf.step({r.t_s, r.V_sma_V, r.R_meas_ohm});
        if (r.zone_true == 1) xiHeating = e.xi;
        // The passive stretch between a switch-off inside the strip and the forward onset.
        if (r.zone_true == 0 && lastZone == 1 && r.xi_true > 0.05) {
            ++passiveAfterSwitchOff;
            worstRise = std::max(worstRise, e.xi - xiHeating);
            worstErr = std::max(worstErr, std::abs(e.delta_mm - r.delta_true_mm));
        }
        if (r.zone_true != 0) lastZone = r.zone_true;
    }
    ASSERT_GE(passiveAfterSwitchOff, 3) << "no switch-off inside the reverse strip";
    EXPECT_LT(worstRise, 0.002);  // measured 0 (was 0.020: the reverse law at the cooler temperature)
    EXPECT_LT(worstErr, 0.03);    // measured 0.019 mm (was 0.073)
}

TEST(ManifoldUkf, TheSetsWireOnANoiseFreeSquareWaveTeachesTheNominalFilterNoStiffnessError) {
    // The nominal hypothesis (selfsense's N) on the set's own wire, R without noise, square-10s:
    // whatever it learns is the filter's model against the plant's. Its heat balance once put a
    // quarter less Joule energy into each switching interval than the plant (the midpoint rule at
    // the ramp's mid voltage), integrated a point that entered a strip during an interval as passive
    // to the end, and froze the forward exit's xiS up to a sample past the Mf line; N explained the
    // R that left by a stiffness: selfsense on that record learned Ks x 0.9961 and R_s +0.0009 ohm,
    // 0.0052 mm RMSE; now ln Ks 0.00031, R_s -0.00003 ohm, 0.00079 mm (N alone, measured here)
    // (docs/decisions.md, entry 77).
    const SmaModel model(loadParams("thesis-table-3.1"), SystemKind::Spring);
    std::vector<ExperimentRow> rows;
    SimulatedExperimentOptions o;
    o.noiseR_ohm = 0.0;
    runSimulatedExperiment(model, loadWaveform("square-10s"), o, [&](const ExperimentRow& r) { rows.push_back(r); });
    est::ManifoldUkf ukf(model, est::EstimatorSettings{}, est::SelfsenseOptions{}.nominal);
    double se = 0, lnKs = NAN, Rs = NAN;
    for (const ExperimentRow& r : rows) {
        const est::Estimate& e = ukf.step({r.t_s, r.V_sma_V, r.R_meas_ohm});
        se += (e.delta_mm - r.delta_true_mm) * (e.delta_mm - r.delta_true_mm);
        lnKs = std::log(e.params[4]);
        Rs = e.params[3];
    }
    const double rmse = std::sqrt(se / double(rows.size()));
    std::printf("nominal filter, noise-free square-10s: ln Ks %.5f, R_s %.5f ohm, RMSE %.5f mm\n", lnKs, Rs, rmse);
    EXPECT_LT(std::abs(lnKs), 5e-4);
    EXPECT_LT(std::abs(Rs), 2e-4);
    EXPECT_LT(rmse, 0.0015);
}

} // namespace
