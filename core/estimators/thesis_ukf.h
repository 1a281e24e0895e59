#pragma once
// "ukf": the thesis's unscented Kalman filter (5.2, 5.4) on [T, sigma].
//  * n = 2, kappa = 1 (5.4.1): 5 sigma points x, x ± col_i(sqrt((n + kappa) P+)) spread from
//    the previous posterior (slip 11), weights W0 = kappa/(n + kappa) = 1/3 and
//    Wi = 1/(2(n + kappa)) = 1/6 (5.5 with slip 10 fixed: the printed 1/(n + kappa) makes the
//    weights sum to 5/3).
//  * Propagation: the explicit Euler step 5.25-5.26 of the rates 5.18-5.19 (consistent form,
//    slips 6 and 8) evaluated at the start of the interval, i.e. at (T, sigma)_{t_{k-1}}
//    (slip 11: 5.26 writes t_k) and at the voltage there. The thesis integrates this way;
//    it is first order, which at 100 Hz lags the model by about dt/2. Intervals longer than
//    kThesisMaxStep_s take several Euler steps.
//  * P- = sum W (X - x-)(X - x-)^T + q I (5.8).
//  * Measurement update (5.10-5.16). By default the thesis's shortcut (5.4.1): the sigma
//    points of the time update, as propagated, are pushed through Gamma (5.28) instead of
//    new points drawn from (x-, P-). P_Y and P_XY then do not see Q, which at the thesis's
//    q = 1e-6 is negligible next to the measurement variance. With
//    settings.regenerateSigmaPoints the standard form draws 5 new points from (x-, P-) (5.9).
//    On the first sample, with nothing propagated yet, points are drawn from the belief.
// Per step: 5 rate and 5 resistance evaluations (regeneration adds one 2x2 Cholesky), no
// heap allocation.
#include "estimators/thesis_filter_model.h"
#include "filters/sigma_points.h"

namespace sma::est {

class ThesisUkf final : public ThesisFilterBase<2> {
public:
    ThesisUkf(const SmaModel& model, const EstimatorSettings& settings);
    std::string name() const override { return "ukf"; }
    static constexpr double kKappa = 1.0;

private:
    kf::Health predict(double dt, double V0, double V1) override;
    ThesisMeasurement correct(double z, double r) override;
    void resetExtra() override { havePropagated_ = false; }

    kf::SigmaScheme scheme_;
    kf::SigmaPoints<2> propagated_;
    bool havePropagated_ = false;
};

} // namespace sma::est
