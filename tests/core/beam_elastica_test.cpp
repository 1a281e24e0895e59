// The large-deflection elastica (thesis 3.28-3.33) and the wire-bent cantilever solver.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "bias/beam_geometry.h"
#include "bias/cantilever_beam_linear.h"
#include "bias/cantilever_beam_solver.h"
#include "bias/elastica.h"

namespace sma {
namespace {

const double kWireArea = std::numbers::pi * 0.125 * 0.125 / 4.0; // mm^2, d = 125 um (4.4.1)

double forceAt(double sigma_MPa) { return sigma_MPa * kWireArea; }

TEST(Elastica, PureEndMomentBendsIntoTheExactCircularArc) {
    // A constant moment M with no force gives constant curvature 1/R = M/EI: the exact elastica is an
    // arc, x = R sin(L/R), y = R (1 - cos(L/R)). Up to L/R = 3 (almost a half circle).
    for (double turn : {0.01, 0.3, 1.0, 2.0, 3.0}) {
        ElasticaProblem p;
        p.length_mm = 90.0;
        p.EI_Nmm2 = 2764.58;
        p.moment_Nmm = turn * p.EI_Nmm2 / p.length_mm;
        const double R = p.EI_Nmm2 / p.moment_Nmm;
        const ElasticaEnd end = integrateElastica(p, 200);
        const double x = R * std::sin(p.length_mm / R), y = R * (1.0 - std::cos(p.length_mm / R));
        EXPECT_NEAR(end.theta_rad, turn, 1e-12) << "L/R = " << turn;
        EXPECT_NEAR(end.x_mm / x, 1.0, 1e-9) << "L/R = " << turn;
        EXPECT_NEAR(end.y_mm / y, 1.0, 1e-9) << "L/R = " << turn;
    }
}

TEST(Elastica, ShapePointsRunFromTheClampToTheEnd) {
    ElasticaProblem p{90.0, 2764.58, 0.0, 0.0, 0.0, 0.0, 30.0};
    std::vector<ElasticaPoint> shape;
    const ElasticaEnd end = integrateElastica(p, 50, &shape);
    ASSERT_EQ(shape.size(), 51u);
    EXPECT_EQ(shape.front().x_mm, 0.0);
    EXPECT_EQ(shape.front().y_mm, 0.0);
    EXPECT_DOUBLE_EQ(shape.back().s_mm, 90.0);
    EXPECT_EQ(shape.back().x_mm, end.x_mm);
    EXPECT_EQ(shape.back().y_mm, end.y_mm);
}

TEST(Elastica, SensitivitiesMatchFiniteDifferences) {
    // The Newton shooting and the table slopes rest on these forward sensitivities.
    ElasticaProblem p{90.0, 2764.58, 2.0, 0.3, 0.0, 2.0, 0.0};
    const ElasticaEnd q = integrateElastica(p, 400);
    const double hA = 1e-6, hF = 1e-6;
    ElasticaProblem pa = p, ma = p, pf = p, mf = p;
    pa.lineAngle_rad += hA;
    ma.lineAngle_rad -= hA;
    pf.force_N += hF;
    mf.force_N -= hF;
    const ElasticaEnd qa = integrateElastica(pa, 400), qma = integrateElastica(ma, 400);
    const ElasticaEnd qf = integrateElastica(pf, 400), qmf = integrateElastica(mf, 400);
    auto fd = [](double plus, double minus, double h) { return (plus - minus) / (2 * h); };
    EXPECT_NEAR(q.theta_a, fd(qa.theta_rad, qma.theta_rad, hA), 1e-7);
    EXPECT_NEAR(q.x_a, fd(qa.x_mm, qma.x_mm, hA), 1e-6);
    EXPECT_NEAR(q.y_a, fd(qa.y_mm, qma.y_mm, hA), 1e-6);
    EXPECT_NEAR(q.d_a, fd(qa.d_mm, qma.d_mm, hA), 1e-6);
    EXPECT_NEAR(q.theta_F, fd(qf.theta_rad, qmf.theta_rad, hF), 1e-7);
    EXPECT_NEAR(q.x_F, fd(qf.x_mm, qmf.x_mm, hF), 1e-6);
    EXPECT_NEAR(q.y_F, fd(qf.y_mm, qmf.y_mm, hF), 1e-6);
    EXPECT_NEAR(q.d_F, fd(qf.d_mm, qmf.d_mm, hF), 1e-6);
}

TEST(Elastica, DistanceStateEqualsTheGeometricDistanceToTheLine) {
    ElasticaProblem p{90.0, 2764.58, 3.0, 0.4, 0.0, 2.0, 0.0};
    const ElasticaEnd q = integrateElastica(p, 400);
    EXPECT_NEAR(q.d_mm, lineDistance_mm(p, q.x_mm, q.y_mm), 1e-9);
}

TEST(Elastica, RejectsBadInput) {
    ElasticaProblem p{90.0, 2764.58};
    EXPECT_THROW(integrateElastica(p, 0), std::invalid_argument);
    p.EI_Nmm2 = 0.0;
    EXPECT_THROW(integrateElastica(p, 10), std::invalid_argument);
}

TEST(BeamSolver, UnloadedBeamIsStraightWithTheWireAtItsMountedLength) {
    const ElasticaSolution s = solveBeam(BeamGeometry{}, 0.0);
    EXPECT_EQ(s.alpha_rad, 0.0);
    EXPECT_EQ(s.tipY_mm, 0.0);
    EXPECT_NEAR(s.tipX_mm, 100.0, 1e-12);
    EXPECT_NEAR(s.wireLength_mm, 90.0, 1e-12);
}

TEST(BeamSolver, SmallLoadTipMatchesPlainLinearTheory) {
    // F e L^2 / (2 EI): the uniform moment F e, no axial compression. Holds to 0.3 % per MPa.
    const BeamGeometry g;
    for (double sigma : {0.01, 0.1, 0.25, 0.5}) {
        const double F = forceAt(sigma);
        const double tip = solveBeam(g, F).tipY_mm;
        EXPECT_NEAR(tip / linearTip_mm(g, F), 1.0, 5e-3) << "sigma = " << sigma;
    }
    // ... and departs from it above a few MPa, as docs/thesis-errata.md says (so the check above can fail).
    EXPECT_GT(solveBeam(g, forceAt(5.0)).tipY_mm / linearTip_mm(g, forceAt(5.0)), 1.01);
}

TEST(BeamSolver, BeamColumnFormulaAgreesToFiveHundredthsPercentUpTo50MPa) {
    // e k L tan(kL/2), k^2 = F/EI: the linear beam-column (derived in cantilever_beam_linear.h).
    const BeamGeometry g;
    for (double sigma = 1.0; sigma <= 50.0; sigma += 7.0) {
        const double F = forceAt(sigma);
        const double tip = solveBeam(g, F).tipY_mm;
        EXPECT_NEAR(beamColumnTip_mm(g, F) / tip, 1.0, 5e-4) << "sigma = " << sigma;
    }
    const double F = forceAt(50.0);
    EXPECT_NEAR(beamColumnTip_mm(g, F) / solveBeam(g, F).tipY_mm, 1.0, 5e-4);
}

TEST(BeamSolver, TipDeflectionMatchesTheIndependentSolution) {
    // docs/thesis-errata.md "Beam geometry": 2.125, 5.265, 10.55, 21.37 mm at 50, 100, 150, 200 MPa.
    const BeamGeometry g;
    const double sigma[] = {50.0, 100.0, 150.0, 200.0};
    const double tip[] = {2.125, 5.265, 10.55, 21.37};
    for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(solveBeam(g, forceAt(sigma[i])).tipY_mm / tip[i], 1.0, 0.01) << "sigma = " << sigma[i];
    // Tighter, to the digits given (they round the same solution).
    for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(solveBeam(g, forceAt(sigma[i])).tipY_mm, tip[i], 0.006) << "sigma = " << sigma[i];
}

TEST(BeamSolver, WireEndsOnItsLineAndTheBentSpanIsSymmetric) {
    const BeamGeometry g;
    for (double sigma : {20.0, 120.0, 240.0}) {
        const ElasticaSolution s = solveBeam(g, forceAt(sigma));
        const double dx = s.wireEndX_mm - s.wireStartX_mm, dy = s.wireEndY_mm - s.wireStartY_mm;
        EXPECT_NEAR(std::atan2(dy, dx), s.alpha_rad, 1e-10) << "sigma = " << sigma;
        EXPECT_NEAR(std::hypot(dx, dy), s.wireLength_mm, 1e-12);
        EXPECT_NEAR(s.tipSlope_rad, 2.0 * s.alpha_rad, 1e-8) << "sigma = " << sigma;
        // D is the tip offset by e along the local normal; C sits e above the span root.
        EXPECT_NEAR(std::hypot(s.wireEndX_mm - s.tipX_mm, s.wireEndY_mm - s.tipY_mm), g.offset_mm, 1e-12);
        EXPECT_DOUBLE_EQ(s.wireStartX_mm, g.beamLength_mm - g.wireSpan_mm);
        EXPECT_DOUBLE_EQ(s.wireStartY_mm, g.offset_mm);
        EXPECT_LT(s.wireLength_mm, g.wireSpan_mm); // the wire shortens as it pulls (slip 19)
    }
}

TEST(BeamSolver, ConvergedInTheStepCount) {
    const BeamGeometry g;
    for (double sigma : {10.0, 150.0, 266.0}) {
        const ElasticaSolution coarse = solveBeam(g, forceAt(sigma), {128});
        const ElasticaSolution fine = solveBeam(g, forceAt(sigma), {1600});
        EXPECT_NEAR(coarse.tipY_mm / fine.tipY_mm, 1.0, 1e-7) << "sigma = " << sigma;
        EXPECT_NEAR((coarse.wireLength_mm - 90.0) / (fine.wireLength_mm - 90.0), 1.0, 1e-7) << "sigma = " << sigma;
    }
}

TEST(BeamSolver, ForceDerivativesMatchFiniteDifferences) {
    const BeamGeometry g;
    for (double F : {0.05, 1.0, 3.0}) {
        const double h = 1e-5;
        const ElasticaSolution s = solveBeam(g, F), p = solveBeam(g, F + h), m = solveBeam(g, F - h);
        EXPECT_NEAR(s.dTipY_dF / ((p.tipY_mm - m.tipY_mm) / (2 * h)), 1.0, 1e-6) << "F = " << F;
        EXPECT_NEAR(s.dWireLength_dF / ((p.wireLength_mm - m.wireLength_mm) / (2 * h)), 1.0, 1e-6) << "F = " << F;
        EXPECT_NEAR(s.dAlpha_dF / ((p.alpha_rad - m.alpha_rad) / (2 * h)), 1.0, 1e-6) << "F = " << F;
    }
}

TEST(BeamSolver, AGivenGuessAndContinuationReachTheSameSolution) {
    const BeamGeometry g;
    const ElasticaSolution a = solveBeam(g, 3.0);
    BeamSolveOptions o;
    o.alphaGuess_rad = a.alpha_rad * 0.9;
    const ElasticaSolution b = solveBeam(g, 3.0, o);
    EXPECT_NEAR(a.alpha_rad, b.alpha_rad, 1e-12);
    EXPECT_NEAR(a.tipY_mm, b.tipY_mm, 1e-9);
}

TEST(BeamSolver, ShapeCoversTheWholeSheetWithAStraightRoot) {
    const BeamGeometry g;
    BeamSolveOptions o;
    o.withShape = true;
    const ElasticaSolution s = solveBeam(g, forceAt(150.0), o);
    ASSERT_EQ(s.shape.size(), static_cast<std::size_t>(o.steps) + 2);
    EXPECT_EQ(s.shape[0].x_mm, 0.0);
    EXPECT_DOUBLE_EQ(s.shape[1].x_mm, 10.0); // the first 10 mm carry no moment
    EXPECT_EQ(s.shape[1].y_mm, 0.0);
    EXPECT_NEAR(s.shape.back().s_mm, g.beamLength_mm, 1e-12);
    EXPECT_NEAR(s.shape.back().x_mm, s.tipX_mm, 1e-9);
    EXPECT_NEAR(s.shape.back().y_mm, s.tipY_mm, 1e-9);
}

TEST(BeamSolver, RejectsANegativeForceAndABadGeometry) {
    EXPECT_THROW(solveBeam(BeamGeometry{}, -1.0), std::invalid_argument);
    EXPECT_THROW(solveBeam(BeamGeometry{}, NAN), std::invalid_argument);
    BeamGeometry g;
    g.offset_mm = 0.0;
    try {
        solveBeam(g, 1.0);
        FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("offset_mm"), std::string::npos) << e.what();
    }
}

TEST(BeamLinear, BucklingLoadOfTheSpan) {
    // pi^2 EI / L^2 ~ 3.37 N, i.e. sigma ~ 274.5 MPa on the 125 um wire (docs/thesis-errata.md).
    EXPECT_NEAR(beamBuckleLoad_N(BeamGeometry{}), 3.3686, 1e-3);
    EXPECT_NEAR(beamBuckleLoad_N(BeamGeometry{}) / kWireArea, 274.5, 0.1);
}

TEST(BeamGeometryValidation, TheThesisRigIsValidAndItsRigidityMatchesTheSection) {
    const BeamGeometry g = thesisBeamGeometry();
    EXPECT_NO_THROW(validate(g));
    EXPECT_NEAR(sectionRigidity_Nmm2(g), g.EI_Nmm2, 0.01); // 1209 * 10 * 1.4^3 / 12 = 2764.58
}

TEST(BeamGeometryValidation, RejectsNonPositiveValuesNamingTheField) {
    struct Case {
        double BeamGeometry::*field;
        const char* name;
        double value;
    };
    const Case cases[] = {{&BeamGeometry::EI_Nmm2, "EI_Nmm2", 0.0},
                          {&BeamGeometry::EI_Nmm2, "EI_Nmm2", -5.0},
                          {&BeamGeometry::beamLength_mm, "beamLength_mm", 0.0},
                          {&BeamGeometry::wireSpan_mm, "wireSpan_mm", -1.0},
                          {&BeamGeometry::offset_mm, "offset_mm", 0.0},
                          {&BeamGeometry::offset_mm, "offset_mm", NAN},
                          {&BeamGeometry::E_MPa, "E_MPa", -1.0},
                          {&BeamGeometry::wireSpan_mm, "wireSpan_mm", 120.0}};
    for (const Case& c : cases) {
        BeamGeometry g;
        g.*c.field = c.value;
        try {
            validate(g);
            ADD_FAILURE() << c.name << " = " << c.value << " accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
        }
    }
}

} // namespace
} // namespace sma
