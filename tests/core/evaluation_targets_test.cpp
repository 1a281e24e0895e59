// The targets `smasense-cli evaluate` holds the recommended estimator to on the rig's chain.
#include <gtest/gtest.h>

#include "analysis/evaluation_targets.h"

using namespace sma;
using namespace sma::analysis;

TEST(EvaluationTargets, PlantCasesAreTheIssuesNamedCases) {
    std::vector<std::string> names;
    for (const auto& c : plantCases()) names.push_back(c.name);
    EXPECT_EQ(names, (std::vector<std::string>{"matched", "h0.9", "h1.3", "cv0.9", "T+5", "rs0.2", "ks1.05", "combined", "prior"}));
    EXPECT_DOUBLE_EQ(plantCase("combined").adjust.hScale, 0.9);
    EXPECT_DOUBLE_EQ(plantCase("combined").adjust.cvScale, 0.9);
    EXPECT_DOUBLE_EQ(plantCase("combined").adjust.dTtr_C, 5.0);
    EXPECT_DOUBLE_EQ(plantCase("rs0.2").adjust.Rseries_ohm, 0.2);
    EXPECT_DOUBLE_EQ(plantCase("ks1.05").adjust.stiffScale, 1.05);
    EXPECT_THROW(plantCase("h0.8"), std::invalid_argument);
}

TEST(EvaluationTargets, SpringMatchedNeedsRmseAndMax) {
    const RunFigures ol{0.01, 0.05, 1.0};
    EXPECT_TRUE(runVerdict(SystemKind::Spring, "matched", {0.015, 0.10, 0.95}, ol).pass);
    EXPECT_FALSE(runVerdict(SystemKind::Spring, "matched", {0.0151, 0.05, 0.95}, ol).pass);
    const Verdict v = runVerdict(SystemKind::Spring, "matched", {0.010, 0.11, 0.95}, ol);
    EXPECT_FALSE(v.pass);
    EXPECT_NE(v.why.find("max"), std::string::npos) << v.why;
}

TEST(EvaluationTargets, SpringMismatchNeedsAFifthOfAnOpenLoopThatErrs) {
    // The open loop errs by 0.10 mm: a fifth is 0.02.
    EXPECT_TRUE(runVerdict(SystemKind::Spring, "h0.9", {0.020, 0.15, 0.9}, {0.10, 0.3, 0.1}).pass);
    EXPECT_FALSE(runVerdict(SystemKind::Spring, "h0.9", {0.021, 0.15, 0.9}, {0.10, 0.3, 0.1}).pass);
    // An open loop at 0.04 mm does not ask for a fifth, only the absolute bounds.
    EXPECT_TRUE(runVerdict(SystemKind::Spring, "T+5", {0.024, 0.19, 0.9}, {0.04, 0.1, 0.1}).pass);
    EXPECT_FALSE(runVerdict(SystemKind::Spring, "T+5", {0.024, 0.21, 0.9}, {0.04, 0.1, 0.1}).pass);
}

TEST(EvaluationTargets, CombinedStiffnessAndTheBeam) {
    EXPECT_TRUE(runVerdict(SystemKind::Spring, "combined", {0.2, 0.25, 0.9}, {0.3, 0.6, 0.1}).pass);
    EXPECT_FALSE(runVerdict(SystemKind::Spring, "combined", {0.02, 0.26, 0.9}, {0.3, 0.6, 0.1}).pass);
    EXPECT_TRUE(runVerdict(SystemKind::Spring, "ks1.05", {0.05, 0.2, 0.9}, {0.05, 0.2, 0.1}).pass);
    EXPECT_FALSE(runVerdict(SystemKind::Spring, "ks1.05", {0.051, 0.2, 0.9}, {0.05, 0.2, 0.1}).pass);
    EXPECT_TRUE(runVerdict(SystemKind::Beam, "matched", {0.12, 1.0, 0.9}, {0.10, 0.5, 0.9}).pass);
    EXPECT_FALSE(runVerdict(SystemKind::Beam, "matched", {0.125, 1.0, 0.9}, {0.10, 0.5, 0.9}).pass);
    EXPECT_TRUE(runVerdict(SystemKind::Beam, "h1.3", {0.099, 1.0, 0.9}, {0.30, 0.5, 0.9}).pass);
    EXPECT_FALSE(runVerdict(SystemKind::Beam, "h1.3", {0.11, 1.0, 0.9}, {0.30, 0.5, 0.9}).pass);
    EXPECT_FALSE(runVerdict(SystemKind::Beam, "cv0.9", {0.0, 0.0, 0.9}, {0.3, 0.5, 0.9}).applies);
}

