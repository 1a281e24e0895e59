// The Fisher information / Cramér–Rao bound of the selfsense parameters
// (core/analysis/identifiability.h): closed forms on linear toy problems, the plant's
// parametrisation against ModelAdjust, and the behaviour of the bounds on the real plant.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/identifiability.h"
#include "model/material_params.h"
#include "waveform/waveform_loader.h"

using namespace sma;
using namespace sma::analysis;

namespace {

PriorCase flatOn(std::initializer_list<int> unknown) {
    PriorCase c{"test", "", ThetaVec::Zero()};
    for (int j : unknown) c.sd(j) = kNoPrior;
    return c;
}

const Sensitivities& thesisFull() {
    static const Sensitivities s =
        computeSensitivities(loadParams("thesis-table-3.1"), SystemKind::Spring, loadWaveform("thesis-full"));
    return s;
}

} // namespace

TEST(Identifiability, ScalarLinearCaseMatchesTheClosedForm) {
    // R_k = a theta + noise, delta_k = c theta, prior sd p: J_B = 1/p^2 + n a^2 / r, the batch
    // bound is |c| / sqrt(J_B), the causal one averages c^2 / (1/p^2 + (k+1) a^2 / r).
    const int n = 50;
    const double a = 0.3, c = 2.0, p = 0.1, sdR = 0.05, r = sdR * sdR;
    Eigen::MatrixXd dR = Eigen::MatrixXd::Zero(n, kThetaSize), dD = Eigen::MatrixXd::Zero(n, kThetaSize);
    dR.col(kLnKs).setConstant(a);
    dD.col(kLnKs).setConstant(c);
    PriorCase prior{"toy", "", ThetaVec::Zero()};
    prior.sd(kLnKs) = p;
    const Bound b = cramerRaoBound(dR, dD, sdR, prior);
    const double JB = 1.0 / (p * p) + n * a * a / r;
    EXPECT_NEAR(b.crbSd(kLnKs), 1.0 / std::sqrt(JB), 1e-12);
    EXPECT_NEAR(b.deltaBatch_mm, c / std::sqrt(JB), 1e-12);
    double causal = 0;
    for (int k = 0; k < n; ++k) causal += c * c / (1.0 / (p * p) + (k + 1) * a * a / r);
    EXPECT_NEAR(b.deltaCausal_mm, std::sqrt(causal / n), 1e-12);
    EXPECT_NEAR(b.causalSd_mm.back(), b.deltaBatch_mm, 1e-12);  // at the end, causal = batch
    EXPECT_EQ(b.crbSd(kLnH), 0.0);                               // known components stay known
}

TEST(Identifiability, TwoParameterLinearCaseMatchesTheMatrixInverse) {
    // R_k = u_k theta_h + v_k theta_Rs with u, v not collinear: CRB = (S^T S / r)^-1.
    const int n = 40;
    Eigen::MatrixXd dR = Eigen::MatrixXd::Zero(n, kThetaSize), dD = Eigen::MatrixXd::Zero(n, kThetaSize);
    for (int k = 0; k < n; ++k) {
        dR(k, kLnH) = std::sin(0.3 * k);
        dR(k, kRs) = 1.0;
        dD(k, kLnH) = 1.5;
        dD(k, kRs) = -0.5;
    }
    const double sdR = 0.02;
    const Bound b = cramerRaoBound(dR, dD, sdR, flatOn({kLnH, kRs}));
    Eigen::Matrix2d J;
    J << dR.col(kLnH).squaredNorm(), dR.col(kLnH).dot(dR.col(kRs)), dR.col(kLnH).dot(dR.col(kRs)),
        dR.col(kRs).squaredNorm();
    J /= sdR * sdR;
    const Eigen::Matrix2d C = J.inverse();
    const Eigen::Vector2d g(1.5, -0.5);
    EXPECT_NEAR(b.crbSd(kLnH), std::sqrt(C(0, 0)), 1e-9);
    EXPECT_NEAR(b.crbSd(kRs), std::sqrt(C(1, 1)), 1e-9);
    EXPECT_NEAR(b.deltaBatch_mm, std::sqrt(g.dot(C * g)), 1e-9);
}

