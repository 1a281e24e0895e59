#include <gtest/gtest.h>

#include <cmath>

#include "model/material_params.h"
#include "model/phase_kinetics.h"

using namespace sma;

namespace {
struct Fd { double dxi_ds, dxi_dT, dxs_ds, dxs_dT; };
Fd finiteDiff(const PhaseKinetics& k, Transformation st, const PhaseMemory& m, double T, double s) {
    const double hT = 1e-5, hS = 1e-4;
    auto f = [&](double t, double sg) { return k.evaluate(st, m, t, sg); };
    auto a = f(T, s + hS), b = f(T, s - hS), c = f(T + hT, s), d = f(T - hT, s);
    return {(a.xi - b.xi) / (2 * hS), (c.xi - d.xi) / (2 * hT), (a.xiS - b.xiS) / (2 * hS),
            (c.xiS - d.xiS) / (2 * hT)};
}
} // namespace

TEST(PhaseKinetics, PsiAreTheExactDerivativesOfTheClosedForms) {
    const SmaMaterial m = loadParams("thesis-table-3.1").material;
    PhaseKinetics k(m);
    // Reverse segment starting on the As line at 80 MPa, fully martensitic.
    PhaseMemory rev{80.0, 60.0 + 80.0 / 12.0, 1.0, 0.71, 0};
    // Forward segment starting on the Ms line at 150 MPa, austenitic.
    PhaseMemory fwd{150.0, 58.0 + 15.0, 0.0, 0.0, 0};
    // Forward minor-loop segment starting mid-zone.
    PhaseMemory fwd2{110.0, 62.0, 0.4, 0.3, 0};
    struct Case { Transformation st; PhaseMemory m; double T, s; } cases[] = {
        {Transformation::Reverse, rev, 72.0, 95.0}, {Transformation::Reverse, rev, 78.0, 120.0},
        {Transformation::Forward, fwd, 66.0, 140.0}, {Transformation::Forward, fwd, 58.0, 110.0},
        {Transformation::Forward, fwd2, 57.0, 100.0}, {Transformation::Forward, fwd2, 55.0, 80.0}};
    for (const auto& c : cases) {
        auto f = k.evaluate(c.st, c.m, c.T, c.s);
        ASSERT_GT(f.Z, 0.0);
        ASSERT_LT(f.Z, 1.0);
        Fd d = finiteDiff(k, c.st, c.m, c.T, c.s);
        EXPECT_NEAR(f.psi1, d.dxi_ds, 1e-6);
        EXPECT_NEAR(f.psi2, d.dxi_dT, 1e-6);
        EXPECT_NEAR(f.psi3, d.dxs_ds, 1e-6);
        EXPECT_NEAR(f.psi4, d.dxs_dT, 1e-6);
    }
}

TEST(PhaseKinetics, SignsMatchThePhysics) {
    const SmaMaterial m = loadParams("thesis-table-3.1").material;
    PhaseKinetics k(m);
    PhaseMemory rev{80.0, 60.0 + 80.0 / 12.0, 1.0, 0.71, 0};
    auto r = k.reverse(rev, 72.0, 95.0);
    EXPECT_LT(r.psi2, 0.0);  // heating removes martensite
    EXPECT_GT(r.psi1, 0.0);  // stress stabilises it (3.64)
    PhaseMemory fwd{150.0, 73.0, 0.0, 0.0, 0};
    auto f = k.forward(fwd, 66.0, 140.0);
    EXPECT_LT(f.psi2, 0.0);  // cooling forms martensite (3.60's psi2 < 0)
    EXPECT_GT(f.psi1, 0.0);
}

TEST(PhaseKinetics, SegmentStartsAtItsMemoryAndEndsAtTheFinishLine) {
    const SmaMaterial m = loadParams("thesis-table-3.1").material;
    PhaseKinetics k(m);
    PhaseMemory rev{100.0, 60.0 + 100.0 / 12.0, 0.8, 0.6, 0};
    auto a = k.reverse(rev, rev.T_j, rev.sigma_j);
    EXPECT_NEAR(a.xi, 0.8, 1e-12);
    EXPECT_NEAR(a.xiS, 0.6, 1e-12);
    auto b = k.reverse(rev, 75.0 + 100.0 / 12.0, 100.0);  // on the Af line
    EXPECT_NEAR(b.xi, 0.0, 1e-12);
    EXPECT_NEAR(b.xiS, 0.0, 1e-12);
    PhaseMemory fwd{120.0, 58.0 + 12.0, 0.1, 0.05, 0};
    auto c = k.forward(fwd, 45.0 + 12.0, 120.0);  // on the Mf line
    EXPECT_NEAR(c.xi, 1.0, 1e-12);
    EXPECT_NEAR(c.xiS, k.xiPrime(120.0), 1e-12);
}

TEST(PhaseKinetics, DegenerateSegmentsDoNotDivideByZero) {
    const SmaMaterial m = loadParams("thesis-table-3.1").material;
    PhaseKinetics k(m);
    // Base points exactly on the finish lines: zero-width segments.
    PhaseMemory revDone{60.0, 75.0 + 5.0, 0.3, 0.2, 0};
    PhaseMemory fwdDone{50.0, 45.0 + 5.0, 0.7, 0.6, 0};
    for (auto f : {k.reverse(revDone, 81.0, 60.0), k.forward(fwdDone, 49.0, 50.0)}) {
        EXPECT_TRUE(std::isfinite(f.xi) && std::isfinite(f.xiS) && std::isfinite(f.psi1) &&
                    std::isfinite(f.psi2) && std::isfinite(f.psi3) && std::isfinite(f.psi4));
    }
}

TEST(PhaseKinetics, CentredXiPrimeMapsTheDetwinningRangeOntoZeroToOne) {
    PhaseKinetics k(loadParams("thesis-table-3.1").material);
    EXPECT_NEAR(k.xiPrime(85.0), 0.5, 1e-12);          // midpoint of [70, 100]
    EXPECT_LT(k.xiPrime(70.0), 0.002);                  // 1/2 (1 + tanh(-pi))
    EXPECT_GT(k.xiPrime(100.0), 0.998);
}
