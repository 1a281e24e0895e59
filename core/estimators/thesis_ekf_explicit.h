#pragma once
// "ekf-explicit": the thesis's explicit-method EKF (3.6.1.2) on [T, sigma].
//  * Time update: one Dormand-Prince RK5(4) step (the thesis's "RKDP", six stages) of the
//    rate equations 3.55-3.58 in their consistent form (THESIS-NOTES slips 6 and 8) per
//    sample interval (several for intervals longer than kThesisMaxStep_s), the voltage
//    linear between the samples.
//  * J (3.51): forward differences of that step map with respect to the previous
//    posterior state (perturb the state, slip 9), so J includes the six-stage integration.
//  * H (3.53-3.54): forward differences of Gamma (3.50) at the prior.
//  * P- = J P+ J^T + Q with Q = q I (3.7, 4.3.3); Joseph-form update (3.8-3.10).
// Per step: 18 rate evaluations + 3 resistance evaluations, no heap allocation.
#include "estimators/thesis_filter_model.h"

namespace sma::est {

class ThesisEkfExplicit final : public ThesisFilterBase<2> {
public:
    ThesisEkfExplicit(const SmaModel& model, const EstimatorSettings& settings);
    std::string name() const override { return "ekf-explicit"; }

private:
    kf::Health predict(double dt, double V0, double V1) override;
    ThesisMeasurement correct(double z) override;
    // The process function eta (3.49 with 3.57-3.58 integrated by Dormand-Prince).
    Vec2 eta(const Vec2& x, double dt, double V0, double V1, WireState* segOut = nullptr) const;
};

} // namespace sma::est
