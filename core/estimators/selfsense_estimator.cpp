#include "estimators/selfsense_estimator.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sma::est {

SelfsenseOptions::SelfsenseOptions(const ParameterUncertainty& u) {
    learned.lnAh_sd = u.h_rel_sd;
    learned.lnAc_sd = u.Cv_rel_sd;
    learned.dTtr_sd_C = u.transformation_T_sd_C;
    learned.Rs_sd_ohm = u.R_series_sd_ohm;
    learned.lnKs_sd = u.stiffness_rel_sd;
    // A's wire is the model with other parameter values, so its temperature drifts only a
    // little (1e-4 degC^2/s, 0.08 degC per minute) and its heat parameters hardly at all
    // (ln h and ln Cv 1e-8 per s: 0.08 % per minute). Drifts large enough to matter (0.02
    // degC^2/s, 1e-6 per s) make A forget between the cycles of the decaying sine what the
    // last transformation showed, so its temperature walks 0.3-1 degC off by every later onset
    // (h x 0.9, seed 3: 0.0068 mm against 0.0050 mm with the small drifts; seeds 1-11: 14
    // misses of the targets against 10). The price is a latent-heat error (not a learned
    // parameter): with lambda x 0.8 / x 1.25 the RMSE is 0.0212 / 0.0244 mm against 0.0176 /
    // 0.0192 with the large drifts (docs/decisions.md, entry 8).
    learned.qT = 1e-4;
    learned.qLnAh = learned.qLnAc = 1e-8;
    // What the small drift gives up - a heat balance off in a way h, Cv and the temperature
    // shift do not cover (a latent heat 20 % off: 0.0212 / 0.0244 mm with the small drift
    // alone) - comes back through a temperature drift that opens when the innovations run
    // biased (ManifoldPriors::qTBoost): 0.0186 / 0.0194 mm, the cases unchanged
    // (seeds 1-11; a boost of 1 cost h x 0.9 decaying seed 7 its pass).
    learned.qTBoost = 0.5;
    nominal = learned;
    nominal.qTBoost = 0.0;  // N and S claim the heat balance is exact
    // N and S take the set's heat balance as exact: h and Cv within 0.05 %, the temperatures
    // within 0.01 °C, no drift. A sharper S gathers the stiffness evidence sooner: against
    // 0.5 %, 0.5 %, 0.1 °C with a small drift, seeds 1-11 meet Ks x 1.05 on 34 of 44 runs
    // instead of 23, the matched worst case 0.0093 mm instead of 0.0111 (docs/decisions.md,
    // entry 5).
    nominal.lnAh_sd = std::min(0.0005, u.h_rel_sd);
    nominal.lnAc_sd = std::min(0.0005, u.Cv_rel_sd);
    nominal.dTtr_sd_C = std::min(0.01, u.transformation_T_sd_C);
    nominal.qLnAh = nominal.qLnAc = 0.0;
    nominal.qdTtr = 0.0;
    // The nominal hypotheses trust the heat balance and the leads. They claim the set's heat
    // balance is exact, so T has no drift of its own beyond the filter's integration error
    // (the explicit midpoint rule at <= 20 ms against the plant's 1 ms): 1e-5 degC^2/s against
    // A's 0.02. A drift lets T absorb what the transformation shows: there R fixes the
    // reduced temperature T - sigma/C_A, and a stiffness error moves sigma (5 % ~ 0.2-0.5 degC
    // of T - sigma/C_A), so with T free to walk S gathered only 40-50 % of the ideal evidence
    // against N (linearised Bayes factor on the same noise, Ks x 1.05 on the decaying sine,
    // seeds 1-11) and ~90 % without. Measured at 0.005 -> 1e-5: seeds 1-11, Ks x 1.05 met on 39
    // of 44 runs instead of 34, no other run of the cases changed its verdict; the
    // heat-balance cases outside the learned parameters (ambient +/-2 degC, h's T^2 term x 0.6
    // and x 1.5, C_A/C_M +/-10 %, latent heat x 0.8 / 1.25) unchanged on average (docs,
    // "Figures"). The R_s drift is 1e-7 instead of 1e-6 ohm^2/s (0.003 against 0.01 ohm per
    // 100 s): S tells a stiffness error from the austenite level against the rest level (0.13
    // against 0.32 ohm per unit ln s_K, a 0.009 ohm difference for 5 %, seen over the ~10 s
    // between them), and A's drift would hide a third of that.
    nominal.qT = 1e-5;
    nominal.qRs = 1e-7;
    stiffnessOff = nominal;
    stiffSplit = std::max(0.03, 2.0 * u.stiffness_rel_sd);
    stiffnessOff.lnKs_sd = 0.5 * stiffSplit;
    // P: N whose Cv slot (N holds Cv at the set's anyway) is a shift of sigma0, prior sd the set's
    // stated spread, with a small drift (below). It holds h, the
    // temperature shift and the stiffness as constants at N's values (no sigma point moves them:
    // 7 points instead of 13), which changes no verdict of issue 19's matrix (seeds 6-10) and keeps
    // the step inside its budget (docs/decisions.md, entry 68).
    prestress = nominal;
    prestress.sigma0Shift_sd_MPa = u.sigma0_sd_MPa;
    // The pre-stress is a constant of the mounting, but P's onset updates are surer of it than they
    // are right: on issue 19's thesis-decaying sigma0 +- 8 MPa records (seeds 6-10) P ended 0.01-0.93
    // MPa off at a stated sd of 0.24 (RMS 0.6: 2.5x), and a partial cycle's onset moved it 0.6 MPa
    // at 0.26 sd (+8 MPa seed 10: 8.8 -> 9.4), so the band, which carries that sd (0.044 mm of delta
    // per MPa), was too narrow there (truth inside +-2 sigma 0.40-0.68). A drift of 0.05 MPa^2/s
    // (0.7 MPa per 10 s between onsets) keeps the sd near the error it leaves: those runs 0.77-0.95,
    // issue 19's matrix 66 -> 69 runs met of 200 (held out, seeds 11-15: 69 -> 72), no other run's
    // verdict changed (docs/decisions.md, entry 76).
    // The band on every other wire is unchanged: P holds ~1e-4 of the weight there.
    prestress.qLnAc = 0.05;
    prestress.constantStates = ManifoldUkf::bit(ManifoldUkf::kLnAh) | ManifoldUkf::bit(ManifoldUkf::kDTtr) |
                               ManifoldUkf::bit(ManifoldUkf::kLnKs);
    if (!(u.sigma0_sd_MPa > 0)) priorPrestress = 0.0;  // sigma0 known: P would be N again
}

