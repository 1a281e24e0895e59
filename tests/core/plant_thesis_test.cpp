// Reproduces the thesis's simulated scenarios (sections 3.6.1.3-3.6.1.4) with the linear
// spring and the Table 3.1 set, initial state sigma0 80 MPa, T0 26 °C, xi0 1, xiS0 0.71.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "model/material_params.h"
#include "sim/plant_simulator.h"
#include "test_profiles.h"

using namespace sma;
using sma::profiles::thesisFull;
using sma::profiles::thesisPartial;

namespace {
std::vector<PlantSample> run(const MaterialParams& p, double (*V)(double), double duration, double h = 1e-3,
                             double dt = 0.01) {
    PlantSimulator sim(SmaModel(p, SystemKind::Spring), h);
    return simulatePlant(sim, V, duration, dt);
}
double maxOf(const std::vector<PlantSample>& v, double PlantSample::*f) {
    double m = -1e300;
    for (const auto& s : v) m = std::max(m, s.*f);
    return m;
}
} // namespace

TEST(PlantThesisFull, PeakStressAndTemperatureMatchTable32) {
    auto out = run(loadParams("thesis-table-3.1"), thesisFull, 30.0);
    EXPECT_NEAR(maxOf(out, &PlantSample::sigma), 155.4, 0.01 * 155.4);
    EXPECT_NEAR(maxOf(out, &PlantSample::T), 111.8, 1.5);
}

TEST(PlantThesisFull, ResidualStressAfterCoolingStaysNonZero) {
    // Thesis: ~89 MPa; the consistent equation set with the centred xi' gives ~84 MPa
    // (docs/thesis-errata.md slip 3): detwinned martensite keeps the spring stretched.
    auto out = run(loadParams("thesis-table-3.1"), thesisFull, 30.0);
    EXPECT_NEAR(out.back().T, 26.0, 0.1);
    EXPECT_GE(out.back().sigma, 80.0);
    EXPECT_LE(out.back().sigma, 92.0);
    EXPECT_NEAR(out.back().xi, 1.0, 1e-6);
    EXPECT_LT(out.back().xiS, 0.71);  // xiS does not return to its initial value (Fig. 3.7e)
}

TEST(PlantThesisFull, ConstitutiveInvariantStaysConstant) {
    auto out = run(loadParams("thesis-table-3.1"), thesisFull, 30.0);
    double lo = 1e9, hi = -1e9;
    for (const auto& s : out) {
        lo = std::min(lo, s.C_MPa);
        hi = std::max(hi, s.C_MPa);
    }
    EXPECT_LT(hi - lo, 7e-4);  // measured 3.4e-4
}

TEST(PlantThesisFull, ResistanceIsFlatFallsFlatAndRisesAsFig36b) {
    auto out = run(loadParams("thesis-table-3.1"), thesisFull, 30.0);
    size_t firstRev = 0;
    while (firstRev < out.size() && out[firstRev].status != Transformation::Reverse) ++firstRev;
    ASSERT_LT(firstRev, out.size());
    EXPECT_NEAR(out[firstRev].t_s, 5.8, 0.3);  // docs/thesis-errata.md: reverse starts at ~5.8 s
    for (size_t i = 0; i < firstRev; ++i) EXPECT_NEAR(out[i].R_ohm, out[0].R_ohm, 0.02) << out[i].t_s;
    size_t i = firstRev;
    for (; i + 1 < out.size() && out[i + 1].status == Transformation::Reverse; ++i)
        EXPECT_LE(out[i + 1].R_ohm, out[i].R_ohm + 1e-9) << out[i].t_s;
    const double Rmin = out[i].R_ohm;
    EXPECT_LT(Rmin, out[0].R_ohm - 2.0);  // 18 % lower austenite resistivity (3.2)
    // Austenite plateau while hot.
    for (const auto& s : out)
        if (s.t_s > 10.5 && s.t_s < 12.0) {
            EXPECT_NEAR(s.R_ohm, Rmin, 0.008);  // worst measured 0.004
        }
    // Rises back on cooling.
    EXPECT_GT(out.back().R_ohm, Rmin + 2.0);
}

TEST(PlantThesisFull, HalvingTheSubstepChangesPeakStressByLessThanPointOnePercent) {
    auto p = loadParams("thesis-table-3.1");
    double a = maxOf(run(p, thesisFull, 30.0, 1e-3), &PlantSample::sigma);
    double b = maxOf(run(p, thesisFull, 30.0, 5e-4), &PlantSample::sigma);
    double c = maxOf(run(p, thesisFull, 30.0, 1e-2), &PlantSample::sigma);
    EXPECT_LT(std::abs(a - b) / b, 1e-7);  // measured 1.4e-8
    EXPECT_LT(std::abs(c - b) / b, 1e-4);  // even 10 ms sub-steps converge (measured 4.4e-5)
}

