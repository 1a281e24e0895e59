// The five-unknown Bayes oracle (OracleSettings::unknowns = 5; analysis/series_marginal.h): R_s
// integrated out in closed form must be the integral over R_s done by brute force, both on
// numbers and on the plant (whose heating R_s also touches), and the oracle must learn R_s and
// the stiffness of a wire off the set within its own bands.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "analysis/bayes_oracle.h"
#include "analysis/identifiability.h"
#include "analysis/series_marginal.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform.h"

using namespace sma;

namespace {

// ln of ∫ N(u; m0, P0) prod_j exp(-(e_j - u)² / (2 r_j)) du by the trapezoidal rule on a fine
// grid (in log space), with the posterior mean and variance of u; inv2r = 1 / (2 r), 0 skips.
struct Quadrature {
    double logLik, mean, var;
};
Quadrature quadrature(const std::vector<double>& e, const std::vector<double>& inv2r, double m0, double P0,
                      double lo, double hi, int nodes) {
    const double du = (hi - lo) / (nodes - 1);
    std::vector<double> l(static_cast<std::size_t>(nodes));
    double mx = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < nodes; ++i) {
        const double u = lo + du * i;
        double x = -0.5 * (u - m0) * (u - m0) / P0 - 0.5 * std::log(2 * M_PI * P0);
        for (std::size_t j = 0; j < e.size(); ++j) x -= (e[j] - u) * (e[j] - u) * inv2r[j];
        l[static_cast<std::size_t>(i)] = x;
        mx = std::max(mx, x);
    }
    double s = 0, s1 = 0, s2 = 0;
    for (int i = 0; i < nodes; ++i) {
        const double u = lo + du * i, w = std::exp(l[static_cast<std::size_t>(i)] - mx) * (i == 0 || i == nodes - 1 ? 0.5 : 1.0);
        s += w;
        s1 += w * u;
        s2 += w * u * u;
    }
    return {mx + std::log(s * du), s1 / s, s2 / s - (s1 / s) * (s1 / s)};
}

Waveform pulse() {
    return Waveform::pwl({{0.0, 0.0}, {0.1, 7.0}, {3.0, 7.0}, {3.1, 0.0}, {6.0, 0.0}}, 6.0);
}

// The noiseless R of the nominal set moved by theta through the pulse.
std::vector<double> runR(const MaterialParams& nominal, const analysis::ThetaVec& th) {
    SimulatedExperimentOptions o;
    o.noiseR_ohm = o.noiseLaser_mm = o.noiseV_V = 0;
    std::vector<double> R;
    runSimulatedExperiment(SmaModel(analysis::applyTheta(nominal, SystemKind::Spring, th), SystemKind::Spring), pulse(), o,
                           [&](const ExperimentRow& r) { R.push_back(r.R_true_ohm); });
    return R;
}

} // namespace

TEST(SeriesMarginal, IsTheIntegralOverTheSeriesResistance) {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> n01(0.0, 1.0);
    const double u = 0.17, m0 = -0.05, P0 = 0.09;
    std::vector<double> e, inv2r;
    for (int j = 0; j < 40; ++j) {
        const double sd = 0.03 + 0.002 * j;  // unequal variances
        e.push_back(u + sd * n01(rng));
        inv2r.push_back(j % 7 == 3 ? 0.0 : 0.5 / (sd * sd));  // some samples carry no information
    }
    analysis::SeriesMarginal m(m0, P0);
    for (std::size_t j = 0; j < e.size(); ++j) m.add(e[j], inv2r[j]);
    const Quadrature q = quadrature(e, inv2r, m0, P0, -1.5, 1.5, 60001);
    EXPECT_NEAR(m.logLik(), q.logLik, 1e-6);
    EXPECT_NEAR(m.mean(), q.mean, 1e-8);
    EXPECT_NEAR(m.var(), q.var, 1e-9);
    EXPECT_LT(std::abs(m.mean() - u), 3 * std::sqrt(m.var()));
    // One sample: the Gaussian N(e; m0, P0 + r) over N(e; u, r)'s normaliser, in closed form.
    analysis::SeriesMarginal one(m0, P0);
    one.add(0.3, 0.5 / 0.01);
    EXPECT_NEAR(one.logLik(), -0.5 * std::log((P0 + 0.01) / 0.01) - 0.5 * (0.3 - m0) * (0.3 - m0) / (P0 + 0.01), 1e-12);
}

