#pragma once
// The exact (nonlinear) Bayes estimate of the displacement for one recording: what the best
// causal estimator that is honest about the stated priors reaches on that very noise record.
// The Cramér–Rao bounds next door (identifiability.h) are averages over records and rest on a
// linearisation; this is the yardstick for a single run where a thesis variant did
// unexpectedly well (design note docs/selfsense-estimator.md, "Limits").
//
// The problem: the plant is deterministic given theta = [ln h-scale, ln Cv-scale, dTtr, R_s,
// ln Ks-scale] (identifiability.h), the known initial state and the input, and R is measured
// with white Gaussian noise of variance r. So the posterior after samples 0..k is
//     p(theta | R_0..k)  ∝  p(theta) prod_{j<=k} N(R_j; R_j(theta), r),
// and the minimum-mean-square causal estimate of the displacement is its posterior mean
//     delta_hat_k = E[delta_k(theta) | R_0..k].
// By default (OracleSettings::unknowns = 3) the oracle knows R_s and the stiffness exactly (the
// truth's; they are learned within seconds at rest, and knowing them can only help) and learns
// ln h, ln Cv and dTtr from the Gaussian priors of the filter's set ("uncertainty"). Its error on
// the record is then a figure no honest estimator with those priors can be expected to beat
// except by luck. With unknowns = 5 it learns R_s and ln Ks as well, from the same set's
// R_series_sd_ohm and stiffness_rel_sd (the priors "pf" and selfsense take): the like-for-like
// yardstick of an estimator that learns all five (docs/decisions.md, entry 64). R_s adds to R,
// so it is integrated out of each run's likelihood in closed form (series_marginal.h, derived
// there) rather than sampled; ln Ks is a fourth dimension of the importance proposal. R_s also
// takes its share of the Joule heat, which no closed form carries: the runs heat the wire at
// R_s's posterior mean after the whole record of the previous adaptation stage (the first: the
// prior mean), leaving out of the dynamics only R_s's posterior spread about it (0.0013-0.0018
// ohm on thesis-full against a ~20 ohm wire: ~0.02 % of the heat).
// The integral is done by importance sampling, each sample a noiseless plant run:
//   adaptation stages: samples from the prior, then from a defensive mixture (5 % prior, the
//     rest Gaussians fitted to the posterior at checkpoints through the record, covariance
//     x inflation), pooled by the balance heuristic to fit the next stage;
//   final pass: fresh samples from the last mixture, weights prior / mixture x likelihood,
//     streamed per sample into per-time log-sum-exp accumulators (memory O(record), not
//     O(samples x record)). Its two halves (even / odd samples) give two independent
//     estimates: their spread is the Monte Carlo error.
// Not a hot path: ~4.4 ms per plant run of thesis-full (30 s); the default costs ~10 k runs, 45 s
// of CPU, for 3 and 5 unknowns alike (with 5 the halves agree to 1-22 % on thesis-full, entry 64).
#include <cstdint>
#include <functional>
#include <vector>

#include "analysis/identifiability.h"
#include "model/material_params.h"
#include "waveform/waveform.h"

