#include "analysis/bayes_oracle.h"

#include <atomic>
#include <mutex>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>

#include "analysis/series_marginal.h"
#include "estimators/selfsense_estimator.h"
#include "numerics/parallel_for.h"
#include "sim/simulated_experiment.h"

namespace sma::analysis {
namespace {

// The sampled part of theta: N = 3, ln h-scale, ln Cv-scale, dTtr (R_s and the stiffness the
// truth's); N = 4, the same and ln Ks-scale (R_s integrated out, SeriesMarginal).
template <int N>
using Vec = Eigen::Matrix<double, N, 1>;
template <int N>
using Mat = Eigen::Matrix<double, N, N>;
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
// Where each sampled component goes in theta.
constexpr int kSampledTheta[] = {kLnH, kLnCv, kDTtr, kLnKs};

template <int N>
struct Gauss {
    Vec<N> mean = Vec<N>::Zero();
    Mat<N> L = Mat<N>::Identity();  // lower Cholesky factor of the covariance
    double logNorm = 0;             // log det L (the 2 pi part cancels in every ratio)
    double logPdf(const Vec<N>& x) const {
        const Vec<N> z = L.template triangularView<Eigen::Lower>().solve(x - mean);
        return -0.5 * z.squaredNorm() - logNorm;
    }
};

template <int N>
Gauss<N> makeGauss(const Vec<N>& mean, const Mat<N>& cov) {
    Gauss<N> g;
    g.mean = mean;
    Eigen::LLT<Mat<N>> llt(cov);
    if (llt.info() != Eigen::Success) throw std::runtime_error("bayes oracle: a fitted covariance is not positive definite");
    g.L = llt.matrixL();
    g.logNorm = g.L.diagonal().array().log().sum();
    return g;
}

double logSumExp2(double a, double b) {
    if (a == kNegInf) return b;
    if (b == kNegInf) return a;
    const double m = std::max(a, b);
    return m + std::log(std::exp(a - m) + std::exp(b - m));
}

// prior share x prior + the rest spread evenly over the fitted components
template <int N>
struct Mixture {
    Gauss<N> prior;
    std::vector<Gauss<N>> fitted;
    double priorShare = 1.0;
    double logPdf(const Vec<N>& x) const {
        double l = std::log(priorShare) + prior.logPdf(x);
        if (fitted.empty()) return l;
        const double each = std::log((1.0 - priorShare) / static_cast<double>(fitted.size()));
        for (const Gauss<N>& g : fitted) l = logSumExp2(l, each + g.logPdf(x));
        return l;
    }
    Vec<N> draw(std::mt19937_64& rng) const {
        std::normal_distribution<double> n01(0.0, 1.0);
        std::uniform_real_distribution<double> u01(0.0, 1.0);
        Vec<N> z;
        if constexpr (N == 3) {
            z = Vec<N>(n01(rng), n01(rng), n01(rng));  // the three-unknown oracle's draws as they always were
        } else {
            for (int i = 0; i < N; ++i) z(i) = n01(rng);
        }
        const Gauss<N>* g = &prior;
        if (!fitted.empty() && u01(rng) >= priorShare) {
            const auto j = std::min(fitted.size() - 1, static_cast<std::size_t>(u01(rng) * fitted.size()));
            g = &fitted[j];
        }
        return g->mean + g->L * z;
    }
};

// Per-sample log-weights summed over samples without overflow: S = sum e^(l - M) etc.
struct Accumulator {
    std::vector<double> M, S, S2, D, D2;  // D, D2: the weighted sums of x and x² (the posterior's moments)
    explicit Accumulator(std::size_t n) : M(n, kNegInf), S(n, 0.0), S2(n, 0.0), D(n, 0.0), D2(n, 0.0) {}
    void add(std::size_t k, double l, double x) {
        if (l > M[k]) {
            const double c = M[k] == kNegInf ? 0.0 : std::exp(M[k] - l);
            S[k] = S[k] * c + 1.0;
            S2[k] = S2[k] * c * c + 1.0;
            D[k] = D[k] * c + x;
            D2[k] = D2[k] * c + x * x;
            M[k] = l;
        } else {
            const double w = std::exp(l - M[k]);
            S[k] += w;
            S2[k] += w * w;
            D[k] += w * x;
            D2[k] += w * x * x;
        }
    }
    void merge(const Accumulator& o) {
        for (std::size_t k = 0; k < M.size(); ++k) {
            if (o.M[k] == kNegInf) continue;
            const double m = std::max(M[k], o.M[k]);
            const double a = M[k] == kNegInf ? 0.0 : std::exp(M[k] - m), b = std::exp(o.M[k] - m);
            S[k] = S[k] * a + o.S[k] * b;
            S2[k] = S2[k] * a * a + o.S2[k] * b * b;
            D[k] = D[k] * a + o.D[k] * b;
            D2[k] = D2[k] * a + o.D2[k] * b;
            M[k] = m;
        }
    }
};

// The prior sd of the sampled components (ln h-scale, ln Cv-scale, dTtr, ln Ks-scale) and of
// R_s, from the filter set's "uncertainty" (the entries and spreads pf reads too), after the
// settings' checks.
struct OraclePriors {
    Eigen::Vector4d mean = Eigen::Vector4d::Zero(), sd = Eigen::Vector4d::Zero();
    double rsSd = 0;
    std::vector<OraclePriorTerm> terms;  // the prior's Gaussian terms (oraclePriorTerms); mean, sd: the first's
};

OraclePriors checkedPriors(const MaterialParams& nominal, const RecordSettings& rec, const OracleSettings& set) {
    if (!(rec.noiseR_ohm > 0) || !(rec.rate_Hz > 0) || !(rec.substep_s > 0))
        throw std::invalid_argument("bayes oracle: the noise, the rate and the sub-step must be > 0");
    if (set.samplesPerStage < 16 || set.stages < 1 || set.finalSamples < 16)
        throw std::invalid_argument("bayes oracle: at least 16 samples per stage and in the final pass, and one stage");
    if (!(set.inflation >= 1) || !(set.priorShare > 0 && set.priorShare <= 1) || !(set.checkpointEvery_s > 0))
        throw std::invalid_argument("bayes oracle: inflation >= 1, prior share in (0, 1], checkpoint spacing > 0");
    if (set.unknowns != 3 && set.unknowns != 5)
        throw std::invalid_argument("bayes oracle: the unknowns are 3 (h, Cv, dTtr) or 5 (also R_s and the stiffness), not " +
                                    std::to_string(set.unknowns));
    if (set.prior == OracleSettings::Prior::Selfsense && set.unknowns != 5)
        throw std::invalid_argument("bayes oracle: selfsense's prior needs the five unknowns (its hypothesis S is a "
                                    "stiffness error)");
    const ParameterUncertainty& u = nominal.uncertainty;
    OraclePriors p;
    p.sd << u.h_rel_sd, u.Cv_rel_sd, u.transformation_T_sd_C, u.stiffness_rel_sd;
    p.rsSd = u.R_series_sd_ohm;
    p.terms = oraclePriorTerms(u, set.prior);
    if (!(p.sd.head<3>().array() > 0).all())
        throw std::invalid_argument("bayes oracle: the filter's set must give h, Cv and temperature spreads > 0");
    if (set.unknowns == 5 && !(p.sd(3) > 0 && p.rsSd > 0))
        throw std::invalid_argument("bayes oracle: learning R_s and the stiffness needs the filter's set to give "
                                    "R_series_sd_ohm and stiffness_rel_sd > 0 (else learn 3 unknowns)");
    return p;
}

// Sample indices the adaptation fits a mixture component to: every checkpointEvery_s over the
// first 12 s, then at a quarter, half, three quarters and the end of a longer record.
std::vector<std::size_t> checkpointsOf(const std::vector<double>& t_s, std::size_t K, double rate_Hz,
                                       const OracleSettings& set) {
    std::vector<std::size_t> checkpoints;
    const double T = t_s.empty() ? 0.0 : t_s.back();
    for (double t = set.checkpointEvery_s; t < std::min(T, 12.0) + 1e-9; t += set.checkpointEvery_s)
        checkpoints.push_back(static_cast<std::size_t>(std::lround(t * rate_Hz)));
    for (double f : {0.25, 0.5, 0.75, 1.0})
        if (T * f > 12.0) checkpoints.push_back(static_cast<std::size_t>(std::lround(T * f * rate_Hz)));
    for (auto& c : checkpoints) c = std::min(c, K - 1);
    return checkpoints;
}

// One run's log-likelihood of the record so far: with R_s the run's (known), the Gaussian of
// each residual; with R_s unknown, integrated out in closed form (SeriesMarginal).
class RunLikelihood {
public:
    RunLikelihood(bool marginal, double priorMean, double priorVar) : marginal_(marginal), rs_(priorMean, priorVar) {}
    double add(double Rmeas, double R, double inv2r) {
        if (!std::isfinite(Rmeas)) return value();
        if (marginal_) return rs_.add(Rmeas - R, inv2r);
        ll_ -= (Rmeas - R) * (Rmeas - R) * inv2r;
        return ll_;
    }
    double value() const { return marginal_ ? rs_.logLik() : ll_; }
    const SeriesMarginal& series() const { return rs_; }

private:
    bool marginal_;
    SeriesMarginal rs_;
    double ll_ = 0;
};

// The importance samples of the adaptation: theta, its log prior, the log-likelihood of the
// record up to each checkpoint, and (R_s unknown) R_s's posterior mean given theta at the end.
template <int N>
struct AdaptationSamples {
    std::vector<Vec<N>> th;
    std::vector<double> lp, rsEnd;
    std::vector<std::vector<double>> llCp;
};

// The balance-heuristic proposal density of each adaptation sample (equal counts per stage).
template <int N>
std::vector<double> balanceHeuristic(const AdaptationSamples<N>& a, const std::vector<Mixture<N>>& stages) {
    std::vector<double> lq(a.th.size());
    for (std::size_t i = 0; i < a.th.size(); ++i) {
        double l = kNegInf;
        for (const Mixture<N>& m : stages) l = logSumExp2(l, m.logPdf(a.th[i]));
        lq[i] = l - std::log(static_cast<double>(stages.size()));
    }
    return lq;
}

// Each adaptation sample's weight in the posterior at checkpoint c (over the balance-heuristic
// proposal lq), scaled so that the largest is 1.
template <int N>
std::vector<double> weightsAt(const AdaptationSamples<N>& a, const std::vector<double>& lq, std::size_t c) {
    const std::size_t n = a.th.size();
    std::vector<double> w(n);
    double mx = kNegInf;
    for (std::size_t i = 0; i < n; ++i) mx = std::max(mx, w[i] = a.lp[i] - lq[i] + a.llCp[i][c]);
    for (double& x : w) x = std::exp(x - mx);
    return w;
}

// The next proposal: per checkpoint, a Gaussian fitted to the samples weighted by their
// posterior at that checkpoint (lq: the balance-heuristic proposal of all stages so far),
// inflated, next to the prior's share.
template <int N>
Mixture<N> fitNextProposal(const AdaptationSamples<N>& a, const std::vector<double>& lq, const Gauss<N>& prior,
                           std::size_t nCheckpoints, const Vec<N>& priorSd, const OracleSettings& set) {
    const std::size_t n = a.th.size();
    Mixture<N> next;
    next.prior = prior;
    next.priorShare = set.priorShare;
    for (std::size_t c = 0; c < nCheckpoints; ++c) {
        const std::vector<double> w = weightsAt(a, lq, c);
        double sw = 0;
        Vec<N> mean = Vec<N>::Zero();
        for (std::size_t i = 0; i < n; ++i) {
            sw += w[i];
            mean += w[i] * a.th[i];
        }
        mean /= sw;
        Mat<N> cov = Mat<N>::Zero();
        for (std::size_t i = 0; i < n; ++i) cov += w[i] * (a.th[i] - mean) * (a.th[i] - mean).transpose();
        cov = cov / sw * set.inflation;
        // A floor of 1 % of the prior's spread keeps a component fitted to a handful of
        // samples from collapsing onto one.
        cov.diagonal() += (0.01 * priorSd).array().square().matrix();
        next.fitted.push_back(makeGauss<N>(mean, cov));
    }
    return next;
}

// R_s's posterior mean after the whole record from the adaptation samples (weighted as the last
// checkpoint's fit weighs them): the R_s the next stage's runs heat the wire with.
template <int N>
double seriesAfterRecord(const AdaptationSamples<N>& a, const std::vector<double>& lq) {
    const std::vector<double> w = weightsAt(a, lq, a.llCp.front().size() - 1);
    double sw = 0, s = 0;
    for (std::size_t i = 0; i < w.size(); ++i) {
        sw += w[i];
        s += w[i] * a.rsEnd[i];
    }
    return s / sw;
}

// The share of samples whose truth lies within z posterior sd of the estimate (the band's
// coverage, as evaluate's cover1sigma_true / cover2sigma_true).
double coverage(const std::vector<double>& d, const std::vector<double>& sd, const std::vector<double>& truth, double z) {
    std::size_t in = 0;
    for (std::size_t k = 0; k < d.size(); ++k) in += std::abs(d[k] - truth[k]) <= z * sd[k] ? 1 : 0;
    return d.empty() ? 0.0 : static_cast<double>(in) / static_cast<double>(d.size());
}

// The RMSE of d against the truth, and its largest error into *maxErr (kept if larger).
double rmseAgainst(const std::vector<double>& d, const std::vector<double>& truth, double* maxErr = nullptr) {
    double se = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
        const double e = d[k] - truth[k];
        se += e * e;
        if (maxErr) *maxErr = std::max(*maxErr, std::abs(e));
    }
    return std::sqrt(se / static_cast<double>(std::max<std::size_t>(d.size(), 1)));
}

// Per-sample estimate, its posterior sd, effective sample size, RMSE and max error against the
// truth, the band's coverage, and the RMSE of each half of the final samples (their spread shows
// the Monte-Carlo error).
void scoreAgainstTruth(const Accumulator& all, const Accumulator (&half)[2], std::size_t nF, OracleResult& res) {
    const std::size_t K = all.M.size();
    res.minEss = std::numeric_limits<double>::infinity();
    res.delta_mm.resize(K);
    res.deltaSd_mm.resize(K);
    res.ess.resize(K);
    res.logEvidence.resize(K);
    const std::size_t nHalf[2] = {(nF + 1) / 2, nF / 2};  // even and odd draws
    for (int h = 0; h < 2; ++h) {
        res.halfDelta_mm[h].resize(K);
        res.halfLogEvidence[h].resize(K);
    }
    for (std::size_t k = 0; k < K; ++k) {
        // The importance estimate of the evidence p(R_0..k) = mean of the draws' weights.
        res.logEvidence[k] = all.M[k] + std::log(all.S[k] / static_cast<double>(nF));
        for (int h = 0; h < 2; ++h) {
            res.halfDelta_mm[h][k] = half[h].D[k] / half[h].S[k];
            res.halfLogEvidence[h][k] = half[h].M[k] + std::log(half[h].S[k] / static_cast<double>(nHalf[h]));
        }
        res.delta_mm[k] = all.D[k] / all.S[k];
        res.deltaSd_mm[k] = std::sqrt(std::max(0.0, all.D2[k] / all.S[k] - res.delta_mm[k] * res.delta_mm[k]));
        res.ess[k] = all.S[k] * all.S[k] / all.S2[k];
        if (res.ess[k] < res.minEss) {
            res.minEss = res.ess[k];
            res.minEssAt_s = res.t_s[k];
        }
    }
    res.rmse_mm = rmseAgainst(res.delta_mm, res.deltaTrue_mm, &res.maxErr_mm);
    for (int h = 0; h < 2; ++h) res.rmseHalves_mm[h] = rmseAgainst(res.halfDelta_mm[h], res.deltaTrue_mm);
    res.cover1sigma = coverage(res.delta_mm, res.deltaSd_mm, res.deltaTrue_mm, 1.0);
    res.cover2sigma = coverage(res.delta_mm, res.deltaSd_mm, res.deltaTrue_mm, 2.0);
}

// Counts the plant runs and reports each to OracleSettings::onProgress, serialised (so the
// callback need not be thread-safe).
class RunProgress {
public:
    explicit RunProgress(const OracleSettings& set)
        : total_(static_cast<std::size_t>(set.stages) * static_cast<std::size_t>(set.samplesPerStage) +
                 static_cast<std::size_t>(set.finalSamples) * (set.smoothed ? 2 : 1)),
          onProgress_(set.onProgress) {}
    void ran() {
        const std::size_t done = ++done_;
        if (!onProgress_) return;
        std::lock_guard<std::mutex> lock(mutex_);
        onProgress_(done, total_);
    }

private:
    std::size_t total_;
    const std::function<void(std::size_t, std::size_t)>& onProgress_;
    std::atomic<std::size_t> done_{0};
    std::mutex mutex_;
};

// What the oracle is judged on: the measured R per sample (NaN: none), 1 / (2 var) of each, and
// the truth's displacement, on the time grid of the noiseless runs (sample k at k / rate).
struct JudgedRecord {
    std::vector<double> t_s, Rmeas, inv2r, deltaTrue_mm;
};

// The final pass's draws, each one's log-weight and (R_s unknown) R_s's posterior given it
// after the whole record, and the per-sample accumulators (per half: even / odd draws).
template <int N>
struct FinalPass {
    std::vector<Vec<N>> thF;
    std::vector<double> lastF, rsMean, rsVar;
    Accumulator half[2] = {Accumulator(0), Accumulator(0)};
    Accumulator all{0};
};

// Adaptive importance sampling of the sampled part of theta against one noisy record: a few
// adaptation stages that fit the proposal to the posterior at the checkpoints, a streamed final
// pass, then the scores and the posterior of theta. N = 4: R_s integrated out of every run's
// likelihood, each run heating the wire with R_s at rsRun_ (below).
template <int N>
class ThetaSampler {
public:
    ThetaSampler(const MaterialParams& nominal, SystemKind system, const Waveform& wave,
                 const SimulatedExperimentOptions& clean, const JudgedRecord& jr, const OraclePriors& pri,
                 const OracleSettings& set)
        : nominal_(nominal), system_(system), wave_(wave), clean_(clean), jr_(jr), pri_(pri), set_(set),
          threads_(std::max(1u, set.threads ? set.threads : std::thread::hardware_concurrency())), progress_(set) {
        prior_ = makeGauss<N>(pri_.mean.template head<N>(), priorSd().array().square().matrix().asDiagonal());
    }
    OracleResult run(const MaterialParams& plant, double rate_Hz);

private:
    Vec<N> priorSd() const { return pri_.sd.template head<N>(); }
    // R_s's prior for the residuals of a run heated at rsRun_: N(-rsRun_, sd²) of u = R_s - rsRun_.
    RunLikelihood likelihood() const { return RunLikelihood(N == 4, -rsRun_, pri_.rsSd * pri_.rsSd); }
    void runWire(const Vec<N>& th, const std::function<void(std::size_t, double, double)>& onRow);
    void adaptStage(AdaptationSamples<N>& a, const Mixture<N>& proposal, const std::vector<std::size_t>& checkpoints);
    FinalPass<N> finalPass(const Mixture<N>& finalMix);
    void posteriorOfTheta(const FinalPass<N>& fin, OracleResult& res) const;
    void smoothedPass(const FinalPass<N>& fin, OracleResult& res);