TEST(PlantThesisPartial, SteadyTemperaturesMatchSection3614) {
    auto out = run(loadParams("thesis-table-3.1"), thesisPartial, 80.0);
    auto at = [&](double t) { return out[static_cast<size_t>(std::lround(t / 0.01))]; };
    // Measured 0.028, 0.021 and 0.028 degC above the section's figures; bounds about 2x that.
    EXPECT_NEAR(at(19.99).T, 111.15, 0.06);
    EXPECT_NEAR(at(39.99).T, 56.0, 0.05);
    EXPECT_NEAR(at(59.99).T, 111.15, 0.06);
}

TEST(PlantThesisPartial, HoldAtThreePointNineVoltsLeavesAMinorLoop) {
    PlantSimulator sim(SmaModel(loadParams("thesis-table-3.1"), SystemKind::Spring), 1e-3);
    auto out = simulatePlant(sim, thesisPartial, 80.0, 0.01);
    auto at = [&](double t) { return out[static_cast<size_t>(std::lround(t / 0.01))]; };
    // Forward transformation is incomplete at 3.9 V...
    EXPECT_GT(at(39.99).xi, 0.3);
    EXPECT_LT(at(39.99).xi, 0.99);
    // ...so reheating starts a reverse segment from a partly martensitic base point.
    size_t k = static_cast<size_t>(40.0 / 0.01);
    while (k < out.size() && out[k].status != Transformation::Reverse) ++k;
    ASSERT_LT(k, out.size());
    EXPECT_LT(out[k].t_s, 45.0);
    EXPECT_LT(out[k].xi, 0.99);
    EXPECT_GT(out[k].xi, 0.3);
    // Fractions are continuous across the switch.
    EXPECT_NEAR(out[k].xi, out[k - 1].xi, 0.01);
}

TEST(PlantHeatBalance, SteadyStateBalancesJouleHeatAndConvectionForEveryModel) {
    auto base = loadParams("thesis-table-3.1");
    std::vector<ConvectionParams> models(3);
    models[0] = base.convection;
    models[1].model = ConvectionModel::LinearAlpha;
    models[1].h0 = 2.3e-4;
    models[1].alpha1 = 5e-3;
    models[2].model = ConvectionModel::HeatingCooling;
    models[2].heating = {2.716e-4, 9.407e-7, 6.9841e-9};
    models[2].cooling = {2.15e-4, 1.215e-6, 6.62e-9};
    for (const auto& c : models) {
        auto p = base;
        p.convection = c;
        SmaModel m(p, SystemKind::Spring);
        PlantSimulator sim(m, 1e-3);
        sim.advance(20.0, 6.0);
        auto s = sim.sample();
        const double joule = 36.0 / s.R_ohm;
        const double loss = m.heat().h(s.T, true) * m.surface_mm2() * (s.T - p.T_amb_C);
        EXPECT_NEAR(joule, loss, 1e-6 * joule) << static_cast<int>(c.model);
        EXPECT_GT(s.T, 80.0);
    }
}

TEST(PlantElectrical, SeriesResistanceAddsToTheMeasurementAndTakesItsShareOfHeat) {
    auto p = loadParams("thesis-table-3.1");
    auto q = p;
    q.R_series_ohm = 0.2;
    PlantSimulator a(SmaModel(p, SystemKind::Spring)), b(SmaModel(q, SystemKind::Spring));
    EXPECT_NEAR(b.sample().R_ohm - a.sample().R_ohm, 0.2, 1e-12);
    a.advance(15.0, 7.0);
    b.advance(15.0, 7.0);
    EXPECT_LT(b.sample().T, a.sample().T);
}

TEST(PlantElectrical, ModifiedResistivityIsContinuousAndRisesFasterOnCooling) {
    auto p = loadParams("thesis-table-3.1");
    p.resistivity = ResistivityModel::Modified;
    auto out = run(p, thesisFull, 30.0);
    auto mix = run(loadParams("thesis-table-3.1"), thesisFull, 30.0);
    for (size_t i = 1; i < out.size(); ++i) EXPECT_LT(std::abs(out[i].R_ohm - out[i - 1].R_ohm), 0.05) << out[i].t_s;
    // Early in the forward transformation the exponential law (6.35) is above the mixture.
    size_t k = 0;
    while (k < out.size() && !(out[k].status == Transformation::Forward && out[k].xi > 0.2)) ++k;
    ASSERT_LT(k, out.size());
    const double rhoMix = mix[k].R_ohm;  // same state trajectory: resistivity does not feed back much
    EXPECT_GT(out[k].R_ohm, rhoMix);
}

