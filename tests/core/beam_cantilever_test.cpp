// CantileverBeam: the tabulated Psi(sigma) (3.33/3.34) and Upsilon(sigma) (3.37) of the beam rig.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "bias/cantilever_beam.h"
#include "bias/cantilever_beam_linear.h"

namespace sma {
namespace {

constexpr double kDiameter = 0.125; // mm
constexpr double kPrestrain = 0.033;

const CantileverBeam& thesisBeam() {
    static const CantileverBeam beam(BeamGeometry{}, kDiameter, kPrestrain);
    return beam;
}

TEST(CantileverBeam, DescribesItselfAndItsWire) {
    const CantileverBeam& b = thesisBeam();
    EXPECT_EQ(b.name(), "beam");
    EXPECT_DOUBLE_EQ(b.wireArea_mm2(), std::numbers::pi * kDiameter * kDiameter / 4.0);
    EXPECT_DOUBLE_EQ(b.wireLength_mm(), 90.0);
    EXPECT_DOUBLE_EQ(b.unstretchedLength_mm(), 90.0 / 1.033); // slip 20: L0 of 3.44
    EXPECT_NEAR(b.buckleLoad_N(), 3.3686, 1e-3);
    EXPECT_NEAR(b.buckleStress_MPa(), 274.5, 0.1);
    EXPECT_NEAR(b.tableLimit_MPa(), 0.97 * b.buckleStress_MPa(), 1e-9);
    EXPECT_LE(b.tableStep_MPa(), 0.25);
}

TEST(CantileverBeam, UnloadedWireHasThePrestrainAndNoDeflection) {
    EXPECT_DOUBLE_EQ(thesisBeam().strain(0.0), kPrestrain);
    EXPECT_EQ(thesisBeam().displacement_mm(0.0), 0.0);
}

TEST(CantileverBeam, StrainSlopeAtZeroLoadIsTheOffsetFormula) {
    // d eps / d sigma = -(1 + eps0) A e^2 / EI ~ -1.834e-5 per MPa (docs/thesis-errata.md).
    const CantileverBeam& b = thesisBeam();
    const double expected = zeroLoadStrainSlope_perMPa(b.geometry(), b.wireArea_mm2(), kPrestrain);
    EXPECT_NEAR(expected, -1.834e-5, 0.001e-5);
    EXPECT_NEAR(b.dStrainDSigma(0.0) / expected, 1.0, 1e-9);
}

TEST(CantileverBeam, TableMatchesDirectSolvesBetweenGridPoints) {
    const CantileverBeam& b = thesisBeam();
    const double A = b.wireArea_mm2(), scale = (1.0 + kPrestrain) / 90.0;
    for (double u = 0.137; u < b.tableLimit_MPa(); u += 3.71) { // never on a grid point
        const ElasticaSolution s = b.solve(u);
        const double eps = s.wireLength_mm * scale - 1.0;
        EXPECT_NEAR(b.displacement_mm(u) / s.tipY_mm, 1.0, 1e-6) << "sigma = " << u;
        // Relative to the strain change, not to the strain (which is ~eps0 and would hide errors).
        EXPECT_NEAR((b.strain(u) - kPrestrain) / (eps - kPrestrain), 1.0, 1e-6) << "sigma = " << u;
        EXPECT_NEAR(b.dStrainDSigma(u) / (s.dWireLength_dF * scale * A), 1.0, 1e-5) << "sigma = " << u;
        EXPECT_NEAR(b.dDisplacementDSigma(u) / (s.dTipY_dF * A), 1.0, 1e-5) << "sigma = " << u;
    }
}

// The table the filters evaluate (TabulatedCurve: cubic Hermite pieces in the power basis) against
// the exact elastica solved at that stress, inside every 5th piece of the whole tabulated range
// (midpoints, where a Hermite piece is worst, and quarter points). The bounds pinned here are the
// accuracy docs/decisions.md states (entry 17), about 5x what was measured (1.4e-12, 3.2e-10 mm, 2.1e-8 and
// 1.2e-8): strain within 1e-11 (absolute), tip within 2e-9 mm, both slopes within 1e-7 relative,
// over 0 .. 97 % of the buckling stress.
TEST(CantileverBeam, TableLookupMatchesTheExactSolverInsideEveryPiece) {
    const CantileverBeam& b = thesisBeam();
    const double A = b.wireArea_mm2(), scale = (1.0 + kPrestrain) / 90.0, h = b.tableStep_MPa();
    const int n = static_cast<int>(std::lround(b.tableLimit_MPa() / h));
    double worstStrain = 0, worstTip = 0, worstDStrain = 0, worstDTip = 0;
    for (int i = 0; i < n; i += 5) {
        for (double t : {0.25, 0.5}) {
            const double u = (i + t) * h;
            const ElasticaSolution s = b.solve(u);
            double dStrain = 0;
            const double eps = b.strainWithSlope(u, dStrain);
            worstStrain = std::max(worstStrain, std::abs(eps - (s.wireLength_mm * scale - 1.0)));
            worstTip = std::max(worstTip, std::abs(b.displacement_mm(u) - s.tipY_mm));
            worstDStrain = std::max(worstDStrain, std::abs(dStrain / (s.dWireLength_dF * scale * A) - 1.0));
            worstDTip = std::max(worstDTip, std::abs(b.dDisplacementDSigma(u) / (s.dTipY_dF * A) - 1.0));
            EXPECT_EQ(dStrain, b.dStrainDSigma(u)) << "sigma = " << u; // one lookup, the same slope
            EXPECT_EQ(eps, b.strain(u)) << "sigma = " << u;
        }
    }
    EXPECT_LT(worstStrain, 1e-11);
    EXPECT_LT(worstTip, 2e-9);
    EXPECT_LT(worstDStrain, 1e-7);
    EXPECT_LT(worstDTip, 1e-7);
    std::printf("table vs exact: strain %.3g, tip %.3g mm, slopes %.3g / %.3g relative\n", worstStrain, worstTip,
                worstDStrain, worstDTip);
}

// The curvature bound the manifold solve relies on (ManifoldUkf: a passive Newton step is accepted
// when |g''| step^2 / (2 g') < 1e-6 MPa) must hold for the interpolant: central second differences
// of strain() inside the pieces never exceed it.
TEST(CantileverBeam, CurvatureBoundCoversTheInterpolant) {
    const CantileverBeam& b = thesisBeam();
    const double h = b.tableStep_MPa(), d = h / 16.0;
    double worstRatio = 0;
    for (double u = 0.3 * h; u < b.tableLimit_MPa() - h; u += 0.61 * h) {
        const double lo = u - d, hi = u + d;
        if (std::floor(lo / h) != std::floor(hi / h)) continue; // keep the difference inside one piece
        const double second = (b.strain(hi) - 2.0 * b.strain(u) + b.strain(lo)) / (d * d);
        const double bound = b.strainCurvatureBound(lo, hi);
        ASSERT_LE(std::abs(second), bound * (1.0 + 1e-6) + 1e-12) << "sigma = " << u;
        worstRatio = std::max(worstRatio, std::abs(second) / bound);
    }
    EXPECT_GT(worstRatio, 0.5); // the bound is not vacuous: it is the interpolant's own curvature
    EXPECT_EQ(b.strainCurvatureBound(-20.0, -1.0), 0.0); // the linear continuation below 0
    EXPECT_EQ(b.strainCurvatureBound(b.tableLimit_MPa() + 1.0, b.tableLimit_MPa() + 9.0), 0.0);
    EXPECT_TRUE(std::isinf(b.strainCurvatureBound(NAN, 1.0)));
    EXPECT_GT(b.strainCurvatureBound(100.0, 100.0), 0.0);
}

TEST(CantileverBeam, TipValuesMatchTheIndependentSolution) {
    const CantileverBeam& b = thesisBeam();
    EXPECT_NEAR(b.displacement_mm(50.0), 2.125, 0.01 * 2.125);
    EXPECT_NEAR(b.displacement_mm(100.0), 5.265, 0.01 * 5.265);
    EXPECT_NEAR(b.displacement_mm(150.0), 10.55, 0.01 * 10.55);
    EXPECT_NEAR(b.displacement_mm(200.0), 21.37, 0.01 * 21.37);
}

TEST(CantileverBeam, StrainFallsAndDeflectionRisesMonotonicallyWithStress) {
    const CantileverBeam& b = thesisBeam();
    double prevStrain = b.strain(0.0), prevTip = b.displacement_mm(0.0);
    for (double s = 0.05; s <= b.tableLimit_MPa(); s += 0.05) {
        const double eps = b.strain(s), tip = b.displacement_mm(s);
        ASSERT_LT(eps, prevStrain) << "sigma = " << s;
        ASSERT_GT(tip, prevTip) << "sigma = " << s;
        ASSERT_LT(b.dStrainDSigma(s), 0.0) << "sigma = " << s;
        ASSERT_GT(b.dDisplacementDSigma(s), 0.0) << "sigma = " << s;
        prevStrain = eps;
        prevTip = tip;
    }
}

TEST(CantileverBeam, DerivativesMatchFiniteDifferences) {
    const CantileverBeam& b = thesisBeam();
    const double h = 1e-4;
    for (double s : {0.3, 12.34, 77.7, 150.01, 230.5, 265.9}) {
        const double fdStrain = (b.strain(s + h) - b.strain(s - h)) / (2 * h);
        const double fdTip = (b.displacement_mm(s + h) - b.displacement_mm(s - h)) / (2 * h);
        EXPECT_NEAR(b.dStrainDSigma(s) / fdStrain, 1.0, 1e-6) << "sigma = " << s;
        EXPECT_NEAR(b.dDisplacementDSigma(s) / fdTip, 1.0, 1e-6) << "sigma = " << s;
    }
}

TEST(CantileverBeam, ContinuesLinearlyOutsideTheTableAndSaysSo) {
    const CantileverBeam& b = thesisBeam();
    const double lim = b.tableLimit_MPa();
    EXPECT_FALSE(b.isExtrapolated(0.0));
    EXPECT_FALSE(b.isExtrapolated(lim));
    EXPECT_TRUE(b.isExtrapolated(-0.1));
    EXPECT_TRUE(b.isExtrapolated(lim + 0.1));
    EXPECT_TRUE(b.isExtrapolated(NAN));
    EXPECT_NEAR(b.strain(-10.0), kPrestrain - 10.0 * b.dStrainDSigma(0.0), 1e-15);
    EXPECT_DOUBLE_EQ(b.dStrainDSigma(-10.0), b.dStrainDSigma(0.0));
    EXPECT_NEAR(b.displacement_mm(lim + 5.0), b.displacement_mm(lim) + 5.0 * b.dDisplacementDSigma(lim), 1e-9);
    EXPECT_DOUBLE_EQ(b.dDisplacementDSigma(lim + 5.0), b.dDisplacementDSigma(lim));
    EXPECT_TRUE(std::isnan(b.strain(NAN)));
    EXPECT_TRUE(std::isnan(b.displacement_mm(NAN)));
}

TEST(CantileverBeam, CloneGivesTheSameCurves) {
    const std::unique_ptr<BiasSystem> c = thesisBeam().clone();
    for (double s : {0.0, 33.3, 199.9}) {
        EXPECT_EQ(c->strain(s), thesisBeam().strain(s));
        EXPECT_EQ(c->displacement_mm(s), thesisBeam().displacement_mm(s));
    }
    EXPECT_EQ(c->name(), "beam");
}

TEST(CantileverBeam, StiffenerBeamDeflectsLess) {
    BeamGeometry stiff;
    stiff.EI_Nmm2 *= 2.0;
    const CantileverBeam b(stiff, kDiameter, kPrestrain);
    EXPECT_LT(b.displacement_mm(100.0), thesisBeam().displacement_mm(100.0));
    EXPECT_NEAR(b.buckleLoad_N(), 2.0 * thesisBeam().buckleLoad_N(), 1e-9);
}

TEST(CantileverBeam, RejectsBadInputNamingTheField) {
    auto expectMessage = [](auto make, const char* field) {
        try {
            make();
            ADD_FAILURE() << field << " accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
        }
    };
    expectMessage([] { CantileverBeam(BeamGeometry{}, 0.0, kPrestrain); }, "wireDiameter_mm");
    expectMessage([] { CantileverBeam(BeamGeometry{}, kDiameter, NAN); }, "prestrain");
    expectMessage([] { CantileverBeam(BeamGeometry{}, kDiameter, kPrestrain, {0.0}); }, "gridStep_MPa");
    expectMessage([] { CantileverBeam(BeamGeometry{}, kDiameter, kPrestrain, {0.25, 1.2}); }, "limitFraction");
    expectMessage(
        [] {
            BeamGeometry g;
            g.EI_Nmm2 = -1.0;
            CantileverBeam(g, kDiameter, kPrestrain);
        },
        "EI_Nmm2");
}

} // namespace
} // namespace sma
