#include "app/session/onboard_estimator.h"

#include <cmath>

namespace sma::app {

std::vector<std::string> sessionFilterNames() {
    std::vector<std::string> n = est::estimatorNames();
    n.emplace_back(kOnboardFilter);
    return n;
}

OnboardEstimator::OnboardEstimator(const MaterialParams& params, SystemKind system) : model_(params, system) { reset(); }

void OnboardEstimator::reset() {
    next_ = dev::OnboardEstimate{};
    estimate_ = est::Estimate{};
    const WireState w = model_.initialState();
    estimate_.T_C = w.T;
    estimate_.sigma_MPa = w.sigma;
    estimate_.xi = estimate_.xiS = std::nan("");  // the board does not send its fractions
    estimate_.R_pred_ohm = std::nan("");
}

const est::Estimate& OnboardEstimator::step(const est::Sample& s) {
    estimate_.t_s = s.t_s;
    estimate_.innov_ohm = estimate_.nis = 0.0;
    if (!next_.known()) {
        estimate_.health = kf::Health::Skipped;  // no estimate from the board for this sample
        return estimate_;
    }
    estimate_.T_C = next_.T_C;
    estimate_.sigma_MPa = next_.sigma_MPa;
    estimate_.delta_mm = next_.delta_mm;
    estimate_.P_T = next_.P_T;
    estimate_.P_sigma = next_.P_sigma;
    estimate_.delta_sd_mm = std::abs(model_.dDisplacement(next_.sigma_MPa)) * std::sqrt(std::max(0.0, next_.P_sigma));
    estimate_.zone = next_.zone;
    estimate_.diverged = next_.diverged;
    estimate_.health = next_.diverged ? kf::Health::Diverged : kf::Health::Ok;
    next_ = dev::OnboardEstimate{};
    return estimate_;
}

} // namespace sma::app