// An estimator learns h as a scale applied outside the convection model (ModelAdjust::hScale);
// the plant of an "h x 1.3" case carries it inside (ConvectionParams::scale). Both must give the
// same heat balance, including the heating/cooling switch of the beam's model (4.3): with the
// switch blind to hScale, a learned x1.3 kept the heating set during part of the cooling and the
// estimate ran several degrees cold.
TEST(PlantHeatBalance, AnHScaleOutsideTheConvectionModelGivesTheSameNetPowerAsOneInside) {
    auto inside = loadParams("thesis-table-3.1");
    ASSERT_TRUE(inside.beam.convection.has_value());
    inside.beam.convection->scale = 1.3;
    const auto outside = loadParams("thesis-table-3.1");
    const SmaModel a(inside, SystemKind::Beam), b(outside, SystemKind::Beam);
    ModelAdjust adj;
    adj.hScale = 1.3;
    const double Rw = 20.0;  // ohm, about the thesis wire's
    int switchesBetween = 0;
    for (double T = 30.0; T <= 250.0; T += 5.0)
        for (double V = 0.0; V <= 10.0; V += 0.25) {
            const double pa = a.netPower(T, Rw, V), pb = b.netPower(T, Rw, V, adj);
            ASSERT_NEAR(pa, pb, 1e-9 * std::max(1.0, std::abs(pa))) << "T " << T << " V " << V;
            // The points where a switch blind to hScale would weigh the sets differently are
            // the ones that test anything.
            if (std::abs(a.heat().heatingWeight(T, V * V / Rw, a.surface_mm2()) -
                         b.heat().heatingWeight(T, V * V / Rw, b.surface_mm2())) > 0.01)
                ++switchesBetween;
        }
    EXPECT_GT(switchesBetween, 0);
}

// The beam's two convection sets (4.3) meet without a jump: a wire cooling onto a lower hold
// settles where the cooling set's loss equals the Joule power, and a hard switch there made
// the rates discontinuous under the thesis EKFs' finite-difference Jacobians. The blend keeps
// the net power continuous and its slope bounded, the hot steady state on the heating set,
// and cooling without power on the cooling set.
TEST(PlantHeatBalance, TheBeamsHeatingAndCoolingSetsMeetWithoutAJump) {
    const auto p = loadParams("thesis-table-3.1");
    const SmaModel m(p, SystemKind::Beam);
    const HeatTransfer& heat = m.heat();
    const double A = m.surface_mm2(), Tamb = p.T_amb_C;
    for (double T = 40.0; T <= 250.0; T += 10.0) {
        const double lossCool = heat.h(T, false) * A * (T - Tamb), lossHeat = heat.h(T, true) * A * (T - Tamb);
        ASSERT_GT(lossHeat, lossCool);  // Table 4.1: h_heat > h_cool
        EXPECT_DOUBLE_EQ(heat.heatingWeight(T, 0.0, A), 0.0);         // cooling without power
        EXPECT_DOUBLE_EQ(heat.heatingWeight(T, lossHeat, A), 1.0);    // the hot steady state
        EXPECT_DOUBLE_EQ(heat.heatingWeight(T, 2.0 * lossHeat, A), 1.0);
        // Net power across the meeting point: continuous, with a slope in joule of at most
        // 1 + 1.5 (the smoothstep's steepest slope over a blend as wide as the sets' gap); a
        // jump would show as (lossHeat - lossCool) / step, ~5e4 here.
        const double step = 1e-6 * lossCool;
        double worst = 0;
        for (double j = 0.8 * lossCool; j <= lossHeat * 1.05; j += 0.01 * lossCool) {
            const double n0 = j - heat.hEffective(T, j, A) * A * (T - Tamb);
            const double n1 = (j + step) - heat.hEffective(T, j + step, A) * A * (T - Tamb);
            worst = std::max(worst, std::abs(n1 - n0) / step);
        }
        EXPECT_LT(worst, 2.6) << T;
        // Under power the net power is negative everywhere between the two sets' balances:
        // nothing stops between them, so the wire ends on the heating set's steady state.
        for (double j = lossCool * 1.0001; j < lossHeat * 0.9999; j += 0.01 * (lossHeat - lossCool))
            EXPECT_LT(j - heat.hEffective(T, j, A) * A * (T - Tamb), 0.0) << T << " " << j;
    }
}
