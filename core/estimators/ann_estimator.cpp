#include "estimators/ann_estimator.h"

#include <cmath>

namespace sma::est {

AnnNetwork::Input AnnFeatures::next(const Sample& s, const Estimate& base) {
    AnnNetwork::Input x;
    if (kind_ == AnnKind::Ekf) {
        x << base.T_C, dT_.update(s.t_s, base.T_C), base.delta_mm;
        return x;
    }
    // A sample without R (NaN) keeps the last one: the network needs a number.
    if (std::isfinite(s.R_meas_ohm)) lastR_ = s.R_meas_ohm;
    x << s.V_sma_V, dV_.update(s.t_s, s.V_sma_V), lastR_;
    return x;
}

AnnEstimator::AnnEstimator(AnnNetwork net, std::unique_ptr<Estimator> base, std::string label)
    : net_(std::move(net)), base_(std::move(base)), label_(std::move(label)),
      features_(net_.kind, net_.derivativeTau_s) {
    reset();
}

void AnnEstimator::reset() {
    if (base_) base_->reset();
    features_.reset();
    estimate_ = Estimate{};
}

const Estimate& AnnEstimator::step(const Sample& s) {
    if (base_) {
        // ANN-I: the base filter's state and health, its displacement replaced by the network's.
        estimate_ = base_->step(s);
    } else {
        // ANN-II estimates the displacement only: no temperature, stress or phase (reported 0).
        estimate_ = Estimate{};
        estimate_.t_s = s.t_s;
    }
    const AnnNetwork::Input x = features_.next(s, estimate_);
    estimate_.delta_mm = net_.predict(x);
    estimate_.delta_sd_mm = net_.validationRmse_mm;
    if (!std::isfinite(estimate_.delta_mm)) estimate_.diverged = true;
    return estimate_;
}

} // namespace sma::est
