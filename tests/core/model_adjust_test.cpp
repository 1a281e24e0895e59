// The deviations selfsense learns (ModelAdjust: h scale, Cv scale, transformation-temperature
// shift, series resistance, bias stiffness scale) must describe the same wire as the parameter
// set moved by the same amount (deviated(), what the simulated rig plays and what an edited copy
// of a builtin is): a hypothesis told the truth has to reproduce the plant. One plant runs the
// moved set, the other the nominal set with the adjustment, through the same integrator. A
// term the adjustment misses (the beam's heating/cooling switch once ignored the h scale)
// shows as a trajectory that drifts away.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "model/material_params.h"
#include "model/wire_deviation.h"
#include "sim/plant_simulator.h"
#include "test_profiles.h"

using namespace sma;

namespace {

struct Gap {
    double T = 0, sigma = 0, R = 0, delta = 0;
};

// Largest differences between the moved set and the adjusted model over a profile.
Gap compare(SystemKind system, const ModelAdjust& d, double (*V)(double), double duration_s) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    PlantSimulator moved(SmaModel(deviated(nominal, system, d), system)), told(SmaModel(nominal, system), 1e-3, d);
    Gap g;
    const double dt = 0.01;
    for (double t = 0; t < duration_s; t += dt) {
        moved.advance(dt, V(t), V(t + dt));
        told.advance(dt, V(t), V(t + dt));
        const PlantSample a = moved.sample(), b = told.sample();
        g.T = std::max(g.T, std::abs(a.T - b.T));
        g.sigma = std::max(g.sigma, std::abs(a.sigma - b.sigma));
        g.R = std::max(g.R, std::abs(a.R_ohm - b.R_ohm));
        g.delta = std::max(g.delta, std::abs(a.delta_mm - b.delta_mm));
    }
    return g;
}

ModelAdjust adjust(double h, double cv, double dT, double Rs, double stiff) {
    ModelAdjust a;
    a.hScale = h;
    a.cvScale = cv;
    a.dTtr_C = dT;
    a.Rseries_ohm = Rs;
    a.stiffScale = stiff;
    return a;
}

void expectSameWire(SystemKind system, double (*V)(double), double duration_s) {
    const ModelAdjust cases[] = {adjust(1.3, 1, 0, 0, 1), adjust(0.9, 1, 0, 0, 1),    adjust(1, 0.9, 0, 0, 1),
                                 adjust(1, 1, 5, 0, 1),   adjust(1, 1, 0, 0.2, 1),    adjust(1, 1, 0, 0, 1.05),
                                 adjust(0.9, 0.9, 5, 0.2, 1.05)};
    for (const auto& d : cases) {
        const Gap g = compare(system, d, V, duration_s);
        // Round-off only (the shift is applied as T - dT instead of to the four temperatures):
        // a term the adjustment misses shows as degrees and tenths of a millimetre.
        EXPECT_LT(g.T, 1e-3) << describeDeviation(d);
        EXPECT_LT(g.sigma, 1e-2) << describeDeviation(d);
        EXPECT_LT(g.R, 1e-5) << describeDeviation(d);
        EXPECT_LT(g.delta, 1e-3) << describeDeviation(d);
    }
}

} // namespace

TEST(ModelAdjust, EachLearnedDeviationIsTheSameWireAsTheMovedSetOnTheSpring) {
    expectSameWire(SystemKind::Spring, profiles::thesisFull, 30.0);
}

TEST(ModelAdjust, EachLearnedDeviationIsTheSameWireAsTheMovedSetOnTheBeam) {
    expectSameWire(SystemKind::Beam, profiles::thesisFull, 30.0);
}

TEST(ModelAdjust, EachLearnedDeviationIsTheSameWireAsTheMovedSetOnAPartialCycle) {
    expectSameWire(SystemKind::Spring, profiles::thesisPartial, 80.0);
    expectSameWire(SystemKind::Beam, profiles::thesisPartial, 80.0);
}