namespace {
// One term of A's Gaussian sum over ln h (sign -1: h lower than the set's, 0: the set's, +1: higher).
ManifoldPriors learnedTerm(const SelfsenseOptions& opt, double sign) {
    ManifoldPriors p = opt.learned;
    if (opt.hSplitMean > 0) {
        p.lnAh_mean = opt.learned.lnAh_mean + sign * opt.hSplitMean * opt.learned.lnAh_sd;
        p.lnAh_sd = opt.hSplitSd * opt.learned.lnAh_sd;
    }
    return p;
}
// One term of S's Gaussian sum over ln s_K (sign -1: softer than calibrated, +1: stiffer).
ManifoldPriors stiffnessOffTerm(const SelfsenseOptions& opt, double sign) {
    ManifoldPriors p = opt.stiffnessOff;
    p.lnKs_mean = opt.stiffnessOff.lnKs_mean + sign * opt.stiffSplit;
    return p;
}
} // namespace

std::array<SelfsenseHypothesis, SelfsenseEstimator::kHypotheses> selfsenseHypotheses(const SelfsenseOptions& opt) {
    const double pN = opt.priorNominal, pS = opt.priorStiffnessOff, pP = opt.priorPrestress;
    const double pA = (1.0 - pN - pS - pP) / 3.0;
    return {{{learnedTerm(opt, -1.0), pA},
             {learnedTerm(opt, +1.0), pA},
             {opt.nominal, pN},
             {stiffnessOffTerm(opt, -1.0), 0.5 * pS},
             {stiffnessOffTerm(opt, +1.0), 0.5 * pS},
             {learnedTerm(opt, 0.0), pA},
             {opt.prestress, pP}}};
}