    const MaterialParams& nominal_;
    SystemKind system_;
    const Waveform& wave_;
    const SimulatedExperimentOptions& clean_;
    const JudgedRecord& jr_;
    OraclePriors pri_;
    const OracleSettings& set_;
    unsigned threads_;
    RunProgress progress_;
    Gauss<N> prior_;
    ThetaVec truth_ = ThetaVec::Zero();
    std::mt19937_64 rng_{0};
    // N = 4: the R_s (relative to the set's) every run heats the wire with. R_s also takes a
    // share of the Joule heat (V² R_w / (R_w + R_s)², SmaModel::powerParts), which the closed
    // form cannot carry: the runs heat at the posterior mean of R_s after the whole record of the
    // stage before (the first stage: the prior mean), so only R_s's posterior spread about it
    // (0.0013-0.0018 ohm on thesis-full against R_w ~ 20 ohm: ~0.02 % of the heat) is left out of
    // the dynamics.
    double rsRun_ = 0;
};

// One noiseless run of the set moved by theta; onRow(k, R_k, delta_k).
template <int N>
void ThetaSampler<N>::runWire(const Vec<N>& th, const std::function<void(std::size_t, double, double)>& onRow) {
    ThetaVec full = truth_;  // what is not learned (ρA, ρM, σ0; N = 3 also R_s, the stiffness): the truth's
    for (int j = 0; j < N; ++j) full(kSampledTheta[j]) = th(j);
    if (N == 4) full(kRs) = rsRun_;
    const std::size_t K = jr_.Rmeas.size();
    std::size_t k = 0;
    runSimulatedExperiment(SmaModel(applyTheta(nominal_, system_, full), system_), wave_, clean_,
                           [&](const ExperimentRow& r) {
                               if (k < K) onRow(k, r.R_true_ohm, r.delta_true_mm);
                               ++k;
                           });
    progress_.ran();
}

// One adaptation stage: draws from the proposal, each scored up to every checkpoint.
template <int N>
void ThetaSampler<N>::adaptStage(AdaptationSamples<N>& a, const Mixture<N>& proposal,
                                 const std::vector<std::size_t>& checkpoints) {
    const std::size_t base = a.th.size(), n = static_cast<std::size_t>(set_.samplesPerStage);
    for (std::size_t i = 0; i < n; ++i) {
        a.th.push_back(proposal.draw(rng_));
        a.lp.push_back(prior_.logPdf(a.th.back()));
    }
    a.llCp.resize(base + n);
    a.rsEnd.resize(base + n);
    numerics::parallelFor(threads_, n, [&](std::size_t, std::size_t i) {
        std::vector<double>& out = a.llCp[base + i];
        out.assign(checkpoints.size(), 0.0);
        RunLikelihood lik = likelihood();
        double ll = 0;
        std::size_t c = 0;
        runWire(a.th[base + i], [&](std::size_t k, double R, double) {
            ll = lik.add(jr_.Rmeas[k], R, jr_.inv2r[k]);
            while (c < checkpoints.size() && checkpoints[c] == k) out[c++] = ll;
        });
        for (; c < checkpoints.size(); ++c) out[c] = ll;
        a.rsEnd[base + i] = rsRun_ + lik.series().mean();
    });
}

// The final pass: draws from the last proposal, each run streamed into per-sample
// accumulators (per thread and per half, even / odd draws), merged at the end.
template <int N>
FinalPass<N> ThetaSampler<N>::finalPass(const Mixture<N>& finalMix) {
    const std::size_t nF = static_cast<std::size_t>(set_.finalSamples), K = jr_.Rmeas.size();
    FinalPass<N> fin;
    fin.thF.resize(nF);
    fin.lastF.resize(nF);
    fin.rsMean.assign(nF, 0.0);
    fin.rsVar.assign(nF, 0.0);
    std::vector<double> baseF(nF);
    for (std::size_t i = 0; i < nF; ++i) {
        fin.thF[i] = finalMix.draw(rng_);
        baseF[i] = prior_.logPdf(fin.thF[i]) - finalMix.logPdf(fin.thF[i]);
    }
    std::vector<Accumulator> acc(2 * threads_, Accumulator(K));
    numerics::parallelFor(threads_, nF, [&](std::size_t t, std::size_t i) {
        Accumulator& part = acc[2 * t + (i % 2)];
        RunLikelihood lik = likelihood();
        runWire(fin.thF[i], [&](std::size_t k, double R, double d) {
            part.add(k, baseF[i] + lik.add(jr_.Rmeas[k], R, jr_.inv2r[k]), d);
        });
        fin.lastF[i] = baseF[i] + lik.value();
        if (N == 4) {
            fin.rsMean[i] = rsRun_ + lik.series().mean();
            fin.rsVar[i] = lik.series().var();
        }
    });
    fin.half[0] = Accumulator(K);
    fin.half[1] = Accumulator(K);
    for (unsigned t = 0; t < threads_; ++t) {
        fin.half[0].merge(acc[2 * t]);
        fin.half[1].merge(acc[2 * t + 1]);
    }
    fin.all = fin.half[0];
    fin.all.merge(fin.half[1]);
    return fin;
}

// The posterior mean and sd of theta after the whole record, from the final samples'
// log-weights; R_s (N = 4) as the mixture of each draw's Gaussian posterior of it.
template <int N>
void ThetaSampler<N>::posteriorOfTheta(const FinalPass<N>& fin, OracleResult& res) const {
    const double mx = *std::max_element(fin.lastF.begin(), fin.lastF.end());
    double sw = 0, rs = 0, rs2 = 0;
    Vec<N> mean = Vec<N>::Zero(), sq = Vec<N>::Zero();
    for (std::size_t i = 0; i < fin.thF.size(); ++i) {
        const double w = std::exp(fin.lastF[i] - mx);
        sw += w;
        mean += w * fin.thF[i];
        sq += w * fin.thF[i].cwiseProduct(fin.thF[i]);
        rs += w * fin.rsMean[i];
        rs2 += w * (fin.rsVar[i] + fin.rsMean[i] * fin.rsMean[i]);
    }
    mean /= sw;
    const Vec<N> var = (sq / sw - mean.cwiseProduct(mean)).cwiseMax(0.0);
    res.posteriorMean = res.truth;
    res.posteriorSd.setZero();
    for (int j = 0; j < N; ++j) {
        res.posteriorMean(kSampledTheta[j]) = mean(j);
        res.posteriorSd(kSampledTheta[j]) = std::sqrt(var(j));
    }
    if (N == 4) {
        res.posteriorMean(kRs) = rs / sw;
        res.posteriorSd(kRs) = std::sqrt(std::max(0.0, rs2 / sw - (rs / sw) * (rs / sw)));
    }
}

// The smoothed estimate: each final sample run again (with the same rsRun_: the same runs),
// its displacement weighted by its weight after the whole record (lastF), streamed per thread
// and per half (even / odd draws).
template <int N>
void ThetaSampler<N>::smoothedPass(const FinalPass<N>& fin, OracleResult& res) {
    const std::size_t nF = fin.thF.size(), K = jr_.Rmeas.size();
    const double mx = *std::max_element(fin.lastF.begin(), fin.lastF.end());
    std::vector<double> w(nF);
    double sw[2] = {0, 0}, sw2 = 0;
    for (std::size_t i = 0; i < nF; ++i) {
        w[i] = std::exp(fin.lastF[i] - mx);
        sw[i % 2] += w[i];
        sw2 += w[i] * w[i];
    }
    std::vector<std::vector<double>> part(2 * threads_, std::vector<double>(K, 0.0)), part2(threads_, std::vector<double>(K, 0.0));
    numerics::parallelFor(threads_, nF, [&](std::size_t t, std::size_t i) {
        std::vector<double>& d = part[2 * t + (i % 2)];
        std::vector<double>& d2 = part2[t];
        runWire(fin.thF[i], [&](std::size_t k, double, double delta) {
            d[k] += w[i] * delta;
            d2[k] += w[i] * delta * delta;
        });
    });
    res.smoothedDelta_mm.assign(K, 0.0);
    res.smoothedDeltaSd_mm.assign(K, 0.0);
    for (std::size_t k = 0; k < K; ++k) {
        double h[2] = {0, 0}, h2 = 0;
        for (unsigned t = 0; t < threads_; ++t) {
            for (int j = 0; j < 2; ++j) h[j] += part[2 * t + j][k];
            h2 += part2[t][k];
        }
        res.smoothedDelta_mm[k] = (h[0] + h[1]) / (sw[0] + sw[1]);
        res.smoothedDeltaSd_mm[k] =
            std::sqrt(std::max(0.0, h2 / (sw[0] + sw[1]) - res.smoothedDelta_mm[k] * res.smoothedDelta_mm[k]));
        for (int j = 0; j < 2; ++j) res.smoothedHalfDelta_mm[j].push_back(h[j] / sw[j]);
    }
    res.smoothedRmse_mm = rmseAgainst(res.smoothedDelta_mm, res.deltaTrue_mm, &res.smoothedMaxErr_mm);
    for (int j = 0; j < 2; ++j) res.smoothedRmseHalves_mm[j] = rmseAgainst(res.smoothedHalfDelta_mm[j], res.deltaTrue_mm);
    res.smoothedEss = (sw[0] + sw[1]) * (sw[0] + sw[1]) / sw2;
    res.smoothedCover1sigma = coverage(res.smoothedDelta_mm, res.smoothedDeltaSd_mm, res.deltaTrue_mm, 1.0);
    res.smoothedCover2sigma = coverage(res.smoothedDelta_mm, res.smoothedDeltaSd_mm, res.deltaTrue_mm, 2.0);
    res.runs += nF;
}

template <int N>
OracleResult ThetaSampler<N>::run(const MaterialParams& plant, double rate_Hz) {
    OracleResult res;
    res.unknowns = N == 4 ? 5 : 3;
    res.prior = set_.prior;
    res.t_s = jr_.t_s;
    res.deltaTrue_mm = jr_.deltaTrue_mm;
    const std::size_t K = jr_.Rmeas.size();
    if (K < 2) throw std::invalid_argument("bayes oracle: the waveform gives no record (duration 0)");
    res.truth = truth_ = thetaBetween(nominal_, plant, system_);
    const std::vector<std::size_t> checkpoints = checkpointsOf(res.t_s, K, rate_Hz, set_);
    Mixture<N> priorOnly;
    priorOnly.prior = prior_;
    std::vector<Mixture<N>> stages{priorOnly};
    rng_.seed(set_.rngSeed);
    AdaptationSamples<N> a;
    std::vector<double> lq;  // the balance-heuristic proposal density of a's samples under `stages`
    for (int s = 0; s < set_.stages; ++s) {
        if (s > 0) stages.push_back(fitNextProposal(a, lq, prior_, checkpoints.size(), priorSd(), set_));
        adaptStage(a, stages.back(), checkpoints);
        res.runs += static_cast<std::size_t>(set_.samplesPerStage);
        lq = balanceHeuristic(a, stages);
        if constexpr (N == 4) rsRun_ = seriesAfterRecord(a, lq);
    }
    const Mixture<N> finalMix = fitNextProposal(a, lq, prior_, checkpoints.size(), priorSd(), set_);
    const FinalPass<N> fin = finalPass(finalMix);
    res.runs += fin.thF.size();
    res.seriesRun_ohm = N == 4 ? rsRun_ : res.truth(kRs);
    scoreAgainstTruth(fin.all, fin.half, fin.thF.size(), res);
    posteriorOfTheta(fin, res);
    if (set_.smoothed) smoothedPass(fin, res);
    return res;
}

// Per sample k, each term's posterior probability given R_0..k from its prior weight and its
// evidence: pi_j(k) ∝ w_j p_j(R_0..k).
std::vector<std::vector<double>> termProbabilities(const std::vector<OraclePriorTerm>& terms,
                                                   const std::vector<const std::vector<double>*>& logEv) {
    const std::size_t J = terms.size(), K = logEv.front()->size();
    std::vector<std::vector<double>> pi(J, std::vector<double>(K));
    for (std::size_t k = 0; k < K; ++k) {
        double mx = kNegInf;
        for (std::size_t j = 0; j < J; ++j) mx = std::max(mx, pi[j][k] = std::log(terms[j].weight) + (*logEv[j])[k]);
        double s = 0;
        for (std::size_t j = 0; j < J; ++j) s += pi[j][k] = std::exp(pi[j][k] - mx);
        for (std::size_t j = 0; j < J; ++j) pi[j][k] /= s;
    }
    return pi;
}

// A Gaussian-sum prior (selfsense's hypotheses): the exact posterior is the mixture of each
// term's posterior, weighted by the term's prior weight times its evidence. Each term is sampled
// on its own (one Gaussian, which the adaptive sampler handles; one sampler over the sum found
// the narrow N and S terms by chance and rested on one draw), and the terms' estimates are mixed
// sample by sample with their posterior probabilities after R_0..k (the smoothed estimate with
// those after the whole record). ess: the least of the terms that carry >= 1 % there.
OracleResult mixTerms(const std::vector<OraclePriorTerm>& terms, const std::vector<OracleResult>& parts) {
    // A term's share of a half's estimate. A half of a term can have no draw with weight (0/0: its
    // best draws all fell in the other half); that term then adds nothing where it carries < 1 %,
    // and leaves the half undefined where it carries more.
    const auto halfShare = [](double p, double x) {
        if (std::isfinite(x)) return p * x;
        return p < 0.01 ? 0.0 : std::numeric_limits<double>::quiet_NaN();
    };
    const std::size_t J = parts.size(), K = parts.front().t_s.size();
    OracleResult res = parts.front();
    std::vector<const std::vector<double>*> ev(J), evH[2] = {std::vector<const std::vector<double>*>(J),
                                                             std::vector<const std::vector<double>*>(J)};
    for (std::size_t j = 0; j < J; ++j) {
        ev[j] = &parts[j].logEvidence;
        for (int h = 0; h < 2; ++h) evH[h][j] = &parts[j].halfLogEvidence[h];
    }
    const auto pi = termProbabilities(terms, ev);
    const auto piH0 = termProbabilities(terms, evH[0]), piH1 = termProbabilities(terms, evH[1]);
    const std::vector<std::vector<double>>* piH[2] = {&piH0, &piH1};
    res.runs = 0;
    res.maxErr_mm = 0;
    res.minEss = std::numeric_limits<double>::infinity();
    for (const OracleResult& p : parts) res.runs += p.runs;
    for (std::size_t k = 0; k < K; ++k) {
        double d = 0, d2 = 0, dh[2] = {0, 0}, ess = std::numeric_limits<double>::infinity();
        for (std::size_t j = 0; j < J; ++j) {
            d += pi[j][k] * parts[j].delta_mm[k];
            d2 += pi[j][k] * (parts[j].deltaSd_mm[k] * parts[j].deltaSd_mm[k] + parts[j].delta_mm[k] * parts[j].delta_mm[k]);
            for (int h = 0; h < 2; ++h) dh[h] += halfShare((*piH[h])[j][k], parts[j].halfDelta_mm[h][k]);
            if (pi[j][k] >= 0.01) ess = std::min(ess, parts[j].ess[k]);
        }
        res.delta_mm[k] = d;
        res.deltaSd_mm[k] = std::sqrt(std::max(0.0, d2 - d * d));
        for (int h = 0; h < 2; ++h) res.halfDelta_mm[h][k] = dh[h];
        res.ess[k] = ess;
        if (ess < res.minEss) {
            res.minEss = ess;
            res.minEssAt_s = res.t_s[k];
        }
        double l = kNegInf;
        for (std::size_t j = 0; j < J; ++j) l = logSumExp2(l, std::log(terms[j].weight) + parts[j].logEvidence[k]);
        res.logEvidence[k] = l;
    }
    res.rmse_mm = rmseAgainst(res.delta_mm, res.deltaTrue_mm, &res.maxErr_mm);
    for (int h = 0; h < 2; ++h) res.rmseHalves_mm[h] = rmseAgainst(res.halfDelta_mm[h], res.deltaTrue_mm);
    res.cover1sigma = coverage(res.delta_mm, res.deltaSd_mm, res.deltaTrue_mm, 1.0);
    res.cover2sigma = coverage(res.delta_mm, res.deltaSd_mm, res.deltaTrue_mm, 2.0);
    // theta after the whole record: the mixture's moments.
    ThetaVec m = ThetaVec::Zero(), m2 = ThetaVec::Zero();
    double rs = 0;
    for (std::size_t j = 0; j < J; ++j) {
        const double w = pi[j][K - 1];
        m += w * parts[j].posteriorMean;
        m2 += w * (parts[j].posteriorSd.array().square() + parts[j].posteriorMean.array().square()).matrix();
        rs += w * parts[j].seriesRun_ohm;
    }
    res.posteriorMean = m;
    res.posteriorSd = (m2 - m.cwiseProduct(m)).cwiseMax(0.0).cwiseSqrt();
    res.seriesRun_ohm = rs;
    if (!parts.front().smoothedDelta_mm.empty()) {
        res.smoothedMaxErr_mm = 0;
        res.smoothedEss = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < K; ++k) {
            double d = 0, d2 = 0, dh[2] = {0, 0};
            for (std::size_t j = 0; j < J; ++j) {
                d += pi[j][K - 1] * parts[j].smoothedDelta_mm[k];
                d2 += pi[j][K - 1] * (parts[j].smoothedDeltaSd_mm[k] * parts[j].smoothedDeltaSd_mm[k] +
                                      parts[j].smoothedDelta_mm[k] * parts[j].smoothedDelta_mm[k]);
                for (int h = 0; h < 2; ++h) dh[h] += halfShare((*piH[h])[j][K - 1], parts[j].smoothedHalfDelta_mm[h][k]);
            }
            res.smoothedDelta_mm[k] = d;
            res.smoothedDeltaSd_mm[k] = std::sqrt(std::max(0.0, d2 - d * d));
            for (int h = 0; h < 2; ++h) res.smoothedHalfDelta_mm[h][k] = dh[h];
        }
        for (std::size_t j = 0; j < J; ++j)
            if (pi[j][K - 1] >= 0.01) res.smoothedEss = std::min(res.smoothedEss, parts[j].smoothedEss);
        res.smoothedRmse_mm = rmseAgainst(res.smoothedDelta_mm, res.deltaTrue_mm, &res.smoothedMaxErr_mm);
        res.smoothedCover1sigma = coverage(res.smoothedDelta_mm, res.smoothedDeltaSd_mm, res.deltaTrue_mm, 1.0);
        res.smoothedCover2sigma = coverage(res.smoothedDelta_mm, res.smoothedDeltaSd_mm, res.deltaTrue_mm, 2.0);
        for (int h = 0; h < 2; ++h) res.smoothedRmseHalves_mm[h] = rmseAgainst(res.smoothedHalfDelta_mm[h], res.deltaTrue_mm);
    }
    res.termProbabilityEnd.clear();
    for (std::size_t j = 0; j < J; ++j) res.termProbabilityEnd.push_back(pi[j][K - 1]);
    return res;
}

