#include "estimators/smoother_estimator.h"

#include <cmath>

#include "estimators/manifold_smoother.h"
#include "estimators/offline_run.h"
#include "estimators/time_gap_guard.h"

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
    SelfsenseEstimator pass = forward_;
    pass.reset();
    for (std::size_t k = a; k < b; ++k) out_[k] = pass.step(sampleAt(in, k));
    const auto p = pass.probabilities();
    constexpr int K = SelfsenseEstimator::kHypotheses;
    std::vector<std::vector<SmoothedStep>> smoothed(K);
    std::array<double, K> w{};
    std::array<double, K> floor2{};
    double wsum = 0;
    for (int h = 0; h < K; ++h) {
        if (p[h] < kMinWeight) continue;
        ManifoldUkf f = pass.hypothesis(h);
        f.reset();
        std::vector<ManifoldStepRecord> rec;
        rec.reserve(b - a);
        f.setRecorder(&rec);
        for (std::size_t k = a; k < b; ++k) f.step(sampleAt(in, k));
        if (rec.size() != b - a) continue;  // cannot happen: one record per step
        smoothed[h] = smoothManifoldSteps(rec);
        w[h] = p[h];
        floor2[h] = f.deltaFloor_mm() * f.deltaFloor_mm();
        wsum += p[h];
    }
    if (!(wsum > 0)) return;  // nothing smoothed: the forward estimates stand
    const double bandKs = forward_.options().stiffBandFloor;
    for (std::size_t k = a; k < b; ++k) {
        Estimate& e = out_[k];
        if (e.diverged) continue;
        double d = 0, T = 0;
        std::array<double, 5> par{};
        for (int h = 0; h < K; ++h) {
            if (w[h] <= 0) continue;
            const SmoothedStep& s = smoothed[h][k - a];
            d += w[h] / wsum * s.delta_mm;
            T += w[h] / wsum * s.x(0);
            par[0] += w[h] / wsum * std::exp(s.x(1));
            par[1] += w[h] / wsum * std::exp(s.x(2));
            par[2] += w[h] / wsum * s.x(3);
            par[3] += w[h] / wsum * s.x(4);
            par[4] += w[h] / wsum * std::exp(s.x(5));
        }
        double var = 0, PT = 0;
        for (int h = 0; h < K; ++h) {
            if (w[h] <= 0) continue;
            const SmoothedStep& s = smoothed[h][k - a];
            var += w[h] / wsum * (s.varDelta + kFloorShare2 * floor2[h] + (s.delta_mm - d) * (s.delta_mm - d));
            PT += w[h] / wsum * (s.Pdiag(0) + (s.x(0) - T) * (s.x(0) - T));
        }
        e.delta_mm = d;
        e.delta_sd_mm = std::sqrt(var + kFloorShare2 * bandKs * bandKs * d * d);
        e.T_C = T;
        e.P_T = PT;
        for (int i = 0; i < 5; ++i) e.params[static_cast<std::size_t>(i)] = par[static_cast<std::size_t>(i)];
        e.params[5] = p[3] + p[4];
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