// On the plant, R_s also shares the Joule heat, which the closed form leaves at the R_s the run
// was made with. Quadrature with a plant run per node carries it; the closed form from one run
// at R_s near the record's posterior is the same within a small fraction of a nat, and from a
// run 0.2 ohm off (a 2 % heat error) it is not (that is why the oracle heats at its estimate).
TEST(SeriesMarginal, OnThePlantIsTheQuadratureWithARunPerSeriesResistance) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    analysis::ThetaVec truth = analysis::ThetaVec::Zero();
    truth(analysis::kRs) = 0.2;
    truth(analysis::kLnH) = std::log(0.9);
    const double noise = 0.05, P0 = 0.09;
    std::vector<double> Rmeas = runR(nominal, truth), inv2r(Rmeas.size(), 0.5 / (noise * noise));
    std::mt19937_64 rng(11);
    std::normal_distribution<double> n01(0.0, 1.0);
    for (double& R : Rmeas) R += noise * n01(rng);
    // Brute force: l(R_s) = ln N(R_s; 0, P0) - sum (Rmeas - R(R_s))² / (2 r), R(R_s) a plant run each.
    const double lo = 0.17, hi = 0.23;
    const int nodes = 61;
    double mx = -std::numeric_limits<double>::infinity();
    std::vector<double> l(nodes);
    for (int i = 0; i < nodes; ++i) {
        analysis::ThetaVec th = truth;
        th(analysis::kRs) = lo + (hi - lo) * i / (nodes - 1);
        const std::vector<double> R = runR(nominal, th);
        double x = -0.5 * th(analysis::kRs) * th(analysis::kRs) / P0 - 0.5 * std::log(2 * M_PI * P0);
        for (std::size_t k = 0; k < R.size(); ++k) x -= (Rmeas[k] - R[k]) * (Rmeas[k] - R[k]) * inv2r[k];
        l[static_cast<std::size_t>(i)] = x;
        mx = std::max(mx, x);
    }
    double s = 0;
    for (int i = 0; i < nodes; ++i) s += std::exp(l[static_cast<std::size_t>(i)] - mx) * (i == 0 || i == nodes - 1 ? 0.5 : 1.0);
    const double brute = mx + std::log(s * (hi - lo) / (nodes - 1));
    const auto closedForm = [&](double rsRun) {
        analysis::ThetaVec th = truth;
        th(analysis::kRs) = rsRun;
        const std::vector<double> R = runR(nominal, th);
        analysis::SeriesMarginal m(-rsRun, P0);
        for (std::size_t k = 0; k < R.size(); ++k) m.add(Rmeas[k] - R[k], inv2r[k]);
        return m;
    };
    const analysis::SeriesMarginal near = closedForm(0.2);
    EXPECT_NEAR(near.logLik(), brute, 0.1);  // measured 0.036 nats (R_s sd 0.003 ohm on this record)
    EXPECT_NEAR(0.2 + near.mean(), 0.2, 4 * std::sqrt(near.var()));
    const analysis::SeriesMarginal off = closedForm(0.0);
    EXPECT_GT(std::abs(off.logLik() - brute), 1.0);
}

TEST(BayesOracle, FiveUnknownsLearnTheSeriesResistanceAndTheStiffnessWithinTheirBands) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    MaterialParams plant = nominal;
    plant.R_series_ohm += 0.2;
    plant.spring.Ks_N_per_mm *= 1.005;  // 1 prior sd
    plant.convection.scale *= 0.9;
    analysis::OracleSettings set;
    set.samplesPerStage = 1024;
    set.stages = 3;
    set.finalSamples = 2048;
    set.threads = 2;
    set.unknowns = 5;
    const analysis::OracleResult r = analysis::bayesOracle(plant, nominal, SystemKind::Spring, pulse(), 3, {}, set);
    EXPECT_EQ(r.unknowns, 5);
    EXPECT_NEAR(r.truth(analysis::kRs), 0.2, 1e-9);
    EXPECT_NEAR(r.truth(analysis::kLnKs), std::log(1.005), 1e-9);
    for (int k : {analysis::kRs, analysis::kLnKs}) {
        EXPECT_GT(r.posteriorSd(k), 0.0) << analysis::thetaNames()[k];
        EXPECT_LT(std::abs(r.posteriorMean(k) - r.truth(k)), 2 * r.posteriorSd(k)) << analysis::thetaNames()[k];
    }
    EXPECT_LT(r.posteriorSd(analysis::kRs), 0.05 * nominal.uncertainty.R_series_sd_ohm);  // learned, not the prior
    // A 6 s pulse says little about the stiffness (0.97 of its prior sd measured): it stays near its prior.
    EXPECT_LT(r.posteriorSd(analysis::kLnKs), 1.25 * nominal.uncertainty.stiffness_rel_sd);
    EXPECT_NEAR(r.seriesRun_ohm, 0.2, 0.02);
    EXPECT_EQ(r.runs, 3u * 1024u + 2048u);
    // Told them instead, the oracle is no worse (it knows more).
    set.unknowns = 3;
    const analysis::OracleResult told = analysis::bayesOracle(plant, nominal, SystemKind::Spring, pulse(), 3, {}, set);
    EXPECT_EQ(told.posteriorSd(analysis::kRs), 0.0);
    EXPECT_LT(told.rmse_mm, 1.1 * r.rmse_mm);
}

TEST(BayesOracle, FiveUnknownsNeedTheirSpreads) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    analysis::OracleSettings set;
    set.samplesPerStage = set.finalSamples = 16;
    set.stages = 1;
    set.unknowns = 4;
    EXPECT_THROW(analysis::bayesOracle(p, p, SystemKind::Spring, pulse(), 1, {}, set), std::invalid_argument);
    set.unknowns = 5;
    MaterialParams known = p;
    known.uncertainty.R_series_sd_ohm = 0;
    EXPECT_THROW(analysis::bayesOracle(p, known, SystemKind::Spring, pulse(), 1, {}, set), std::invalid_argument);
    known = p;
    known.uncertainty.stiffness_rel_sd = 0;
    EXPECT_THROW(analysis::bayesOracle(p, known, SystemKind::Spring, pulse(), 1, {}, set), std::invalid_argument);
}