namespace {
std::array<ManifoldUkf, SelfsenseEstimator::kHypotheses> makeHypotheses(const SmaModel& model,
                                                                        const EstimatorSettings& settings,
                                                                        const SelfsenseOptions& opt) {
    const auto h = selfsenseHypotheses(opt);
    return {ManifoldUkf(model, settings, h[0].priors), ManifoldUkf(model, settings, h[1].priors),
            ManifoldUkf(model, settings, h[2].priors), ManifoldUkf(model, settings, h[3].priors),
            ManifoldUkf(model, settings, h[4].priors), ManifoldUkf(model, settings, h[5].priors),
            ManifoldUkf(model, settings, h[6].priors)};
}
} // namespace

SelfsenseEstimator::SelfsenseEstimator(const SmaModel& model, const EstimatorSettings& settings,
                                       const SelfsenseOptions& opt)
    : hypotheses_(makeHypotheses(model, settings, opt)), gate_(model.params(), opt.prestressGate), opt_(opt) {
    const auto h = selfsenseHypotheses(opt);
    for (int k = 0; k < kHypotheses; ++k) logPrior_[k] = std::log(std::max(1e-12, h[k].probability));
    reset();
}

void SelfsenseEstimator::reset() {
    for (auto& f : hypotheses_) f.reset();
    logW_ = logPrior_;
    gate_.reset();
    sawReverse_ = leftReverse_ = prestressTested_ = false;
    leftReverseAt_s_ = 0;
    estimate_ = Estimate{};
}

std::array<double, SelfsenseEstimator::kHypotheses> SelfsenseEstimator::probabilities() const {
    std::array<double, kHypotheses> p{};
    const double m = *std::max_element(logW_.begin(), logW_.end());
    double sum = 0;
    for (int k = 0; k < kHypotheses; ++k) sum += p[k] = std::exp(logW_[k] - m);
    for (double& x : p) x /= sum;
    return p;
}

double SelfsenseEstimator::probability(int k) const { return probabilities()[k]; }

double SelfsenseEstimator::innovationLogLikelihood(const Estimate& e, double S) {
    if (!(S > 0) || e.health == kf::Health::Skipped || !std::isfinite(e.innov_ohm)) return 0.0;
    return -0.5 * (std::log(2.0 * std::numbers::pi * S) + e.innov_ohm * e.innov_ohm / S);
}

const Estimate& SelfsenseEstimator::step(const Sample& s) {
    constexpr int K = kHypotheses;
    std::array<Estimate, K> est;
    std::array<const Estimate*, K> ptr{};
    std::array<double, K> S{};
    for (int k = 0; k < K; ++k) {
        est[k] = hypotheses_[k].step(s);
        S[k] = hypotheses_[k].lastS();
        ptr[k] = &est[k];
    }
    return combine(s, ptr, S);
}

