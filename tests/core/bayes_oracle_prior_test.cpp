// The Bayes oracle under selfsense's own prior (OracleSettings::Prior::Selfsense): its Gaussian
// sum must be selfsense's hypotheses with their prior probabilities, and with it the oracle must
// entertain the stiffness error that selfsense's S does and the set's 0.5 % rules out.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <stdexcept>

#include "analysis/bayes_oracle.h"
#include "analysis/identifiability.h"
#include "estimators/selfsense_estimator.h"
#include "model/material_params.h"
#include "waveform/waveform_loader.h"

using namespace sma;
using Prior = analysis::OracleSettings::Prior;

TEST(OraclePrior, TheSetsPriorIsOneGaussianOfItsStatedSpreads) {
    const ParameterUncertainty u = loadParams("thesis-table-3.1").uncertainty;
    const auto terms = analysis::oraclePriorTerms(u, Prior::Set);
    ASSERT_EQ(terms.size(), 1u);
    EXPECT_EQ(terms[0].weight, 1.0);
    EXPECT_EQ(terms[0].mean, Eigen::Vector4d::Zero());
    EXPECT_EQ(terms[0].sd, Eigen::Vector4d(u.h_rel_sd, u.Cv_rel_sd, u.transformation_T_sd_C, u.stiffness_rel_sd));
}

TEST(OraclePrior, SelfsensesPriorIsItsHypothesesWithTheirPriorProbabilities) {
    const ParameterUncertainty u = loadParams("thesis-table-3.1").uncertainty;
    const est::SelfsenseOptions opt(u);
    const auto terms = analysis::oraclePriorTerms(u, Prior::Selfsense);
    ASSERT_EQ(terms.size(), 6u);  // A-, A0, A+, N, S-, S+
    const double sum = std::accumulate(terms.begin(), terms.end(), 0.0, [](double s, const auto& t) { return s + t.weight; });
    EXPECT_NEAR(sum, 1.0, 1e-12);
    // A: three terms over ln h at -1, 0, +1 x the stated sd, each 0.45 of it wide, Cv, dTtr and
    // the stiffness at the stated spreads.
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(terms[i].mean(0), (i - 1) * opt.hSplitMean * u.h_rel_sd, 1e-12);
        EXPECT_NEAR(terms[i].sd(0), opt.hSplitSd * u.h_rel_sd, 1e-12);
        EXPECT_EQ(terms[i].sd.tail<3>(), Eigen::Vector3d(u.Cv_rel_sd, u.transformation_T_sd_C, u.stiffness_rel_sd));
    }
    // N (with P's small share): the set's heat balance as exact.
    EXPECT_NEAR(terms[3].weight, opt.priorNominal + opt.priorPrestress, 1e-12);
    EXPECT_LE(terms[3].sd.head<2>().maxCoeff(), 0.0005 + 1e-12);
    // S: the same heat balance, the stiffness 3 % soft or stiff, 1.5 % wide, with S's probability.
    for (int i : {4, 5}) {
        EXPECT_NEAR(terms[i].weight, 0.5 * opt.priorStiffnessOff, 1e-12);
        EXPECT_NEAR(std::abs(terms[i].mean(3)), opt.stiffSplit, 1e-12);
        EXPECT_NEAR(terms[i].sd(3), 0.5 * opt.stiffSplit, 1e-12);
        EXPECT_LE(terms[i].sd.head<2>().maxCoeff(), 0.0005 + 1e-12);
    }
    EXPECT_LT(terms[4].mean(3), 0.0);
    EXPECT_GT(terms[5].mean(3), 0.0);
}

TEST(OraclePrior, SelfsensesPriorLetsTheOracleLearnAStiffnessTheSetRulesOut) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    MaterialParams plant = nominal;
    plant.spring.Ks_N_per_mm *= 1.05;  // 10 of the set's sd: inside selfsense's S+
    analysis::OracleSettings set;
    set.samplesPerStage = 128;  // per term: six terms (~8 k plant runs of 30 s)
    set.stages = 2;
    set.finalSamples = 256;
    set.threads = 2;
    set.unknowns = 5;
    const Waveform wave = builtinWaveform("thesis-full");
    const analysis::OracleResult told = analysis::bayesOracle(plant, nominal, SystemKind::Spring, wave, 1, {}, set);
    set.prior = Prior::Selfsense;
    const analysis::OracleResult own = analysis::bayesOracle(plant, nominal, SystemKind::Spring, wave, 1, {}, set);
    EXPECT_EQ(own.prior, Prior::Selfsense);
    const double truth = std::log(1.05);
    // The set's prior keeps ln Ks within ~3 of its 0.5 % sd (measured 0.015); selfsense's moves
    // most of the way and S+ takes the record (measured, seeds 1 and 2: ln Ks 0.050 and 0.045
    // against 0.049, S+ 0.9999 of the weight).
    EXPECT_LT(told.posteriorMean(analysis::kLnKs), 0.4 * truth);
    EXPECT_TRUE(told.termProbabilityEnd.empty());
    EXPECT_GT(own.posteriorMean(analysis::kLnKs), 0.75 * truth);
    ASSERT_EQ(own.termProbabilityEnd.size(), 6u);
    EXPECT_GT(own.termProbabilityEnd[5], 0.9);
    // Selfsense's prior needs the stiffness among the unknowns.
    set.unknowns = 3;
    EXPECT_THROW(analysis::bayesOracle(plant, nominal, SystemKind::Spring, wave, 1, {}, set), std::invalid_argument);
}