TEST(Identifiability, CollinearParametersAreUnidentifiableButTheirSumIsNot) {
    // Both parameters enter R only as their sum: each alone is unidentifiable (inf), but a
    // displacement that depends on the sum only is bounded as sd(sum) = sqrt(r / n).
    const int n = 25;
    Eigen::MatrixXd dR = Eigen::MatrixXd::Zero(n, kThetaSize), dD = Eigen::MatrixXd::Zero(n, kThetaSize);
    dR.col(kDTtr).setOnes();
    dR.col(kRs).setOnes();
    dD.col(kDTtr).setOnes();
    dD.col(kRs).setOnes();
    const double sdR = 0.05;
    const Bound sum = cramerRaoBound(dR, dD, sdR, flatOn({kDTtr, kRs}));
    EXPECT_TRUE(std::isinf(sum.crbSd(kDTtr)));
    EXPECT_TRUE(std::isinf(sum.crbSd(kRs)));
    EXPECT_NEAR(sum.deltaBatch_mm, sdR / std::sqrt(double(n)), 1e-9);
    dD.col(kRs) *= -1.0;  // the difference: nothing in R tells it
    EXPECT_TRUE(std::isinf(cramerRaoBound(dR, dD, sdR, flatOn({kDTtr, kRs})).deltaBatch_mm));
}

TEST(Identifiability, RejectsMismatchedSizesAndBadNoise) {
    const Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4, kThetaSize), b = Eigen::MatrixXd::Zero(3, kThetaSize);
    EXPECT_THROW(cramerRaoBound(a, b, 0.05, flatOn({kRs})), std::invalid_argument);
    EXPECT_THROW(cramerRaoBound(a, a, 0.0, flatOn({kRs})), std::invalid_argument);
    PriorCase bad = flatOn({kRs});
    bad.sd(kLnH) = -1;
    EXPECT_THROW(cramerRaoBound(a, a, 0.05, bad), std::invalid_argument);
}

TEST(Identifiability, ThetaMovesTheParameterSetExactlyLikeModelAdjust) {
    // The plant moved by theta must be the wire selfsense describes with the same ModelAdjust
    // (the shifted material keeps its segment memory in its own frame: T_j - dTtr).
    const MaterialParams p = loadParams("thesis-table-3.1");
    ThetaVec th = ThetaVec::Zero();  // the wire's constants (rhoA, rhoM, sigma0) as in the set
    th.head<kLearnedSize>() << std::log(0.9), std::log(1.07), 3.0, 0.2, std::log(1.05);
    const SmaModel plant(applyTheta(p, SystemKind::Spring, th), SystemKind::Spring);
    const SmaModel nominal(p, SystemKind::Spring);
    ModelAdjust adj;
    adj.hScale = 0.9;
    adj.cvScale = 1.07;
    adj.dTtr_C = 3.0;
    adj.Rseries_ohm = 0.2;
    adj.stiffScale = 1.05;
    const PhaseMemory memPlant{110.0, 66.0, 0.95, 0.6, 9.5e-4};
    PhaseMemory memShifted = memPlant;
    memShifted.T_j -= adj.dTtr_C;
    for (Transformation st : {Transformation::Passive, Transformation::Reverse}) {
        for (double T : {40.0, 70.0, 80.0}) {
            const ModelRates a = plant.rates(T, 120.0, st, memPlant, 6.0);
            const ModelRates b = nominal.rates(T, 120.0, st, memShifted, 6.0, adj);
            EXPECT_NEAR(a.dT, b.dT, 1e-10 * std::max(1.0, std::abs(a.dT))) << T;
            EXPECT_NEAR(a.dsigma, b.dsigma, 1e-10 * std::max(1.0, std::abs(a.dsigma))) << T;
            EXPECT_NEAR(a.R_wire_ohm, b.R_wire_ohm, 1e-12) << T;
        }
    }
    EXPECT_NEAR(plant.displacementAbs(120.0), nominal.displacementAbs(120.0, adj), 1e-12);
    EXPECT_NEAR(plant.seriesResistance(), nominal.seriesResistance(adj), 1e-15);
}

