// CantileverBeam: the tabulated Psi(sigma) (3.33/3.34) and Upsilon(sigma) (3.37) of the beam rig.
#include <gtest/gtest.h>

#include <cmath>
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
    // d eps / d sigma = -(1 + eps0) A e^2 / EI ~ -1.834e-5 per MPa (THESIS-NOTES).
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
