#include "estimators/open_loop_estimator.h"

#include <cmath>

namespace sma::est {

OpenLoopEstimator::OpenLoopEstimator(const SmaModel& model, double substep_s) : sim_(model, substep_s) { reset(); }

void OpenLoopEstimator::reset() {
    sim_.reset();
    estimate_ = Estimate{};
    started_ = false;
}

const Estimate& OpenLoopEstimator::step(const Sample& s) {
    if (started_) {
        const double dt = s.t_s - lastT_;
        // The voltage is sampled at both ends of the interval; in between it is taken as
        // linear, the same hold the simulated plant uses.
        if (dt > 0) sim_.advance(dt, lastV_, s.V_sma_V);
    }
    started_ = true;
    lastT_ = s.t_s;
    lastV_ = s.V_sma_V;
    const PlantSample p = sim_.sample();
    estimate_.t_s = s.t_s;
    estimate_.T_C = p.T;
    estimate_.sigma_MPa = p.sigma;
    estimate_.xi = p.xi;
    estimate_.xiS = p.xiS;
    estimate_.delta_mm = p.delta_mm;
    estimate_.R_pred_ohm = p.R_ohm;
    estimate_.innov_ohm = std::isfinite(s.R_meas_ohm) ? s.R_meas_ohm - p.R_ohm : 0.0;
    estimate_.nis = 0;
    estimate_.zone = static_cast<int>(p.status);
    return estimate_;
}

} // namespace sma::est