TEST(Identifiability, AtRestOnlyAResistanceOffsetIsSeenAndItMixesSeriesResistanceAndStiffness) {
    // 0 V: the wire stays at ambient temperature and at its initial stress, so h, Cv and the
    // transformation temperatures do not enter R at all (zero information, exactly). R_s enters
    // one to one, and the stiffness only through the wire length at the known initial stress
    // (eps = eps0 - sigma0 A / (Ks L0): about 0.32 ohm per unit ln Ks) - the same constant
    // offset, so the two are not separable there: only their combination is identified.
    const Waveform off = Waveform::constant(0.0, 2.0);
    const Sensitivities s = computeSensitivities(loadParams("thesis-table-3.1"), SystemKind::Spring, off);
    ASSERT_EQ(s.t_s.size(), 201u);
    const auto n = static_cast<double>(s.t_s.size());
    for (int j : {kLnH, kLnCv, kDTtr}) EXPECT_EQ(s.dR.col(j).cwiseAbs().maxCoeff(), 0.0) << thetaNames()[j];
    EXPECT_NEAR(s.dR.col(kRs).minCoeff(), 1.0, 1e-9);
    EXPECT_NEAR(s.dR.col(kRs).maxCoeff(), 1.0, 1e-9);
    EXPECT_NEAR(s.dR(0, kLnKs), 0.32, 2.5e-4);  // measured 0.3201
    EXPECT_NEAR(s.dR.col(kLnKs).maxCoeff(), s.dR.col(kLnKs).minCoeff(), 1e-9);
    EXPECT_LT(s.dDelta.cwiseAbs().maxCoeff(), 1e-12);  // nothing moves
    const ThetaVec alone = dataOnlySd(s.dR, 0.05);
    EXPECT_TRUE(std::isinf(alone(kLnH)));
    EXPECT_NEAR(alone(kRs), 0.05 / std::sqrt(n), 1e-9);
    const Bound both = cramerRaoBound(s.dR, s.dDelta, 0.05, flatOn({kRs, kLnKs}));
    EXPECT_TRUE(std::isinf(both.crbSd(kRs)));
    EXPECT_TRUE(std::isinf(both.crbSd(kLnKs)));
    EXPECT_NEAR(cramerRaoBound(s.dR, s.dDelta, 0.05, flatOn({kRs})).crbSd(kRs), 0.05 / std::sqrt(n), 1e-9);
}

TEST(Identifiability, PlantBoundsDoNotDependOnTheDifferenceStep) {
    const Sensitivities& s = thesisFull();
    const Sensitivities half = computeSensitivities(loadParams("thesis-table-3.1"), SystemKind::Spring,
                                                    loadWaveform("thesis-full"), {}, 0.5 * defaultDifferenceSteps());
    const ThetaVec a = dataOnlySd(s.dR, 0.05), b = dataOnlySd(half.dR, 0.05);
    // The zone switches make the record slightly rough in theta: a few % of FD noise.
    for (int j = 0; j < kThetaSize; ++j) EXPECT_NEAR(a(j) / b(j), 1.0, 0.05) << thetaNames()[j];
    for (const PriorCase& c : selfsensePriorCases()) {
        const Bound x = cramerRaoBound(s.dR, s.dDelta, 0.05, c), y = cramerRaoBound(half.dR, half.dDelta, 0.05, c);
        EXPECT_NEAR(x.deltaBatch_mm / y.deltaBatch_mm, 1.0, 0.03) << c.name;
        if (std::isfinite(x.deltaCausal_mm)) {
            EXPECT_NEAR(x.deltaCausal_mm / y.deltaCausal_mm, 1.0, 0.05) << c.name;
        }
    }
}

TEST(Identifiability, WithoutPriorsTheBoundScalesWithTheNoiseSd) {
    const Sensitivities& s = thesisFull();
    const PriorCase flat = flatOn({kLnH, kLnCv, kDTtr, kRs, kLnKs});
    const Bound b1 = cramerRaoBound(s.dR, s.dDelta, 0.05, flat), b2 = cramerRaoBound(s.dR, s.dDelta, 0.0125, flat);
    ASSERT_TRUE(std::isfinite(b1.deltaBatch_mm));
    EXPECT_NEAR(b2.deltaBatch_mm / b1.deltaBatch_mm, 0.25, 1e-6);
    for (int j = 0; j < kLearnedSize; ++j) EXPECT_NEAR(b2.crbSd(j) / b1.crbSd(j), 0.25, 1e-6) << j;
    for (int j = kLearnedSize; j < kThetaSize; ++j) EXPECT_EQ(b2.crbSd(j), 0.0) << "known stays known: " << j;
}

