#include "estimators/smoother_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "estimators/offline_run.h"
#include "estimators/time_gap_guard.h"
#include "numerics/parallel_for.h"

namespace sma::est {

SmootherEstimator::SmootherEstimator(const SmaModel& model, const EstimatorSettings& settings,
                                     const SelfsenseOptions& opt, const SmootherOptions& sopt)
    : sopt_(sopt), model_(model), settings_(settings), forward_(model, settings, opt) {}

void SmootherEstimator::reset() {
    // The prepared estimates stay: TimeGapGuard resets at each gap while they are handed out.
    forward_.reset();
}

void SmootherEstimator::prepare(const EstimationInput& in) {
    out_.assign(in.t.size(), Estimate{});
    std::size_t a = 0;
    for (std::size_t k = 1; k <= in.t.size(); ++k)
        if (k == in.t.size() || isTimeGap(in.t[k - 1], in.t[k])) {
            smoothSegment(in, a, k);
            a = k;
        }
    cursor_ = 0;
    inSync_ = true;
    forward_.reset();
}

namespace {
// The smoothed band keeps 0.12 of selfsense's floors (model error 0.01 mm, stiffness 2 %): the
// smoothed spread alone is too narrow (evaluate, seeds 21-22, truth inside ±1σ / ±2σ: constant
// chain 0.61 / 0.72, rig 0.56 / 0.72), the full floors far too wide (0.999 / 1.000 and 0.984 /
// 0.999); at 0.12: 0.82 / 0.96 and 0.77 / 0.91 (0.5: 0.99 / 1.00, 0.2: 0.92 / 0.99 constant).
constexpr double kFloorShare2 = 0.12 * 0.12;

// How much better (log-likelihood, nats) the second pass must explain R to replace the first: its
// prior is the first pass's result, so a small gain is the data counted twice. Rig, seeds 21-25, all
// four waveforms, ratio selfsense / smoother (first pass alone: h1.3 1.66, h0.9 0.99, cv0.9 1.28,
// T+5 1.86, pooled 1.34): at 0, h1.3 1.83 but h0.9 0.86, cv0.9 0.94, T+5 1.72, pooled 1.18 (passes on
// the square wave's flat ridge, gaining 0.2-7 nats, moved along it); at 5, h1.3 1.85 and the rest
// as the first pass; at 10, h1.3 1.78; at 20 nothing is replaced (docs/decisions.md, entry 73).
constexpr double kSecondPassMargin = 5.0;

Sample sampleAt(const EstimationInput& in, std::size_t k) {
    Sample s{in.t[k], in.V[k], in.R[k]};
    if (in.Rvar) s.R_var_ohm2 = (*in.Rvar)[k];
    return s;
}
} // namespace

void SmootherEstimator::smoothSegment(const EstimationInput& in, std::size_t a, std::size_t b) {
    constexpr int K = SelfsenseEstimator::kHypotheses;
    SelfsenseEstimator pass = forward_;
    pass.reset();
    // Each hypothesis as it stood at the start of every block: the backward pass re-runs one
    // block at a time from there, recording its steps, so the records of a block (~1 KB a step)
    // are all it holds at once (an hour of them was 0.36 GB per hypothesis, and writing them
    // cost a third of the smoother's time in page faults and cache misses).
    std::array<std::vector<ManifoldUkf>, K> checkpoints;
    forwardPass(in, a, b, pass, checkpoints);
    const auto p = pass.probabilities();
    secondPass(in, a, b, pass, p, checkpoints);
    Mixture mix;
    std::vector<int> smoothed;  // the hypotheses that carry weight
    for (int h = 0; h < K; ++h) {
        if (p[h] < kMinWeight) continue;
        mix.w[h] = p[h];
        mix.floor2[h] = pass.hypothesis(h).deltaFloor_mm() * pass.hypothesis(h).deltaFloor_mm();
        mix.wsum += p[h];
        smoothed.push_back(h);
    }
    if (!(mix.wsum > 0)) return;  // nothing smoothed: the forward estimates stand
    mix.p = p;
    std::array<ManifoldBackwardPass, K> backward;
    std::array<std::vector<ManifoldStepRecord>, K> rec;
    for (int h : smoothed) rec[h].reserve(kBlock);
    for (std::size_t j = checkpoints[0].size(); j-- > 0;) {
        const std::size_t k0 = a + j * kBlock, k1 = std::min(b, k0 + kBlock);
        numerics::parallelFor(threads_, smoothed.size(), [&](std::size_t, std::size_t i) {
            const int h = smoothed[i];
            ManifoldUkf& f = checkpoints[h][j];  // used up: it is not needed again
            rec[h].clear();
            f.setRecorder(&rec[h]);
            for (std::size_t k = k0; k < k1; ++k) f.step(sampleAt(in, k));
            backward[h].smoothBlock(rec[h], mix.smoothed[h]);
        });
        mixBlock(mix, k0, k1);
    }
}

// A's terms that carry weight, each run again from its first pass's end (the prior re-centred on
// that posterior mean of ln a_h, ln a_c and dTtr with A's stated spreads; R_s and the stiffness
// from the term's prior) and kept in place of the first pass where its whole-record innovation
// log-likelihood is the higher. The first pass's unscented update can follow the first onset's
// innovations along the h-Cv-dTtr ridge far from where the whole record puts the wire (rig h1.3
// thesis-full seed 35: h x 1.60, Cv x 0.86, dTtr -7.7 degC against the exact posterior's 1.33,
// 0.985, -0.7); started there, the pass meets the first onset from the other side and ends near
// the record's posterior (1.36, 0.96, -1.8). Unguarded it is a lottery (rig, seeds 21-25, T+5
// thesis-partial seed 23: 0.98 mm; pooled 1.34 -> 0.10x selfsense): the second pass is kept only
// where its log-likelihood beats the first's by kSecondPassMargin (docs/decisions.md, entry 73).
void SmootherEstimator::secondPass(const EstimationInput& in, std::size_t a, std::size_t b,
                                   const SelfsenseEstimator& pass, const std::array<double, SelfsenseEstimator::kHypotheses>& p,
                                   std::array<std::vector<ManifoldUkf>, SelfsenseEstimator::kHypotheses>& checkpoints) {
    secondPass_.fill(SecondPass::NotRun);
    if (!sopt_.secondPass) return;
    const ManifoldPriors& stated = forward_.options().learned;
    std::vector<int> todo;
    std::vector<ManifoldUkf> filters;
    for (int h : SelfsenseEstimator::kLearnedTerms) {
        if (p[static_cast<std::size_t>(h)] < kMinWeight) continue;
        const kf::Vec<ManifoldUkf::N>& x = pass.hypothesis(h).belief().x;
        ManifoldPriors pr = pass.hypothesis(h).priors();
        pr.lnAh_mean = x(ManifoldUkf::kLnAh);
        pr.lnAc_mean = x(ManifoldUkf::kLnAc);
        pr.dTtr_mean_C = x(ManifoldUkf::kDTtr);
        pr.lnAh_sd = stated.lnAh_sd;
        pr.lnAc_sd = stated.lnAc_sd;
        pr.dTtr_sd_C = stated.dTtr_sd_C;
        todo.push_back(h);
        filters.emplace_back(model_, settings_, pr);
    }
    numerics::parallelFor(threads_, todo.size(), [&](std::size_t, std::size_t i) {
        const auto h = static_cast<std::size_t>(todo[i]);
        std::vector<ManifoldUkf> cp;
        ManifoldUkf& f = filters[i];
        double logL = 0;
        for (std::size_t k0 = a; k0 < b; k0 += kBlock) {
            cp.push_back(f);
            for (std::size_t k = k0; k < std::min(b, k0 + kBlock); ++k)
                logL += SelfsenseEstimator::innovationLogLikelihood(f.step(sampleAt(in, k)), f.lastS());
        }
        secondPass_[h] = logL > logL_[h] + kSecondPassMargin ? SecondPass::Kept : SecondPass::Rejected;
        if (secondPass_[h] == SecondPass::Kept) checkpoints[h] = std::move(cp);
    });
}

// selfsense over samples [a, b), its hypotheses stepped a block at a time on threads_ threads
// (they are independent until their innovations weigh them) and the checkpoints taken.
void SmootherEstimator::forwardPass(const EstimationInput& in, std::size_t a, std::size_t b, SelfsenseEstimator& pass,
                                    std::array<std::vector<ManifoldUkf>, SelfsenseEstimator::kHypotheses>& checkpoints) {
    constexpr int K = SelfsenseEstimator::kHypotheses;
    std::array<std::vector<Estimate>, K> est;
    std::array<std::vector<double>, K> S;
    logL_.fill(0.0);
    for (int h = 0; h < K; ++h) {
        est[h].resize(kBlock);
        S[h].resize(kBlock);
    }
    for (std::size_t k0 = a; k0 < b; k0 += kBlock) {
        const std::size_t k1 = std::min(b, k0 + kBlock);
        for (int h = 0; h < K; ++h) checkpoints[h].push_back(pass.hypothesis(h));
        numerics::parallelFor(threads_, K, [&](std::size_t, std::size_t h) {
            ManifoldUkf& f = pass.hypothesisToStep(static_cast<int>(h));
            for (std::size_t k = k0; k < k1; ++k) {
                est[h][k - k0] = f.step(sampleAt(in, k));
                S[h][k - k0] = f.lastS();
                logL_[h] += SelfsenseEstimator::innovationLogLikelihood(est[h][k - k0], S[h][k - k0]);
            }
        });
        for (std::size_t k = k0; k < k1; ++k) {
            std::array<const Estimate*, K> e{};
            std::array<double, K> s{};
            for (int h = 0; h < K; ++h) {
                e[h] = &est[h][k - k0];
                s[h] = S[h][k - k0];
            }
            out_[k] = pass.combine(sampleAt(in, k), e, s);
        }
    }
}

// The estimates of samples [k0, k1) from the smoothed hypotheses of that block.
void SmootherEstimator::mixBlock(const Mixture& mix, std::size_t k0, std::size_t k1) {
    constexpr int K = SelfsenseEstimator::kHypotheses;
    const double bandKs = forward_.options().stiffBandFloor;
    const auto& w = mix.w;
    const double wsum = mix.wsum;
    for (std::size_t k = k0; k < k1; ++k) {
        Estimate& e = out_[k];
        if (e.diverged) continue;
        double d = 0, T = 0;
        std::array<double, 5> par{};
        double dsigma0 = 0;  // P's pre-stress shift, 0 in the others
        for (int h = 0; h < K; ++h) {
            if (w[h] <= 0) continue;
            const SmoothedStep& s = mix.smoothed[h][k - k0];
            d += w[h] / wsum * s.delta_mm;
            T += w[h] / wsum * s.x(0);
            par[0] += w[h] / wsum * std::exp(s.x(1));
            // P's Cv slot is a pre-stress shift (its Cv the set's).
            const bool prestress = forward_.hypothesis(h).priors().learnsSigma0();
            par[1] += w[h] / wsum * (prestress ? 1.0 : std::exp(s.x(2)));
            par[2] += w[h] / wsum * s.x(3);
            par[3] += w[h] / wsum * s.x(4);
            par[4] += w[h] / wsum * std::exp(s.x(5));
            if (prestress) dsigma0 += w[h] / wsum * s.x(2);
        }
        double var = 0, PT = 0;
        for (int h = 0; h < K; ++h) {
            if (w[h] <= 0) continue;
            const SmoothedStep& s = mix.smoothed[h][k - k0];
            var += w[h] / wsum * (s.varDelta + kFloorShare2 * mix.floor2[h] + (s.delta_mm - d) * (s.delta_mm - d));
            PT += w[h] / wsum * (s.Pdiag(0) + (s.x(0) - T) * (s.x(0) - T));
        }
        e.delta_mm = d;
        e.delta_sd_mm = std::sqrt(var + kFloorShare2 * bandKs * bandKs * d * d);
        e.T_C = T;
        e.P_T = PT;
        for (int i = 0; i < 5; ++i) e.params[static_cast<std::size_t>(i)] = par[static_cast<std::size_t>(i)];
        e.params[5] = mix.p[3] + mix.p[4];
        e.params[6] = dsigma0;
        e.paramsSd[6] = std::numeric_limits<double>::quiet_NaN();  // the smoothed mixture keeps no sd of it
    }
}

const Estimate& SmootherEstimator::step(const Sample& s) {
    // TimeGapGuard does not pass on samples without a finite time: their entries are skipped.
    while (inSync_ && cursor_ < out_.size() && !std::isfinite(out_[cursor_].t_s)) ++cursor_;
    if (inSync_ && cursor_ < out_.size() && out_[cursor_].t_s == s.t_s) {
        estimate_ = out_[cursor_++];
        return estimate_;
    }
    inSync_ = false;  // not the prepared record: filter it causally
    estimate_ = forward_.step(s);
    return estimate_;
}

} // namespace sma::est
