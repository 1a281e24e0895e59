#include "estimators/smoother_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "estimators/offline_run.h"
#include "estimators/time_gap_guard.h"
#include "numerics/parallel_for.h"

namespace sma::est {

SmootherEstimator::SmootherEstimator(const SmaModel& model, const EstimatorSettings& settings,
                                     const SelfsenseOptions& opt)
    : forward_(model, settings, opt) {}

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

// selfsense over samples [a, b), its hypotheses stepped a block at a time on threads_ threads
// (they are independent until their innovations weigh them) and the checkpoints taken.
void SmootherEstimator::forwardPass(const EstimationInput& in, std::size_t a, std::size_t b, SelfsenseEstimator& pass,
                                    std::array<std::vector<ManifoldUkf>, SelfsenseEstimator::kHypotheses>& checkpoints) {
    constexpr int K = SelfsenseEstimator::kHypotheses;
    std::array<std::vector<Estimate>, K> est;
    std::array<std::vector<double>, K> S;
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
            par[1] += w[h] / wsum * (forward_.hypothesis(h).priors().learnsSigma0() ? 1.0 : std::exp(s.x(2)));
            par[2] += w[h] / wsum * s.x(3);
            par[3] += w[h] / wsum * s.x(4);
            par[4] += w[h] / wsum * std::exp(s.x(5));
            if (forward_.hypothesis(h).priors().learnsSigma0()) dsigma0 += w[h] / wsum * s.x(2);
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
