#pragma once
// How well the parameter set is known: the prior spread of the quantities the "selfsense"
// estimator learns from the resistance (docs/selfsense-estimator.md, "What is estimated").
// It belongs to the set, not to the estimator, because it is a statement about the wire and
// the rig: a set copied from the literature (Table 3.1) knows h only to about 20 % and the
// transformation temperatures to a few °C; a set whose spring was calibrated knows Ks to the
// interval of that fit (cal::applyStiffness writes it), one whose temperatures came from DSC
// to the DSC reading. The estimator's priors follow it; the defaults are the priors selfsense
// was designed and tested with (the thesis gives no uncertainty for any of these).
// JSON section "uncertainty" of a parameter set (README, parameter sets).
#include <algorithm>
#include <cmath>
#include <limits>

namespace sma {

struct ParameterUncertainty {
    double h_rel_sd = 0.2;                 // sd of ln(h / h_set): one scale on the whole h(T) (2.41 / 4.3)
    double Cv_rel_sd = 0.1;                // sd of ln(Cv / Cv_set): one scale on Cva and Cvm
    double transformation_T_sd_C = 3.5;    // sd of a common shift of As, Af, Ms, Mf, °C
    double R_series_sd_ohm = 0.3;          // sd of an extra series resistance (leads, contacts), Ω
    double stiffness_rel_sd = 0.005;       // sd of ln(K / K_set) of the bias (spring Ks or beam EI)
    // The wire's constants selfsense takes as exact (issue 19): what the set says about them is
    // read by identifiability (its A+wire cases) and written by calibrate wire. A wire's tolerance
    // puts its resistivities within a few %, its mounting the pre-stress within ~10 MPa.
    double rho_rel_sd = 0.02;              // sd of ln(rho / rho_set), each of rhoA and rhoM
    double sigma0_sd_MPa = 10.0;           // sd of the initial state's pre-stress sigma0, MPa
    // false: the other resistance model (3.43 vs 6.35-6.36) is as possible as the set's; true: a
    // calibration decided it by evidence.
    bool resistance_model_known = false;
};

// The sd of ln(value) that a 95 % interval [lo, hi] of a positive fitted value implies (its
// wider side, /1.96), at least floorRelSd: a calibration never makes the model exact (the
// spring's hooks and the block add their own compliance). NaN when the interval is open or
// not finite, so a caller keeps the set's previous spread.
inline double relativeSdOfInterval95(double value, double lo, double hi, double floorRelSd) {
    if (!(value > 0 && lo > 0 && hi >= lo) || !std::isfinite(hi) || !std::isfinite(value))
        return std::numeric_limits<double>::quiet_NaN();
    const double wider = std::max(std::log(value / lo), std::log(hi / value));
    return std::max(floorRelSd, wider / 1.96);
}

} // namespace sma
