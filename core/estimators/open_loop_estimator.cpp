#include "estimators/open_loop_estimator.h"

#include <cmath>

namespace sma::est {

OpenLoopEstimator::OpenLoopEstimator(const SmaModel& model, double substep_s) : sim_(model, substep_s) { reset(); }

void OpenLoopEstimator::reset() {
    sim_.reset();
    e_ = Estimate{};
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
    e_.t_s = s.t_s;
    e_.T_C = p.T;
    e_.sigma_MPa = p.sigma;
    e_.xi = p.xi;
    e_.xiS = p.xiS;
    e_.delta_mm = p.delta_mm;
    e_.R_pred_ohm = p.R_ohm;
    e_.innov_ohm = std::isfinite(s.R_meas_ohm) ? s.R_meas_ohm - p.R_ohm : 0.0;
    e_.nis = 0;
    e_.zone = static_cast<int>(p.status);
    return e_;
}

} // namespace sma::est