TEST(EvaluationTargets, EveryRunNeedsEightyPercentInsideTwoSigma) {
    const Verdict v = runVerdict(SystemKind::Beam, "cv0.9", {0.0, 0.0, 0.79}, {0.3, 0.5, 0.9});
    EXPECT_FALSE(v.applies);
    EXPECT_FALSE(v.pass);
    EXPECT_NE(v.why.find("2σ"), std::string::npos) << v.why;
}

TEST(EvaluationTargets, ThePooledBandMustBeCalibratedBothWays) {
    EXPECT_TRUE(pooledBandVerdict(0.68, 0.95).empty());
    EXPECT_FALSE(pooledBandVerdict(0.99, 0.999).empty());  // far too wide
    EXPECT_FALSE(pooledBandVerdict(0.50, 0.95).empty());   // too narrow at 1σ
    EXPECT_FALSE(pooledBandVerdict(0.70, 0.88).empty());   // too narrow at 2σ
}

TEST(EvaluationTargets, PriorDrawsAreReproducibleAndFollowTheStatedSpreads) {
    const ParameterUncertainty u;  // h 20 %, Cv 10 %, 3.5 °C, 0.3 ohm, 0.5 %
    const ModelAdjust a = priorDraw(u, 7), b = priorDraw(u, 7), c = priorDraw(u, 8);
    EXPECT_EQ(a.hScale, b.hScale);
    EXPECT_EQ(a.dTtr_C, b.dTtr_C);
    EXPECT_NE(a.hScale, c.hScale);
    const int n = 4000;
    double mh = 0, vh = 0, mT = 0, vT = 0, mK = 0, vK = 0, minRs = 1e9;
    for (int s = 1; s <= n; ++s) {
        const ModelAdjust d = priorDraw(u, std::uint64_t(s));
        const double lh = std::log(d.hScale), lk = std::log(d.stiffScale);
        mh += lh, vh += lh * lh, mT += d.dTtr_C, vT += d.dTtr_C * d.dTtr_C, mK += lk, vK += lk * lk;
        minRs = std::min(minRs, d.Rseries_ohm);
    }
    // Sample moments of 4000 draws: the mean within ~4 standard errors, the sd within ~5 %.
    EXPECT_NEAR(mh / n, 0.0, 4 * 0.2 / std::sqrt(n));
    EXPECT_NEAR(std::sqrt(vh / n), 0.2, 0.01);
    EXPECT_NEAR(mT / n, 0.0, 4 * 3.5 / std::sqrt(n));
    EXPECT_NEAR(std::sqrt(vT / n), 3.5, 0.175);
    EXPECT_NEAR(std::sqrt(vK / n), 0.005, 0.00025);
    EXPECT_GE(minRs, 0.0);  // leads only add resistance
}

TEST(EvaluationTargets, ThePriorCaseDrawsItsWireAndHasOnlyTheBandTarget) {
    EXPECT_TRUE(plantCase("prior").fromPrior);
    EXPECT_FALSE(plantCase("matched").fromPrior);
    const Verdict v = runVerdict(SystemKind::Spring, "prior", {1.0, 3.0, 0.9}, {0.3, 0.5, 0.1});
    EXPECT_FALSE(v.applies);
    EXPECT_TRUE(v.pass);
    EXPECT_FALSE(runVerdict(SystemKind::Spring, "prior", {0.0, 0.0, 0.7}, {0.3, 0.5, 0.1}).pass);
}