OracleResult sampleTheta(const MaterialParams& plant, const MaterialParams& nominal, SystemKind system,
                         const Waveform& wave, const SimulatedExperimentOptions& clean, const JudgedRecord& jr,
                         double rate_Hz, const OraclePriors& pri, const OracleSettings& set) {
    const auto one = [&](const OraclePriors& p) {
        if (set.unknowns == 5) return ThetaSampler<4>(nominal, system, wave, clean, jr, p, set).run(plant, rate_Hz);
        return ThetaSampler<3>(nominal, system, wave, clean, jr, p, set).run(plant, rate_Hz);
    };
    if (pri.terms.size() <= 1) return one(pri);
    std::vector<OracleResult> parts;
    for (const OraclePriorTerm& t : pri.terms) {
        OraclePriors p = pri;
        p.mean = t.mean;
        p.sd = t.sd;
        p.terms = {t};
        parts.push_back(one(p));
    }
    return mixTerms(pri.terms, parts);
}

} // namespace

std::vector<OraclePriorTerm> oraclePriorTerms(const ParameterUncertainty& u, OracleSettings::Prior prior) {
    if (prior == OracleSettings::Prior::Set) {
        OraclePriorTerm t;
        t.sd << u.h_rel_sd, u.Cv_rel_sd, u.transformation_T_sd_C, u.stiffness_rel_sd;
        return {t};
    }
    // selfsense's hypotheses as it runs them, in the oracle's order A-, A0, A+, N, S-, S+ (P, N with
    // sigma0 free, folded into N: the oracle does not sample sigma0).
    const auto h = est::selfsenseHypotheses(est::SelfsenseOptions(u));
    const auto term = [&](int k, double w) {
        const est::ManifoldPriors& m = h[static_cast<std::size_t>(k)].priors;
        OraclePriorTerm t;
        t.weight = w;
        t.mean << m.lnAh_mean, m.lnAc_mean, m.dTtr_mean_C, m.lnKs_mean;
        t.sd << m.lnAh_sd, m.lnAc_sd, m.dTtr_sd_C, m.lnKs_sd;
        return t;
    };
    const auto p = [&](int k) { return h[static_cast<std::size_t>(k)].probability; };
    using E = est::SelfsenseEstimator;
    std::vector<OraclePriorTerm> terms;
    for (int k : {E::kLearnedTerms[0], E::kLearnedTerms[2], E::kLearnedTerms[1]}) terms.push_back(term(k, p(k)));
    terms.push_back(term(2, p(2) + p(E::kPrestress)));
    for (int k : {3, 4}) terms.push_back(term(k, p(k)));
    return terms;
}

