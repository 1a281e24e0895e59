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

#include "numerics/parallel_for.h"
#include "sim/simulated_experiment.h"

namespace sma::analysis {
namespace {

using V3 = Eigen::Vector3d;  // the learned part of theta: ln h-scale, ln Cv-scale, dTtr
using M3 = Eigen::Matrix3d;
constexpr double kNegInf = -std::numeric_limits<double>::infinity();

struct Gauss {
    V3 mean = V3::Zero();
    M3 L = M3::Identity();  // lower Cholesky factor of the covariance
    double logNorm = 0;     // log det L (the 2 pi part cancels in every ratio)
    double logPdf(const V3& x) const {
        const V3 z = L.triangularView<Eigen::Lower>().solve(x - mean);
        return -0.5 * z.squaredNorm() - logNorm;
    }
};

Gauss makeGauss(const V3& mean, const M3& cov) {
    Gauss g;
    g.mean = mean;
    Eigen::LLT<M3> llt(cov);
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
struct Mixture {
    Gauss prior;
    std::vector<Gauss> fitted;
    double priorShare = 1.0;
    double logPdf(const V3& x) const {
        double l = std::log(priorShare) + prior.logPdf(x);
        if (fitted.empty()) return l;
        const double each = std::log((1.0 - priorShare) / static_cast<double>(fitted.size()));
        for (const Gauss& g : fitted) l = logSumExp2(l, each + g.logPdf(x));
        return l;
    }
    V3 draw(std::mt19937_64& rng) const {
        std::normal_distribution<double> n01(0.0, 1.0);
        std::uniform_real_distribution<double> u01(0.0, 1.0);
        const V3 z(n01(rng), n01(rng), n01(rng));
        const Gauss* g = &prior;
        if (!fitted.empty() && u01(rng) >= priorShare) {
            const auto j = std::min(fitted.size() - 1, static_cast<std::size_t>(u01(rng) * fitted.size()));
            g = &fitted[j];
        }
        return g->mean + g->L * z;
    }
};

// Per-sample log-weights summed over samples without overflow: S = sum e^(l - M) etc.
struct Accumulator {
    std::vector<double> M, S, S2, D;
    explicit Accumulator(std::size_t n) : M(n, kNegInf), S(n, 0.0), S2(n, 0.0), D(n, 0.0) {}
    void add(std::size_t k, double l, double x) {
        if (l > M[k]) {
            const double c = M[k] == kNegInf ? 0.0 : std::exp(M[k] - l);
            S[k] = S[k] * c + 1.0;
            S2[k] = S2[k] * c * c + 1.0;
            D[k] = D[k] * c + x;
            M[k] = l;
        } else {
            const double w = std::exp(l - M[k]);
            S[k] += w;
            S2[k] += w * w;
            D[k] += w * x;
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
            M[k] = m;
        }
    }
};

// The learned-parameter prior's sd (ln h-scale, ln Cv-scale, dTtr), after the settings' checks.
V3 checkedPriorSd(const MaterialParams& nominal, const RecordSettings& rec, const OracleSettings& set) {
    if (!(rec.noiseR_ohm > 0) || !(rec.rate_Hz > 0) || !(rec.substep_s > 0))
        throw std::invalid_argument("bayes oracle: the noise, the rate and the sub-step must be > 0");
    if (set.samplesPerStage < 16 || set.stages < 1 || set.finalSamples < 16)
        throw std::invalid_argument("bayes oracle: at least 16 samples per stage and in the final pass, and one stage");
    if (!(set.inflation >= 1) || !(set.priorShare > 0 && set.priorShare <= 1) || !(set.checkpointEvery_s > 0))
        throw std::invalid_argument("bayes oracle: inflation >= 1, prior share in (0, 1], checkpoint spacing > 0");
    const ParameterUncertainty& u = nominal.uncertainty;
    const V3 priorSd(u.h_rel_sd, u.Cv_rel_sd, u.transformation_T_sd_C);
    if (!(priorSd.array() > 0).all())
        throw std::invalid_argument("bayes oracle: the filter's set must give h, Cv and temperature spreads > 0");
    return priorSd;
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

// The importance samples of the adaptation: theta, its log prior and the log-likelihood of
// the record up to each checkpoint.
struct AdaptationSamples {
    std::vector<V3> th;
    std::vector<double> lp;
    std::vector<std::vector<double>> llCp;
};

// The next proposal: per checkpoint, a Gaussian fitted to the samples weighted by their
// posterior at that checkpoint (over the balance-heuristic proposal of all stages so far),
// inflated, next to the prior's share.
Mixture fitNextProposal(const AdaptationSamples& a, const std::vector<Mixture>& stages, const Gauss& prior,
                        std::size_t nCheckpoints, const V3& priorSd, const OracleSettings& set) {
    const std::size_t n = a.th.size();
    std::vector<double> lq(n);
    for (std::size_t i = 0; i < n; ++i) {  // balance heuristic: equal counts per stage
        double l = kNegInf;
        for (const Mixture& m : stages) l = logSumExp2(l, m.logPdf(a.th[i]));
        lq[i] = l - std::log(static_cast<double>(stages.size()));
    }
    Mixture next;
    next.prior = prior;
    next.priorShare = set.priorShare;
    for (std::size_t c = 0; c < nCheckpoints; ++c) {
        std::vector<double> w(n);
        double mx = kNegInf;
        for (std::size_t i = 0; i < n; ++i) mx = std::max(mx, w[i] = a.lp[i] - lq[i] + a.llCp[i][c]);
        double sw = 0;
        V3 mean = V3::Zero();
        for (std::size_t i = 0; i < n; ++i) {
            w[i] = std::exp(w[i] - mx);
            sw += w[i];
            mean += w[i] * a.th[i];
        }
        mean /= sw;
        M3 cov = M3::Zero();
        for (std::size_t i = 0; i < n; ++i) cov += w[i] * (a.th[i] - mean) * (a.th[i] - mean).transpose();
        cov = cov / sw * set.inflation;
        // A floor of 1 % of the prior's spread keeps a component fitted to a handful of
        // samples from collapsing onto one.
        cov.diagonal() += (0.01 * priorSd).array().square().matrix();
        next.fitted.push_back(makeGauss(mean, cov));
    }
    return next;
}

// The final pass: draws from the last proposal, each run streamed into per-sample
// accumulators (per thread and per half, even / odd draws), merged at the end.
struct FinalPass {
    std::vector<V3> thF;
    std::vector<double> lastF;  // each draw's log-weight after the whole record
    Accumulator half[2] = {Accumulator(0), Accumulator(0)};
    Accumulator all{0};
};

template <class RunWire>
FinalPass finalPass(const Mixture& finalMix, const Gauss& prior, std::size_t nF, unsigned threads, std::size_t K,
                    const std::vector<double>& Rmeas, const std::vector<double>& inv2r, std::mt19937_64& rng,
                    const RunWire& runWire) {
    FinalPass fin;
    std::vector<V3>& thF = fin.thF;
    std::vector<double>& lastF = fin.lastF;
    thF.resize(nF);
    lastF.resize(nF);
    std::vector<double> baseF(nF);
    for (std::size_t i = 0; i < nF; ++i) {
        thF[i] = finalMix.draw(rng);
        baseF[i] = prior.logPdf(thF[i]) - finalMix.logPdf(thF[i]);
    }
    std::vector<Accumulator> acc(2 * threads, Accumulator(K));
    numerics::parallelFor(threads, nF, [&](std::size_t t, std::size_t i) {
        Accumulator& part = acc[2 * t + (i % 2)];
        double ll = 0;
        runWire(thF[i], [&](std::size_t k, double R, double d) {
            if (std::isfinite(Rmeas[k])) ll -= (Rmeas[k] - R) * (Rmeas[k] - R) * inv2r[k];
            part.add(k, baseF[i] + ll, d);
        });
        lastF[i] = baseF[i] + ll;
    });
    fin.half[0] = Accumulator(K);
    fin.half[1] = Accumulator(K);
    for (unsigned t = 0; t < threads; ++t) {
        fin.half[0].merge(acc[2 * t]);
        fin.half[1].merge(acc[2 * t + 1]);
    }
    fin.all = fin.half[0];
    fin.all.merge(fin.half[1]);
    return fin;
}

// Per-sample estimate, effective sample size, RMSE and max error against the truth, and the
// RMSE of each half of the final samples (their spread shows the Monte-Carlo error).
void scoreAgainstTruth(const Accumulator& all, const Accumulator (&half)[2], OracleResult& res) {
    const std::size_t K = all.M.size();
    double se = 0, seH[2] = {0, 0};
    res.minEss = std::numeric_limits<double>::infinity();
    res.delta_mm.resize(K);
    res.ess.resize(K);
    for (std::size_t k = 0; k < K; ++k) {
        res.delta_mm[k] = all.D[k] / all.S[k];
        res.ess[k] = all.S[k] * all.S[k] / all.S2[k];
        if (res.ess[k] < res.minEss) {
            res.minEss = res.ess[k];
            res.minEssAt_s = res.t_s[k];
        }
        const double e = res.delta_mm[k] - res.deltaTrue_mm[k];
        se += e * e;
        res.maxErr_mm = std::max(res.maxErr_mm, std::abs(e));
        for (int h = 0; h < 2; ++h) {
            const double eh = half[h].D[k] / half[h].S[k] - res.deltaTrue_mm[k];
            seH[h] += eh * eh;
        }
    }
    const double n = static_cast<double>(std::max<std::size_t>(K, 1));
    res.rmse_mm = std::sqrt(se / n);
    for (int h = 0; h < 2; ++h) res.rmseHalves_mm[h] = std::sqrt(seH[h] / n);
}

// The posterior mean and sd of theta after the whole record, from the final samples'
// log-weights.
void posteriorOfTheta(const std::vector<V3>& thF, const std::vector<double>& lastF, OracleResult& res) {
    const double mx = *std::max_element(lastF.begin(), lastF.end());
    double sw = 0;
    V3 mean = V3::Zero(), sq = V3::Zero();
    for (std::size_t i = 0; i < thF.size(); ++i) {
        const double w = std::exp(lastF[i] - mx);
        sw += w;
        mean += w * thF[i];
        sq += w * thF[i].cwiseProduct(thF[i]);
    }
    mean /= sw;
    const V3 var = (sq / sw - mean.cwiseProduct(mean)).cwiseMax(0.0);
    res.posteriorMean = res.truth;
    res.posteriorSd.setZero();
    for (int j = 0; j < 3; ++j) {
        res.posteriorMean(j) = mean(j);
        res.posteriorSd(j) = std::sqrt(var(j));
    }
}

// The smoothed estimate: each final sample run again, its displacement weighted by its weight
// after the whole record (lastF), streamed per thread and per half (even / odd draws).
template <class RunWire>
void smoothedPass(const FinalPass& fin, unsigned threads, std::size_t K, const RunWire& runWire, OracleResult& res) {
    const std::size_t nF = fin.thF.size();
    const double mx = *std::max_element(fin.lastF.begin(), fin.lastF.end());
    std::vector<double> w(nF);
    double sw[2] = {0, 0}, sw2 = 0;
    for (std::size_t i = 0; i < nF; ++i) {
        w[i] = std::exp(fin.lastF[i] - mx);
        sw[i % 2] += w[i];
        sw2 += w[i] * w[i];
    }
    std::vector<std::vector<double>> part(2 * threads, std::vector<double>(K, 0.0));
    numerics::parallelFor(threads, nF, [&](std::size_t t, std::size_t i) {
        std::vector<double>& d = part[2 * t + (i % 2)];
        runWire(fin.thF[i], [&](std::size_t k, double, double delta) { d[k] += w[i] * delta; });
    });
    res.smoothedDelta_mm.assign(K, 0.0);
    double se = 0, seH[2] = {0, 0};
    for (std::size_t k = 0; k < K; ++k) {
        double h[2] = {0, 0};
        for (unsigned t = 0; t < threads; ++t)
            for (int j = 0; j < 2; ++j) h[j] += part[2 * t + j][k];
        res.smoothedDelta_mm[k] = (h[0] + h[1]) / (sw[0] + sw[1]);
        const double e = res.smoothedDelta_mm[k] - res.deltaTrue_mm[k];
        se += e * e;
        res.smoothedMaxErr_mm = std::max(res.smoothedMaxErr_mm, std::abs(e));
        for (int j = 0; j < 2; ++j) {
            const double eh = h[j] / sw[j] - res.deltaTrue_mm[k];
            seH[j] += eh * eh;
        }
    }
    const double n = static_cast<double>(std::max<std::size_t>(K, 1));
    res.smoothedRmse_mm = std::sqrt(se / n);
    for (int j = 0; j < 2; ++j) res.smoothedRmseHalves_mm[j] = std::sqrt(seH[j] / n);
    res.smoothedEss = (sw[0] + sw[1]) * (sw[0] + sw[1]) / sw2;
    res.runs += nF;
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

} // namespace

namespace {

// What the oracle is judged on: the measured R per sample (NaN: none), 1 / (2 var) of each, and
// the truth's displacement, on the time grid of the noiseless runs (sample k at k / rate).
struct JudgedRecord {
    std::vector<double> t_s, Rmeas, inv2r, deltaTrue_mm;
};

// Adaptive importance sampling of the learned parameters theta against one noisy record: a few
// adaptation stages that fit the proposal to the posterior at the checkpoints, a streamed final
// pass, then the scores and the posterior of theta. `clean` runs the set moved by theta through
// `wave` without noise.
OracleResult sampleTheta(const MaterialParams& plant, const MaterialParams& nominal, SystemKind system,
                         const Waveform& wave, const SimulatedExperimentOptions& clean, const JudgedRecord& jr,
                         double rate_Hz, const V3& priorSd, const OracleSettings& set) {
    const unsigned threads = std::max(1u, set.threads ? set.threads : std::thread::hardware_concurrency());
    OracleResult res;
    res.t_s = jr.t_s;
    res.deltaTrue_mm = jr.deltaTrue_mm;
    const std::vector<double>& Rmeas = jr.Rmeas;
    const std::vector<double>& inv2r = jr.inv2r;
    const std::size_t K = Rmeas.size();
    if (K < 2) throw std::invalid_argument("bayes oracle: the waveform gives no record (duration 0)");
    res.truth = thetaBetween(nominal, plant, system);

    // One noiseless run of the set moved by theta; onRow(k, R_k, delta_k).
    RunProgress progress(set);
    const auto runWire = [&](const V3& th, const std::function<void(std::size_t, double, double)>& onRow) {
        ThetaVec full = res.truth;  // R_s, the stiffness, ρA, ρM, σ0: the truth's (the oracle knows them)
        full(kLnH) = th(0);
        full(kLnCv) = th(1);
        full(kDTtr) = th(2);
        std::size_t k = 0;
        runSimulatedExperiment(SmaModel(applyTheta(nominal, system, full), system), wave, clean,
                               [&](const ExperimentRow& r) {
                                   if (k < K) onRow(k, r.R_true_ohm, r.delta_true_mm);
                                   ++k;
                               });
        progress.ran();
    };
    const std::vector<std::size_t> checkpoints = checkpointsOf(res.t_s, K, rate_Hz, set);
    Mixture priorOnly;
    priorOnly.prior = makeGauss(V3::Zero(), priorSd.array().square().matrix().asDiagonal());
    std::vector<Mixture> stages{priorOnly};
    std::mt19937_64 rng(set.rngSeed);

    // Adaptation: each stage draws from the latest proposal and scores every draw.
    AdaptationSamples a;
    for (int s = 0; s < set.stages; ++s) {
        if (s > 0) stages.push_back(fitNextProposal(a, stages, priorOnly.prior, checkpoints.size(), priorSd, set));
        const std::size_t base = a.th.size(), n = static_cast<std::size_t>(set.samplesPerStage);
        for (std::size_t i = 0; i < n; ++i) {
            a.th.push_back(stages.back().draw(rng));
            a.lp.push_back(priorOnly.prior.logPdf(a.th.back()));
        }
        a.llCp.resize(base + n);
        numerics::parallelFor(threads, n, [&](std::size_t, std::size_t i) {
            std::vector<double>& out = a.llCp[base + i];
            out.assign(checkpoints.size(), 0.0);
            double ll = 0;
            std::size_t c = 0;
            runWire(a.th[base + i], [&](std::size_t k, double R, double) {
                if (std::isfinite(Rmeas[k])) ll -= (Rmeas[k] - R) * (Rmeas[k] - R) * inv2r[k];
                while (c < checkpoints.size() && checkpoints[c] == k) out[c++] = ll;
            });
            for (; c < checkpoints.size(); ++c) out[c] = ll;
        });
        res.runs += n;
    }
    const Mixture finalMix = fitNextProposal(a, stages, priorOnly.prior, checkpoints.size(), priorSd, set);

    const FinalPass fin = finalPass(finalMix, priorOnly.prior, static_cast<std::size_t>(set.finalSamples), threads,
                                    K, Rmeas, inv2r, rng, runWire);
    res.runs += fin.thF.size();
    scoreAgainstTruth(fin.all, fin.half, res);
    posteriorOfTheta(fin.thF, fin.lastF, res);
    if (set.smoothed) smoothedPass(fin, threads, K, runWire, res);
    return res;
}

} // namespace

OracleResult bayesOracle(const MaterialParams& plant, const MaterialParams& nominal, SystemKind system,
                         const Waveform& wave, std::uint64_t recordSeed, const RecordSettings& rec,
                         const OracleSettings& set) {
    const V3 priorSd = checkedPriorSd(nominal, rec, set);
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
    return sampleTheta(plant, nominal, system, wave, clean, jr, rec.rate_Hz, priorSd, set);
}

OracleResult bayesOracleOnRecord(const MaterialParams& plant, const MaterialParams& nominal, SystemKind system,
                                 const OracleRecord& record, const RecordSettings& rec, const OracleSettings& set) {
    const V3 priorSd = checkedPriorSd(nominal, rec, set);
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
    return sampleTheta(plant, nominal, system, wave, clean, jr, rec.rate_Hz, priorSd, set);
}


} // namespace sma::analysis
