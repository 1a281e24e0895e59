#include "estimators/smoother_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "estimators/offline_run.h"
#include "estimators/parameter_bank.h"
#include "estimators/time_gap_guard.h"
#include "numerics/parallel_for.h"

namespace sma::est {

SmootherEstimator::SmootherEstimator(const SmaModel& model, const EstimatorSettings& settings,
                                     const SelfsenseOptions& opt, const SmootherOptions& smoothing)
    : smoothing_(smoothing), forward_(model, settings, opt) {}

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

namespace {
// A's terms (A-, A+, A0): the hypotheses that learn the heat balance, which the bank replaces.
constexpr std::array<int, 3> kLearned{0, 1, 5};
bool isLearned(int h) { return std::find(kLearned.begin(), kLearned.end(), h) != kLearned.end(); }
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
    double pA = 0;
    for (int h : kLearned) pA += p[h];
    std::vector<Smoothed> filters;  // the filters that carry weight
    if (smoothing_.bank && pA >= kMinWeight) filters = bankMembers(in, a, b, pass, pA);
    const bool bank = !filters.empty();  // else the record pins A's heat balance: its terms stand
    for (int h = 0; h < K; ++h) {
        if (p[h] < kMinWeight || (bank && isLearned(h))) continue;
        Smoothed f;
        f.w = p[h];
        f.floor2 = pass.hypothesis(h).deltaFloor_mm() * pass.hypothesis(h).deltaFloor_mm();
        f.checkpoints = std::move(checkpoints[h]);
        filters.push_back(std::move(f));
    }
    if (filters.empty()) return;  // nothing smoothed: the forward estimates stand
    for (auto& f : filters) f.rec.reserve(kBlock);
    std::vector<ManifoldBackwardPass> backward(filters.size());
    const std::size_t blocks = filters.front().checkpoints.size();
    for (std::size_t j = blocks; j-- > 0;) {
        const std::size_t k0 = a + j * kBlock, k1 = std::min(b, k0 + kBlock);
        numerics::parallelFor(threads_, filters.size(), [&](std::size_t, std::size_t i) {
            Smoothed& s = filters[i];
            ManifoldUkf& f = s.checkpoints[j];  // used up: it is not needed again
            s.rec.clear();
            f.setRecorder(&s.rec);
            for (std::size_t k = k0; k < k1; ++k) f.step(sampleAt(in, k));
            backward[i].smoothBlock(s.rec, s.out);
        });
        mixBlock(filters, p, k0, k1);
    }
}

std::vector<SmootherEstimator::Smoothed> SmootherEstimator::bankMembers(const EstimationInput& in, std::size_t a,
                                                                       std::size_t b, const SelfsenseEstimator& pass,
                                                                       double pA) const {
    std::vector<const ManifoldUkf*> terms;
    std::vector<double> w;
    const auto p = pass.probabilities();
    for (int h : kLearned) {
        terms.push_back(&pass.hypothesis(h));
        w.push_back(p[h]);
    }
    const double len = ridgeLength(terms, w);
    if (len < smoothing_.bankMinRidge) return {};
    const std::vector<BankMember> bank = ridgeBank(terms, w, smoothing_.bankMembers, smoothing_.bankSpacing);
    // Each member runs the whole stretch from its start (A0's filter: the set's h as the
    // reference), keeping its checkpoints and its innovation log-likelihood.
    std::vector<Smoothed> members(bank.size());
    std::vector<double> logW(bank.size());
    numerics::parallelFor(threads_, bank.size(), [&](std::size_t, std::size_t i) {
        ManifoldUkf f = forward_.hypothesis(kLearned.back());
        f.startParametersFrom(bank[i].start);
        double logL = 0;
        for (std::size_t k0 = a; k0 < b; k0 += kBlock) {
            members[i].checkpoints.push_back(f);
            const std::size_t k1 = std::min(b, k0 + kBlock);
            for (std::size_t k = k0; k < k1; ++k) {
                const Estimate& e = f.step(sampleAt(in, k));
                if (e.diverged) logL = -std::numeric_limits<double>::infinity();
                logL += innovationLogLikelihood(e, f.lastS());
            }
        }
        logW[i] = logL + bank[i].logPrior;
    });
    const double m = *std::max_element(logW.begin(), logW.end());
    double sum = 0;
    for (double& l : logW) sum += l = std::isfinite(m) ? std::exp(l - m) : 0.0;
    std::vector<Smoothed> kept;
    const double floor = forward_.hypothesis(kLearned.back()).deltaFloor_mm();
    for (std::size_t i = 0; i < members.size(); ++i) {
        const double wi = sum > 0 ? pA * logW[i] / sum : 0.0;
        if (wi < kMinWeight) continue;
        members[i].w = wi;
        members[i].floor2 = floor * floor;
        kept.push_back(std::move(members[i]));
    }
    return kept;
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

// The estimates of samples [k0, k1) from the smoothed filters of that block.
void SmootherEstimator::mixBlock(const std::vector<Smoothed>& filters,
                                 const std::array<double, SelfsenseEstimator::kHypotheses>& p, std::size_t k0,
                                 std::size_t k1) {
    const double bandKs = forward_.options().stiffBandFloor;
    double wsum = 0;
    for (const auto& f : filters) wsum += f.w;
    for (std::size_t k = k0; k < k1; ++k) {
        Estimate& e = out_[k];
        if (e.diverged) continue;
        double d = 0, T = 0;
        std::array<double, 5> par{};
        for (const auto& f : filters) {
            const SmoothedStep& s = f.out[k - k0];
            const double w = f.w / wsum;
            d += w * s.delta_mm;
            T += w * s.x(0);
            par[0] += w * std::exp(s.x(1));
            par[1] += w * std::exp(s.x(2));
            par[2] += w * s.x(3);
            par[3] += w * s.x(4);
            par[4] += w * std::exp(s.x(5));
        }
        double var = 0, PT = 0;
        for (const auto& f : filters) {
            const SmoothedStep& s = f.out[k - k0];
            const double w = f.w / wsum;
            var += w * (s.varDelta + kFloorShare2 * f.floor2 + (s.delta_mm - d) * (s.delta_mm - d));
            PT += w * (s.Pdiag(0) + (s.x(0) - T) * (s.x(0) - T));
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
