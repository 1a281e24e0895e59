// The deviations selfsense learns (ModelAdjust: h scale, Cv scale, transformation-temperature
// shift, series resistance, bias stiffness scale) must describe the same wire as a parameter
// set edited by the same amount: a hypothesis told the truth has to reproduce the plant. The
// plant runs the edited set with no adjustment; the "told" model runs the nominal set with the
// adjustment, through the same step (beginStep, RK4 on rates, commitFractions). A mismatch in
// any term (the beam's heating/cooling switch once ignored the h scale) shows as a trajectory
// that drifts away.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "model/material_params.h"
#include "model/sma_model.h"
#include "test_profiles.h"

using namespace sma;

namespace {

struct Deviation {
    std::string name;
    double h = 1, cv = 1, dT = 0, Rs = 0, stiff = 1;
};

MaterialParams edited(MaterialParams p, const Deviation& d, SystemKind system) {
    if (system == SystemKind::Beam) p.beam.convection->scale *= d.h;
    else p.convection.scale *= d.h;
    p.material.Cva *= d.cv;
    p.material.Cvm *= d.cv;
    p.material.As += d.dT;
    p.material.Af += d.dT;
    p.material.Ms += d.dT;
    p.material.Mf += d.dT;
    p.R_series_ohm += d.Rs;
    if (system == SystemKind::Beam) p.beam.geometry.EI_Nmm2 *= d.stiff;
    else p.spring.Ks_N_per_mm *= d.stiff;
    return p;
}

// One RK4 sub-step with frozen status and memory (the plant simulator's scheme), with adj.
void substep(const SmaModel& m, WireState& s, double h, double Va, double Vb, const ModelAdjust& adj) {
    m.beginStep(s, Va, adj);
    const Transformation st = s.status;
    const PhaseMemory mem = s.mem;
    const double Vm = 0.5 * (Va + Vb), T0 = s.T, S0 = s.sigma;
    const ModelRates k1 = m.rates(T0, S0, st, mem, Va, adj);
    const ModelRates k2 = m.rates(T0 + 0.5 * h * k1.dT, S0 + 0.5 * h * k1.dsigma, st, mem, Vm, adj);
    const ModelRates k3 = m.rates(T0 + 0.5 * h * k2.dT, S0 + 0.5 * h * k2.dsigma, st, mem, Vm, adj);
    const ModelRates k4 = m.rates(T0 + h * k3.dT, S0 + h * k3.dsigma, st, mem, Vb, adj);
    s.T = T0 + h / 6.0 * (k1.dT + 2 * k2.dT + 2 * k3.dT + k4.dT);
    s.sigma = S0 + h / 6.0 * (k1.dsigma + 2 * k2.dsigma + 2 * k3.dsigma + k4.dsigma);
    m.commitFractions(s, adj);
}

struct Gap {
    double T = 0, sigma = 0, R = 0, delta = 0;
};

// Largest differences between the edited plant and the told model over a profile.
Gap compare(SystemKind system, const Deviation& d, double (*V)(double), double duration_s) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    const SmaModel plant(edited(nominal, d, system), system), told(nominal, system);
    ModelAdjust adj;
    adj.hScale = d.h;
    adj.cvScale = d.cv;
    adj.dTtr_C = d.dT;
    adj.Rseries_ohm = d.Rs;
    adj.stiffScale = d.stiff;
    const ModelAdjust none;
    WireState a = plant.initialState(), b = told.initialState();
    const double a0 = plant.displacementAbs(a.sigma), b0 = told.displacementAbs(b.sigma, adj);
    Gap g;
    const double h = 1e-3;
    const int n = static_cast<int>(std::lround(duration_s / h));
    for (int i = 0; i < n; ++i) {
        const double Va = V(i * h), Vb = V((i + 1) * h);
        substep(plant, a, h, Va, Vb, none);
        substep(told, b, h, Va, Vb, adj);
        g.T = std::max(g.T, std::abs(a.T - b.T));
        g.sigma = std::max(g.sigma, std::abs(a.sigma - b.sigma));
        g.R = std::max(g.R, std::abs(plant.measuredResistanceAt(a.T, a.sigma, a.status, a.mem) -
                                     told.measuredResistanceAt(b.T, b.sigma, b.status, b.mem, adj)));
        g.delta = std::max(g.delta, std::abs((plant.displacementAbs(a.sigma) - a0) -
                                             (told.displacementAbs(b.sigma, adj) - b0)));
    }
    return g;
}

const Deviation kDeviations[] = {
    {"h x 1.3", 1.3}, {"h x 0.9", 0.9},       {"Cv x 0.9", 1, 0.9},
    {"+5 C", 1, 1, 5}, {"R_s 0.2 ohm", 1, 1, 0, 0.2}, {"stiffness x 1.05", 1, 1, 0, 0, 1.05},
    {"all together", 0.9, 0.9, 5, 0.2, 1.05},
};

void expectSameWire(SystemKind system, double (*V)(double), double duration_s) {
    for (const auto& d : kDeviations) {
        const Gap g = compare(system, d, V, duration_s);
        // Round-off only (the shift is applied as T - dT instead of to the four temperatures):
        // a term the adjustment misses shows as degrees and tenths of a millimetre.
        EXPECT_LT(g.T, 1e-3) << d.name;
        EXPECT_LT(g.sigma, 1e-2) << d.name;
        EXPECT_LT(g.R, 1e-5) << d.name;
        EXPECT_LT(g.delta, 1e-3) << d.name;
    }
}

} // namespace

TEST(ModelAdjust, EachLearnedDeviationIsTheSameWireAsTheEditedSetOnTheSpring) {
    expectSameWire(SystemKind::Spring, profiles::thesisFull, 30.0);
}

TEST(ModelAdjust, EachLearnedDeviationIsTheSameWireAsTheEditedSetOnTheBeam) {
    expectSameWire(SystemKind::Beam, profiles::thesisFull, 30.0);
}

TEST(ModelAdjust, EachLearnedDeviationIsTheSameWireAsTheEditedSetOnAPartialCycle) {
    expectSameWire(SystemKind::Spring, profiles::thesisPartial, 80.0);
    expectSameWire(SystemKind::Beam, profiles::thesisPartial, 80.0);
}
