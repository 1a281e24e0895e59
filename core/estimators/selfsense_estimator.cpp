#include "estimators/selfsense_estimator.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sma::est {

SelfsenseEstimator::SelfsenseEstimator(const SmaModel& model, const EstimatorSettings& settings,
                                       const SelfsenseOptions& opt)
    : a_(model, settings, opt.fixedKs), b_(model, settings, opt.freeKs), opt_(opt) {
    reset();
}

void SelfsenseEstimator::reset() {
    a_.reset();
    b_.reset();
    logOdds_ = std::log(opt_.priorFree / (1.0 - opt_.priorFree));
    e_ = Estimate{};
}

double SelfsenseEstimator::probabilityFree() const { return 1.0 / (1.0 + std::exp(-logOdds_)); }

namespace {
// Log density of the innovation under a hypothesis' predictive N(zPred, S).
double logLikelihood(const Estimate& e, double S) {
    if (!(S > 0) || e.health == kf::Health::Skipped) return 0.0;
    return -0.5 * (std::log(2.0 * std::numbers::pi * S) + e.innov_ohm * e.innov_ohm / S);
}
} // namespace

const Estimate& SelfsenseEstimator::step(const Sample& s) {
    const Estimate ea = a_.step(s);
    const Estimate eb = b_.step(s);
    if (ea.diverged && eb.diverged) {
        e_ = ea;
        return e_;
    }
    if (std::isfinite(s.R_meas_ohm) && !ea.diverged && !eb.diverged) {
        const double prior = std::log(opt_.priorFree / (1.0 - opt_.priorFree));
        logOdds_ += logLikelihood(eb, b_.lastS()) - logLikelihood(ea, a_.lastS());
        logOdds_ = std::clamp(logOdds_, prior - opt_.maxLogOdds, prior + opt_.maxLogOdds);
    }
    double w = probabilityFree();
    if (ea.diverged) w = 1.0;
    if (eb.diverged) w = 0.0;
    const double v = 1.0 - w;
    auto mix = [&](double x, double y) { return v * x + w * y; };
    e_ = w > 0.5 ? eb : ea;  // discrete fields (zone, health) from the likelier hypothesis
    e_.T_C = mix(ea.T_C, eb.T_C);
    e_.sigma_MPa = mix(ea.sigma_MPa, eb.sigma_MPa);
    e_.xi = mix(ea.xi, eb.xi);
    e_.xiS = mix(ea.xiS, eb.xiS);
    e_.delta_mm = mix(ea.delta_mm, eb.delta_mm);
    const double dd = ea.delta_mm - eb.delta_mm;
    const double floorKs = opt_.stiffBandFloor * e_.delta_mm;
    e_.delta_sd_mm = std::sqrt(v * ea.delta_sd_mm * ea.delta_sd_mm + w * eb.delta_sd_mm * eb.delta_sd_mm +
                               v * w * dd * dd + floorKs * floorKs);
    const double dT = ea.T_C - eb.T_C, dS = ea.sigma_MPa - eb.sigma_MPa;
    e_.P_T = v * ea.P_T + w * eb.P_T + v * w * dT * dT;
    e_.P_sigma = v * ea.P_sigma + w * eb.P_sigma + v * w * dS * dS;
    // The mixture's predictive distribution of R gives its innovation and NIS.
    e_.R_pred_ohm = mix(ea.R_pred_ohm, eb.R_pred_ohm);
    if (std::isfinite(s.R_meas_ohm)) {
        const double dz = ea.R_pred_ohm - eb.R_pred_ohm;
        const double S = v * a_.lastS() + w * b_.lastS() + v * w * dz * dz;
        e_.innov_ohm = s.R_meas_ohm - e_.R_pred_ohm;
        e_.nis = S > 0 ? e_.innov_ohm * e_.innov_ohm / S : 0.0;
    }
    e_.nParams = 6;
    for (int i = 0; i < 5; ++i) e_.params[i] = mix(ea.params[i], eb.params[i]);
    e_.params[5] = w;
    e_.diverged = false;
    return e_;
}

} // namespace sma::est
