#pragma once
// "ekf-aug": the thesis's parameter-augmented EKF (6.5, "EKF-III") on
// x = [T, sigma, alpha1, alpha2] (6.37).
//  * h = h0 (1 + alpha1 (T - T0) + w_T) (6.33) and Cv = Cv0 (1 + alpha2 + w_T) (6.34), with
//    h0 the parameter set's h(T) and T0 the ambient temperature: every rate evaluation passes
//    ModelAdjust{hScale = 1 + alpha1 (T - T0), cvScale = 1 + alpha2} (floored at 0.05 so that
//    a wild estimate cannot flip the sign of a loss or a capacity).
//  * d alpha/dt = 0 (6.38-6.39). The mean: one Dormand-Prince step of the rates per interval
//    ("the rest as in 3.6.1.2").
//  * J = I + A dt + (A dt)^2 / 2 (6.30), A = d eta/dx (6.41) by forward differences of the
//    rates at the posterior (rows 3 and 4 are zero).
//  * Jw = Lambda dt (6.31) with Lambda (6.42): column 1 = d eta_{1,2}/d w_T (w_T enters h and
//    Cv alike, by forward differences), then 1 on the sigma, alpha1 and alpha2 rows.
//  * P- = J P+ J^T + Jw Q Jw^T (6.29), Q = q I (4x4).
//  * The measurement (3.50, with the modified resistivity 6.35-6.36 when the parameter set
//    enables it: SmaModel) does not involve alpha; H = [dR/dT, dR/dsigma, 0, 0].
//  * Initial alpha1 = alpha2 = 0 (the parameter set is taken as right) with the prior sds of
//    AugPrior (the thesis gives none; small, so a matched model stays accurate, yet an h
//    error of -10 % is learned: tests). The means are kept in alpha1 in [-0.01, 0.01] 1/°C,
//    alpha2 in [-0.9, 2] as a safety net. The output reports alpha1, alpha2 as
//    Estimate::params ({"alpha1", "alpha2"}).
// Per step: 6 + 6 rate evaluations, 3 resistance evaluations; no heap allocation.
#include "estimators/thesis_filter_model.h"

namespace sma::est {

struct AugPrior {
    double alpha1_sd = 2e-4;   // 1/°C: h within about ±2 % at 110 °C
    double alpha2_sd = 0.02;   // Cv within about ±2 %
    double minScale = 0.05;    // floor of the h and Cv scales
    // The on-board ekf-aug's form (devices/firmware/sma_daq/fw_ekf.cpp): S also takes Gamma's
    // curvature over the prior's 2-sd span of Z while P_T > 0.05 °C² (correct(); docs/decisions.md
    // 80). Off for the thesis's ekf-aug (what makeEstimator("ekf-aug") builds and issue 18 compares
    // against); on for the host's filter the board is checked against (tests/devices).
    bool zoneCurvature = false;
};

class ThesisEkfAug final : public ThesisFilterBase<4> {
public:
    ThesisEkfAug(const SmaModel& model, const EstimatorSettings& settings, const AugPrior& prior = {});
    std::string name() const override { return "ekf-aug"; }
    std::vector<std::string> parameterNames() const override { return {"alpha1", "alpha2"}; }

private:
    kf::Health predict(double dt, double V0, double V1) override;
    ThesisMeasurement correct(double z, double r) override;
    ModelAdjust adjustOf(const kf::Vec<4>& x) const override { return adjust(x(0), x(2), x(3), 0.0); }
    void resetExtra() override;
    void clampExtra() override;
    void fillParams(Estimate& e) const override;
    ModelAdjust adjust(double T, double alpha1, double alpha2, double wT) const;
    kf::Vec<2> rates(double T, double sigma, double alpha1, double alpha2, const WireState& seg, double V,
                     double wT = 0.0) const;

    AugPrior prior_;
    double T0_ = 0;
};

} // namespace sma::est