namespace sma::analysis {

struct OracleSettings {
    int samplesPerStage = 2048;  // adaptation samples per stage
    int stages = 3;              // adaptation stages (the first from the prior)
    int finalSamples = 4096;     // samples of the final pass
    double inflation = 4.0;      // covariance factor of the fitted mixture components
    double priorShare = 0.05;    // defensive share of the prior in the mixture
    double checkpointEvery_s = 0.1;  // posterior checkpoints for the mixture up to 12 s (plus four late ones)
    std::uint64_t rngSeed = 777;
    unsigned threads = 0;        // 0: all hardware threads
    // Also the smoothed estimate E[delta_k | R_0..K] (every sample given the whole record: the
    // yardstick of an offline smoother, e.g. "smoother"): the final samples run a second time,
    // weighted by their weights after the whole record (twice the final pass's cost).
    bool smoothed = false;
    // 3: ln h, ln Cv, dTtr learned, R_s and the stiffness the plant's; 5: all five learned (above).
    int unknowns = 3;
    // The prior over the sampled unknowns. Set: one Gaussian of the set's stated spreads (the
    // prior pf learns from). Selfsense (unknowns = 5 only): selfsense's own hypotheses as a
    // Gaussian sum with their prior probabilities (oraclePriorTerms below), so the estimate is
    // the exact Bayes estimate of the model selfsense approximates, its stiffness hypothesis S
    // (a few % off) included; the like-for-like yardstick of selfsense where the set's 0.5 %
    // on the stiffness would rule out an explanation selfsense entertains. Each term is sampled
    // on its own (the samples and stages per term) and the terms mixed by their evidence.
    enum class Prior { Set, Selfsense };
    Prior prior = Prior::Set;
    // Called after each plant run with (runs done, runs in all), from the worker threads but
    // never two at once; may be empty.
    std::function<void(std::size_t, std::size_t)> onProgress;
};

// One Gaussian term of the oracle's prior over [ln h-scale, ln Cv-scale, dTtr, ln Ks-scale]
// (R_s is integrated out with the set's R_series_sd_ohm whatever the prior).
struct OraclePriorTerm {
    double weight = 1;
    Eigen::Vector4d mean = Eigen::Vector4d::Zero(), sd = Eigen::Vector4d::Zero();
};
// The prior's terms: Set, the one Gaussian of u's spreads; Selfsense, one term per selfsense
// hypothesis (SelfsenseOptions(u), selfsense_estimator.h): A's three terms over ln h, N, S- and
// S+, each with its hypothesis' prior probability and parameter spreads; P's (sigma0 free, 1e-4)
// goes to N, as the oracle does not sample sigma0. The weights sum to 1.
std::vector<OraclePriorTerm> oraclePriorTerms(const ParameterUncertainty& u, OracleSettings::Prior prior);

// The oracle's own trust rule: its estimate is a Monte Carlo average, trusted where the least
// effective sample size of the final pass is at least this (docs/selfsense-estimator.md).
inline constexpr double kOracleMinTrustedEss = 30;

struct OracleResult {
    double rmse_mm = 0, maxErr_mm = 0;   // the posterior-mean estimate against the truth
    double rmseHalves_mm[2] = {0, 0};    // the same from the even and the odd final samples
    double minEss = 0, minEssAt_s = 0;   // least effective sample size of the final pass
    std::size_t runs = 0;                // plant runs in all
    ThetaVec truth = ThetaVec::Zero();   // theta of the plant relative to the filter's set
    ThetaVec posteriorMean = ThetaVec::Zero(), posteriorSd = ThetaVec::Zero();  // at the end
    int unknowns = 3;           // what was learned (OracleSettings::unknowns); the rest is the truth's, sd 0
    OracleSettings::Prior prior = OracleSettings::Prior::Set;  // the prior it was run with
    double seriesRun_ohm = 0;   // the R_s (relative to the set's) the final runs heated the wire with
    std::vector<double> t_s, delta_mm, deltaTrue_mm, ess;                       // per sample
    // OracleSettings::smoothed: the smoothed estimate's figures, its halves and its (one) ESS.
    double smoothedRmse_mm = 0, smoothedMaxErr_mm = 0, smoothedRmseHalves_mm[2] = {0, 0}, smoothedEss = 0;
    std::vector<double> smoothedDelta_mm;  // per sample (empty unless smoothed)
    // The posterior sd of the displacement per sample (of the smoothed estimate: given the whole
    // record), and the share of samples whose truth lies within 1 and 2 sd of the estimate: the
    // coverage of the exact posterior's band, the yardstick of a filter's ±1σ / ±2σ.
    std::vector<double> deltaSd_mm, smoothedDeltaSd_mm;
    double cover1sigma = 0, cover2sigma = 0, smoothedCover1sigma = 0, smoothedCover2sigma = 0;
    // Per sample: ln p(R_0..k) under the prior (its importance estimate, up to a constant common
    // to every prior term), and the estimate and evidence of the even and the odd final draws
    // (and their smoothed estimates): what a Gaussian-sum prior mixes its terms by.
    std::vector<double> logEvidence, halfDelta_mm[2], halfLogEvidence[2], smoothedHalfDelta_mm[2];
    // A Gaussian-sum prior (OracleSettings::Prior::Selfsense): each term's posterior probability
    // after the whole record, in oraclePriorTerms' order (empty for one term).
    std::vector<double> termProbabilityEnd;
};

// The recording is the plant's simulated experiment (sim/simulated_experiment.h) with the
// given noise and seed; `nominal` is the filter's set (prior mean and spreads). Throws
// std::invalid_argument for a non-positive noise, rate or sample count.
OracleResult bayesOracle(const MaterialParams& plant, const MaterialParams& nominal, SystemKind system,
                         const Waveform& wave, std::uint64_t recordSeed, const RecordSettings& rec = {},
                         const OracleSettings& settings = {});

// A recorded run instead (e.g. the rig chain's, `evaluate --save-runs`): the voltage across the
// wire, the measured R (NaN where the rig had none) with its per-sample variance (empty: the
// settings' noise for every sample) and the truth's displacement, evenly spaced at rec.rate_Hz.
// The oracle's runs are driven by that voltage; `plant` gives what the oracle is told (R_s, the
// stiffness) and the true theta. Throws std::invalid_argument for an unusable record.
struct OracleRecord {
    std::vector<double> t_s, V, R, Rvar, deltaTrue_mm;
};
OracleResult bayesOracleOnRecord(const MaterialParams& plant, const MaterialParams& nominal, SystemKind system,
                                 const OracleRecord& record, const RecordSettings& rec = {},
                                 const OracleSettings& settings = {});

} // namespace sma::analysis
