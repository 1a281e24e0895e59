// ThesisFilterModel::zoneCurvatureVariance, the term the on-board ekf-aug's S takes at a zone's
// first steps (docs/decisions.md 80): inside a zone it is the second-order EKF's 1/2 tr(G P G P) of
// Gamma's Hessian G, which it writes as kappa v v^T (the closed form's bend along Z); outside a zone's
// span it is 0.
#include <gtest/gtest.h>

#include <cmath>

#include "estimators/thesis_filter_model.h"
#include "model/material_params.h"

namespace sma::est {
namespace {

struct Fixture {
    SmaModel model{loadParams("thesis-table-3.1"), SystemKind::Spring};
    ThesisFilterModel fm{model};
    WireState seg;
    kf::Mat<2> P;
    Fixture() {
        const SmaMaterial& m = model.material();
        seg = model.initialState();
        seg.status = Transformation::Forward;
        seg.mem.sigma_j = 150.0;
        seg.mem.T_j = m.Ms + seg.mem.sigma_j / m.CM;  // thetaM of the base point = Ms
        seg.mem.xi_j = 0.1;
        seg.mem.xiS_j = 0.05;
        P << 0.8, 0.3, 0.3, 2.0;  // °C², °C MPa, MPa²: a wide prior, as after a passive phase
    }
    // The point at Z of the segment, at sigma.
    double TAt(double Z, double sigma) const {
        const SmaMaterial& m = model.material();
        const double thetaj = m.Ms, theta = thetaj - Z * (thetaj - m.Mf);
        return theta + sigma / m.CM;
    }
    // 1/2 tr(G P G P) with G Gamma's Hessian by central differences.
    double secondOrderTerm(double T, double sigma) const {
        const double hT = 2e-3, hS = 2e-2;
        auto g = [&](double t, double s) { return fm.measurement(t, s, seg); };
        kf::Mat<2> G;
        G(0, 0) = (g(T + hT, sigma) - 2 * g(T, sigma) + g(T - hT, sigma)) / (hT * hT);
        G(1, 1) = (g(T, sigma + hS) - 2 * g(T, sigma) + g(T, sigma - hS)) / (hS * hS);
        G(0, 1) = G(1, 0) = (g(T + hT, sigma + hS) - g(T + hT, sigma - hS) - g(T - hT, sigma + hS) +
                             g(T - hT, sigma - hS)) / (4 * hT * hS);
        const kf::Mat<2> GP = G * P;
        return 0.5 * (GP * GP).trace();
    }
};

TEST(ThesisZoneCurvature, IsTheSecondOrderTermOfGammaInsideAForwardZone) {
    const Fixture f;
    for (double Z : {0.02, 0.1, 0.3, 0.6}) {
        const double sigma = 140.0, T = f.TAt(Z, sigma);
        const double term = f.fm.zoneCurvatureVariance(T, sigma, f.P, f.seg);
        const double fd = f.secondOrderTerm(T, sigma);
        EXPECT_GT(term, 0.0) << "Z " << Z;
        EXPECT_NEAR(term, fd, 0.02 * fd) << "Z " << Z;
    }
}

TEST(ThesisZoneCurvature, IsZeroPassiveAndOutsideTheZonesSpan) {
    Fixture f;
    const double sigma = 140.0;
    EXPECT_EQ(f.fm.zoneCurvatureVariance(f.TAt(-0.05, sigma), sigma, f.P, f.seg), 0.0);  // before the base point
    EXPECT_EQ(f.fm.zoneCurvatureVariance(f.TAt(1.05, sigma), sigma, f.P, f.seg), 0.0);   // past Mf
    f.seg.status = Transformation::Passive;
    EXPECT_EQ(f.fm.zoneCurvatureVariance(f.TAt(0.3, sigma), sigma, f.P, f.seg), 0.0);
}

TEST(ThesisZoneCurvature, GrowsAsTheSquareOfTheZsVariance) {
    // 1/2 (kappa v^T P v)^2: a prior twice as wide in every direction (P x 2) gives 4x the term,
    // which is why it matters after a passive phase (P_T ~ 1 °C²) and not once the zone is tracked.
    Fixture f;
    const double sigma = 140.0, T = f.TAt(0.05, sigma);
    const double one = f.fm.zoneCurvatureVariance(T, sigma, f.P, f.seg);
    const double two = f.fm.zoneCurvatureVariance(T, sigma, 2.0 * f.P, f.seg);
    EXPECT_NEAR(two, 4.0 * one, 1e-12 * one);
}

} // namespace
} // namespace sma::est