TEST(Identifiability, TheWiresConstantsMoveTheSetAndThetaBetweenReadsThemBack) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    ThetaVec th = ThetaVec::Zero();
    th(kLnRhoA) = std::log(1.01);
    th(kLnRhoM) = std::log(0.98);
    th(kSigma0) = -8.0;
    const MaterialParams q = applyTheta(p, SystemKind::Spring, th);
    EXPECT_NEAR(q.material.rhoA, 1.01 * p.material.rhoA, 1e-15);
    EXPECT_NEAR(q.material.rhoM, 0.98 * p.material.rhoM, 1e-15);
    EXPECT_NEAR(q.initial.sigma0, p.initial.sigma0 - 8.0, 1e-12);
    EXPECT_EQ(q.material.As, p.material.As);  // nothing else moves
    const ThetaVec back = thetaBetween(p, q, SystemKind::Spring);
    for (int j = 0; j < kThetaSize; ++j) EXPECT_NEAR(back(j), th(j), 1e-12) << thetaNames()[j];
}

TEST(Identifiability, TheWireCasesOnlyAddUnknownsSoTheirBoundsAreNoTighterThanA) {
    const Sensitivities& s = thesisFull();
    const PriorCase a = selfsensePriorCases().front();
    const Bound ba = cramerRaoBound(s.dR, s.dDelta, 0.05, a);
    for (int j = kLearnedSize; j < kThetaSize; ++j) EXPECT_EQ(a.sd(j), 0.0) << "selfsense holds them known";
    for (const PriorCase& c : wirePriorCases()) {
        const Bound b = cramerRaoBound(s.dR, s.dDelta, 0.05, c);
        EXPECT_GE(b.deltaBatch_mm, ba.deltaBatch_mm) << c.name;
        EXPECT_GE(b.deltaCausal_mm, ba.deltaCausal_mm) << c.name;
    }
    // A 1 % error in rhoA: with the resistivities held known (A) it is model error that the
    // learned parameters soak up; with them unknown (A+rho) the estimator can attribute it.
    ThetaVec dev = ThetaVec::Zero();
    dev(kLnRhoA) = std::log(1.01);
    const PriorCase rho = wirePriorCases()[1];
    ASSERT_EQ(rho.name, "A+rho");
    const double heldKnown = linearisedError(s.dR, s.dDelta, 0.05, a, dev).causal_mm;
    const double learned = linearisedError(s.dR, s.dDelta, 0.05, rho, dev).causal_mm;
    EXPECT_LT(learned, heldKnown);
    EXPECT_THROW(wirePriorCases({}, WireSpread{-0.01, 10.0}), std::invalid_argument);
}

TEST(Identifiability, TighterPriorsAndMoreDataOnlyShrinkTheBound) {
    const Sensitivities& s = thesisFull();
    double last = 0;
    for (const char* name : {"Ks-known", "A", "B", "Ks-flat"}) {
        PriorCase c;
        for (const PriorCase& p : selfsensePriorCases())
            if (p.name == name) c = p;
        ASSERT_EQ(c.name, name);
        const Bound b = cramerRaoBound(s.dR, s.dDelta, 0.05, c);
        EXPECT_GE(b.deltaBatch_mm, last) << name;
        EXPECT_GE(b.deltaCausal_mm, b.deltaBatch_mm) << name;  // a filter has seen less
        for (int j = 0; j < kThetaSize; ++j)
            if (c.sd(j) > 0 && std::isfinite(c.sd(j))) {
                EXPECT_LT(b.crbSd(j), c.sd(j)) << name << " " << j;
            }
        last = b.deltaBatch_mm;
    }
}

TEST(Identifiability, PriorCasesTakeTheSetsUncertainty) {
    ParameterUncertainty u;
    u.transformation_T_sd_C = 1.0;
    u.stiffness_rel_sd = 0.002;
    const auto cases = selfsensePriorCases(u);
    ASSERT_FALSE(cases.empty());
    EXPECT_EQ(cases[0].name, "A");
    EXPECT_EQ(cases[0].sd(kDTtr), 1.0);
    EXPECT_EQ(cases[0].sd(kLnKs), 0.002);
    EXPECT_EQ(cases[1].sd(kLnKs), 0.03);  // B: the stiffness may be off
}