OracleResult bayesOracle(const MaterialParams& plant, const MaterialParams& nominal, SystemKind system,
                         const Waveform& wave, std::uint64_t recordSeed, const RecordSettings& rec,
                         const OracleSettings& set) {
    const OraclePriors pri = checkedPriors(nominal, rec, set);
    // The recording the estimate is judged on.
    SimulatedExperimentOptions o;
    o.dt_s = 1.0 / rec.rate_Hz;
    o.substep_s = rec.substep_s;
    o.noiseR_ohm = rec.noiseR_ohm;
    o.seed = recordSeed;
    JudgedRecord jr;
    runSimulatedExperiment(SmaModel(plant, system), wave, o, [&](const ExperimentRow& r) {
        jr.t_s.push_back(r.t_s);
        jr.Rmeas.push_back(r.R_meas_ohm);
        jr.deltaTrue_mm.push_back(r.delta_true_mm);
    });
    jr.inv2r.assign(jr.Rmeas.size(), 0.5 / (rec.noiseR_ohm * rec.noiseR_ohm));
    SimulatedExperimentOptions clean = o;
    clean.noiseR_ohm = clean.noiseLaser_mm = clean.noiseV_V = 0;
    return sampleTheta(plant, nominal, system, wave, clean, jr, rec.rate_Hz, pri, set);
}