const Estimate& SelfsenseEstimator::combine(const Sample& s, const std::array<const Estimate*, kHypotheses>& estp,
                                            const std::array<double, kHypotheses>& lastS) {
    constexpr int K = kHypotheses;
    const auto est = [&estp](int k) -> const Estimate& { return *estp[static_cast<std::size_t>(k)]; };
    bool anyAlive = false, allAlive = true;
    for (int k = 0; k < K; ++k) {
        anyAlive = anyAlive || !est(k).diverged;
        if (k != kPrestress) allAlive = allAlive && !est(k).diverged;  // a diverged P is only shut out
    }
    if (!anyAlive) {
        estimate_ = est(0);
        return estimate_;
    }
    if (std::isfinite(s.R_meas_ohm) && allAlive) {
        for (int k = 0; k < K; ++k) logW_[k] += innovationLogLikelihood(est(k), lastS[k]);
        // Normalise, and keep every hypothesis within maxLogOdds of the best (revivable).
        const double m = *std::max_element(logW_.begin(), logW_.end());
        for (double& l : logW_) l = std::max(l - m, -opt_.maxLogOdds);
        // P shut out for the rest of the record (prestress_gate.h): held at the floor.
        if (!gate_.open() || est(kPrestress).diverged) logW_[kPrestress] = -opt_.maxLogOdds;
    }
    std::array<double, K> w = probabilities();
    followTest(s, estp);
    if (!prestressTested_ && w[kPrestress] > opt_.prestressShareUntilTested) {
        // P's share held; the others keep their ratios (decision 82).
        const double held = opt_.prestressShareUntilTested, scale = (1.0 - held) / (1.0 - w[kPrestress]);
        for (int k = 0; k < K; ++k) w[k] = k == kPrestress ? held : w[k] * scale;
    }
    double wsum = 0;
    for (int k = 0; k < K; ++k) {
        if (est(k).diverged) w[k] = 0.0;
        wsum += w[k];
    }
    int best = 0;
    for (int k = 0; k < K; ++k) {
        w[k] /= wsum;
        if (w[k] > w[best]) best = k;
    }
    auto mix = [&](auto field) {
        double x = 0;
        for (int k = 0; k < K; ++k) x += w[k] * field(est(k));
        return x;
    };
    // Mixture variance: the members' variances plus the spread of their means.
    auto mixVar = [&](auto mean, auto var, double m) {
        double v = 0;
        for (int k = 0; k < K; ++k) {
            const double d = mean(est(k)) - m;
            v += w[k] * (var(k) + d * d);
        }
        return v;
    };
    estimate_ = est(best);  // discrete fields (zone, health) from the likeliest hypothesis
    estimate_.T_C = mix([](const Estimate& x) { return x.T_C; });
    estimate_.sigma_MPa = mix([](const Estimate& x) { return x.sigma_MPa; });
    estimate_.xi = mix([](const Estimate& x) { return x.xi; });
    estimate_.xiS = mix([](const Estimate& x) { return x.xiS; });
    estimate_.delta_mm = mix([](const Estimate& x) { return x.delta_mm; });
    const double floorKs = opt_.stiffBandFloor * estimate_.delta_mm;
    estimate_.delta_sd_mm = std::sqrt(mixVar([](const Estimate& x) { return x.delta_mm; },
                                      [&](int k) { return est(k).delta_sd_mm * est(k).delta_sd_mm; }, estimate_.delta_mm) +
                               floorKs * floorKs);
    estimate_.P_T = mixVar([](const Estimate& x) { return x.T_C; }, [&](int k) { return est(k).P_T; }, estimate_.T_C);
    estimate_.P_sigma = mixVar([](const Estimate& x) { return x.sigma_MPa; }, [&](int k) { return est(k).P_sigma; },
                        estimate_.sigma_MPa);
    // The mixture's predictive distribution of R gives its innovation and NIS.
    estimate_.R_pred_ohm = mix([](const Estimate& x) { return x.R_pred_ohm; });
    if (std::isfinite(s.R_meas_ohm)) {
        const double S = mixVar([](const Estimate& x) { return x.R_pred_ohm; }, [&](int k) { return lastS[k]; },
                                estimate_.R_pred_ohm);
        estimate_.innov_ohm = s.R_meas_ohm - estimate_.R_pred_ohm;
        estimate_.nis = S > 0 ? estimate_.innov_ohm * estimate_.innov_ohm / S : 0.0;
    }
    estimate_.nParams = 6;
    for (int i = 0; i < 5; ++i) {
        estimate_.params[i] = mix([i](const Estimate& x) { return x.params[i]; });
        estimate_.paramsSd[i] = std::sqrt(mixVar([i](const Estimate& x) { return x.params[i]; },
                                          [&](int k) { return est(k).paramsSd[i] * est(k).paramsSd[i]; },
                                          estimate_.params[i]));
    }
    estimate_.params[5] = w[3] + w[4];
    estimate_.paramsSd[5] = std::numeric_limits<double>::quiet_NaN();
    // The pre-stress shift: P's own, 0 (exactly) in the six others; the mixture's mean and spread.
    {
        const ManifoldUkf& P = hypotheses_[kPrestress];
        const double wP = w[kPrestress], x = P.sigma0Shift_MPa(), sdP = P.sigma0ShiftSd_MPa();
        const double m = wP * x;
        estimate_.nParams = 7;
        estimate_.params[6] = m;
        estimate_.paramsSd[6] = std::sqrt(std::max(0.0, wP * (sdP * sdP + (x - m) * (x - m)) + (1.0 - wP) * m * m));
    }
    estimate_.diverged = false;
    if (std::isfinite(s.R_meas_ohm)) observeForGate(s, estp, lastS);
    return estimate_;
}

