// One selfsense hypothesis, ManifoldUkf: its stress solve must land on the constitutive
// manifold (the invariant C of B.1 integrated, fixed by the initial state) in the passive
// zone, where the spring's shortcut takes a single Newton step, in a transformation strip
// and with the beam, whose strain is not affine in sigma.
#include <gtest/gtest.h>

#include <cmath>

#include "estimators/manifold_ukf.h"
#include "model/material_params.h"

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
        EXPECT_NEAR(invariantResidual(model, T, s, Transformation::Passive, w0.mem), 0.0, 1e-6)
            << "passive, guess " << guess;
    }
    // Inside the reverse strip: between As and Af in the material's frame at that stress.
    const double T = 0.5 * (m.As + m.Af) + w0.sigma / m.CA;
    const double s = ukf.sigmaOnManifold(T, {}, Transformation::Reverse, w0.mem, w0.sigma);
    EXPECT_NEAR(invariantResidual(model, T, s, Transformation::Reverse, w0.mem), 0.0, 1e-4);
    const PhaseFractions f = model.fractions(T, s, Transformation::Reverse, w0.mem);
    EXPECT_LT(f.xi, w0.xi);  // the point really is transforming
}

TEST(ManifoldUkf, StressSolveLandsOnTheManifoldWithTheSpring) { expectOnManifold(SystemKind::Spring); }

TEST(ManifoldUkf, StressSolveLandsOnTheManifoldWithTheBeam) { expectOnManifold(SystemKind::Beam); }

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
        EXPECT_NEAR(model.invariantC(T, s, f.xi, f.xiS, a) - C0, 0.0, 1e-3) << "guess " << guess;
        if (guess == own) {
            EXPECT_NEAR(s, own, 0.1);
        }
    }
}

} // namespace