OracleResult bayesOracleOnRecord(const MaterialParams& plant, const MaterialParams& nominal, SystemKind system,
                                 const OracleRecord& record, const RecordSettings& rec, const OracleSettings& set) {
    const OraclePriors pri = checkedPriors(nominal, rec, set);
    const std::size_t n = record.t_s.size();
    if (n < 2 || record.V.size() != n || record.R.size() != n || record.deltaTrue_mm.size() != n ||
        (!record.Rvar.empty() && record.Rvar.size() != n))
        throw std::invalid_argument("bayes oracle: the record needs at least two samples and t, V, R, the truth "
                                    "(and var(R), if given) of equal length");
    const double dt = 1.0 / rec.rate_Hz;
    JudgedRecord jr;
    std::vector<Waveform::Point> pts;
    for (std::size_t k = 0; k < n; ++k) {
        // The noiseless runs sample at k dt: a recording on another grid cannot be judged sample by sample.
        if (std::abs(record.t_s[k] - record.t_s[0] - double(k) * dt) > 0.25 * dt)
            throw std::invalid_argument("bayes oracle: the record's samples are not evenly spaced at " +
                                        std::to_string(rec.rate_Hz) + " Hz (sample " + std::to_string(k) + ")");
        jr.t_s.push_back(double(k) * dt);
        jr.Rmeas.push_back(record.R[k]);
        jr.deltaTrue_mm.push_back(record.deltaTrue_mm[k]);
        const double var = record.Rvar.empty() ? rec.noiseR_ohm * rec.noiseR_ohm : record.Rvar[k];
        jr.inv2r.push_back(std::isfinite(var) && var > 0 ? 0.5 / var : 0.0);  // no variance: no information
        pts.push_back({double(k) * dt, std::max(0.0, record.V[k])});
    }
    // The voltage the filters saw drives the oracle's runs too, linear between the samples.
    const Waveform wave = Waveform::pwl(std::move(pts), double(n - 1) * dt);
    SimulatedExperimentOptions clean;
    clean.dt_s = dt;
    clean.substep_s = rec.substep_s;
    clean.noiseR_ohm = clean.noiseLaser_mm = clean.noiseV_V = 0;
    return sampleTheta(plant, nominal, system, wave, clean, jr, rec.rate_Hz, pri, set);
}


} // namespace sma::analysis
