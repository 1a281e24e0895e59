#pragma once
// "ekf-varq": the thesis's EKF with a time-varying process noise (6.4, after Valappil and
// Georgakis), on [T, sigma].
//  * Time update (6.4): the rates 6.18-6.19 (consistent form, slips 6 and 8) integrated over
//    the interval by one Dormand-Prince step, as ekf-explicit does.
//  * J = e^{A dt} to second order (6.6, 6.30's series), A = d eta/dx (6.7, 6.21) by forward
//    differences of the rates at the posterior.
//  * Q_k = Jp Cp Jp^T (6.12) with p = [h, Ms, As, WA, WM] (6.16), WA = Af - As, WM = Ms - Mf.
//    Here h is the relative scale of the set's h(T) (1 = nominal; the set's h is a function of
//    T, not one number) and the others are in °C. Jp (6.22) is the derivative of the rates
//    by forward differences on five perturbed copies of the model built at construction
//    (moving Ms with WM fixed shifts Ms and Mf, moving WM moves Mf alone, likewise As/Af).
//    The rates are derivatives per second, so one interval's process noise is taken as
//    Q_k = dt^2 Jp Cp Jp^T (the discrete map's parameter Jacobian is dt Jp), plus the
//    constant floor q I of the other filters so that Q never vanishes (Jp is zero in T
//    and sigma together in passive zones except for h, and all zero at rest).
//  * Sensitivity S = dx/dp (2x5) integrated along the estimate (6.15, 6.23-6.25):
//    S_k = J S_{k-1} + dt Jp.
//  * Cp = s^2 (S^T S)^-1 (6.14, Salau et al.): S^T S is accumulated over the run as the
//    stacked sensitivity of the predicted measurement, sum_k (H_k S_k)^T (H_k S_k), and s is
//    the measurement noise sd, s^2 = settings.r (the residual variance SELEST would fit).
//    So that the inverse exists from the first step, s^2 Cp0^-1 is added: Cp0 is a prior
//    parameter covariance acting as pseudo-observations (VarqPrior). Thus
//    Cp = (Cp0^-1 + sum (H S)^T (H S) / r)^-1: the prior at the start, shrinking as the
//    resistance carries information about the parameters (transformations).
//  * H (6.27) by forward differences of Gamma at the prior; Joseph-form update.
// Per step: 6 + 8 rate evaluations, 3 resistance evaluations and a 5x5 Cholesky; no heap
// allocation (the perturbed models are built once).
#include <vector>

#include "estimators/thesis_filter_model.h"

namespace sma::est {

struct VarqPrior {
    double hScale_sd = 0.2;    // relative sd of h (about ±20 %, the selfsense prior)
    double temp_sd_C = 4.0;    // sd of Ms, As, WA, WM, °C (the selfsense prior)
};

class ThesisEkfVarq final : public ThesisFilterBase<2> {
public:
    static constexpr int NP = 5;  // [h, Ms, As, WA, WM]
    ThesisEkfVarq(const SmaModel& model, const EstimatorSettings& settings, const VarqPrior& prior = {});
    std::string name() const override { return "ekf-varq"; }

    const kf::MatMN<2, NP>& sensitivity() const { return S_; }
    const kf::Mat<NP>& parameterCovariance() const { return Cp_; }
    const kf::Mat<2>& lastQ() const { return Q_; }

private:
    kf::Health predict(double dt, double V0, double V1) override;
    ThesisMeasurement correct(double z, double r) override;
    void resetExtra() override;

    VarqPrior prior_;
    std::vector<SmaModel> perturbed_;  // one per parameter, built at construction
    double eps_[NP] = {};              // their perturbations
    kf::Mat<NP> info0_;                // Cp0^-1
    kf::Mat<NP> info_;                 // Cp0^-1 + sum (H S)^T (H S) / r
    kf::MatMN<2, NP> S_;
    kf::Mat<NP> Cp_;
    kf::Mat<2> Q_;
};

} // namespace sma::est
