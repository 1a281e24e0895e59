#pragma once
// "ekf-explicit": the thesis's explicit-method EKF (3.6.1.2) on [T, sigma].
//  * Time update: one Dormand-Prince RK5(4) step (the thesis's "RKDP", six stages) of the
//    rate equations 3.55-3.58 in their consistent form (docs/thesis-errata.md slips 6 and 8) per
//    sample interval (several for intervals longer than kThesisMaxStep_s), the voltage
//    linear between the samples.
//  * J (3.51) = d eta / d x at the previous posterior. Default (fast): A = d f/d x by forward
//    differences of the rates at the posterior (2 extra rate evaluations), and J = the same
//    Dormand-Prince step applied to the linearised system Y' = A Y, Y(0) = I, i.e. the DP
//    stability polynomial R(A dt) = I + A dt + ... + (A dt)^5/120 + (A dt)^6/600 (the exact
//    derivative of the DP map when A is constant over the step; the difference is
//    O(dt^2 dA/dt), far below the filter's noise). With finiteDifferenceJacobian, J is the
//    forward difference of the whole step map with respect to the previous state (perturb
//    the state, slip 9): 12 more rate evaluations; the estimates agree to ~1e-4 mm and the
//    NIS to 1e-5, P by a few % inside the transformation zones (tests/core/
//    estimator_thesis_behaviour_test.cpp).
//  * H (3.53-3.54): forward differences of Gamma (3.50) at the prior.
//  * P- = J P+ J^T + Q with Q = q I (3.7, 4.3.3); Joseph-form update (3.8-3.10).
// Per step: 8 rate evaluations (18 with finiteDifferenceJacobian) + 3 resistance
// evaluations, no heap allocation.
#include "estimators/thesis_filter_model.h"

namespace sma::est {

struct ExplicitEkfOptions {
    bool finiteDifferenceJacobian = false;  // J by perturbing the whole DP step (slower)
};

class ThesisEkfExplicit final : public ThesisFilterBase<2> {
public:
    ThesisEkfExplicit(const SmaModel& model, const EstimatorSettings& settings,
                      const ExplicitEkfOptions& options = {});
    std::string name() const override { return "ekf-explicit"; }

private:
    kf::Health predict(double dt, double V0, double V1) override;
    ThesisMeasurement correct(double z, double r) override;
    // The process function eta (3.49 with 3.57-3.58 integrated by Dormand-Prince).
    Vec2 eta(const Vec2& x, double dt, double V0, double V1, WireState* segOut = nullptr) const;

    ExplicitEkfOptions options_;
};

} // namespace sma::est