void SelfsenseEstimator::followTest(const Sample& s, const std::array<const Estimate*, kHypotheses>& est) {
    if (prestressTested_) return;
    int best = 0;  // the likeliest of the six (P aside)
    for (int k = 1; k < kPrestress; ++k)
        if (logW_[k] > logW_[best]) best = k;
    if (est[static_cast<std::size_t>(best)]->zone == static_cast<int>(Transformation::Reverse)) {
        sawReverse_ = true;
        leftReverse_ = false;  // back in (a flicker at the onset): the delay starts again when it leaves
    } else if (sawReverse_ && !leftReverse_) {
        leftReverse_ = true;
        leftReverseAt_s_ = s.t_s;
    }
    if (leftReverse_ && s.t_s >= leftReverseAt_s_ + opt_.prestressTestDelay_s) prestressTested_ = true;
}

void SelfsenseEstimator::observeForGate(const Sample& s, const std::array<const Estimate*, kHypotheses>& estp,
                                        const std::array<double, kHypotheses>& lastS) {
    // The six's weights among themselves, from their log-weights (1 - P's weight would lose them
    // to rounding where P holds nearly all of it).
    std::array<double, kPrestress> w{};
    const double m = *std::max_element(logW_.begin(), logW_.begin() + kPrestress);
    double wsum = 0;
    for (int k = 0; k < kPrestress; ++k) wsum += w[k] = estp[k]->diverged ? 0.0 : std::exp(logW_[k] - m);
    if (!(wsum > 0)) return;
    // The mixture without P as the inadequacy monitor sees an estimate: its R prediction and NIS,
    // its learned parameters, the zone of its likeliest hypothesis.
    Estimate six;
    six.t_s = s.t_s;
    int best = 0;
    for (int k = 0; k < kPrestress; ++k) {
        const double wk = w[k] / wsum;
        six.R_pred_ohm += wk * estp[k]->R_pred_ohm;
        six.T_C += wk * estp[k]->T_C;
        for (int i = 0; i < 5; ++i) six.params[i] += wk * estp[k]->params[i];
        if (w[k] > w[best]) best = k;
    }
    double S = 0;
    for (int k = 0; k < kPrestress; ++k) {
        const double d = estp[k]->R_pred_ohm - six.R_pred_ohm;
        S += w[k] / wsum * (lastS[k] + d * d);
    }
    const double nu = s.R_meas_ohm - six.R_pred_ohm;
    six.nis = S > 0 ? nu * nu / S : 0.0;
    six.zone = estp[best]->zone;
    six.nParams = 5;
    const ManifoldUkf& P = hypotheses_[kPrestress];
    const double sd0 = P.priors().sigma0Shift_sd_MPa;
    gate_.observe(six, sd0 > 0 ? P.sigma0Shift_MPa() / sd0 : 0.0, sd0 > 0 ? P.sigma0ShiftSd_MPa() / sd0 : 0.0);
}

} // namespace sma::est
