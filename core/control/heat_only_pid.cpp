#include "control/heat_only_pid.h"

#include <algorithm>
#include <cmath>

namespace sma::ctrl {

void HeatOnlyPid::reset() {
    I_ = D_ = 0.0;
    lastDelta_ = 0.0;
    primed_ = false;
}

bool HeatOnlyPid::advanceDerivative(double dt_s, double delta_mm) {
    const bool step = primed_ && dt_s > 0 && dt_s < 1.0;
    if (step && g_.Kd_V_s_per_mm > 0) {
        // Exact discretisation of the first-order filter for a rate held over dt.
        const double a = std::exp(-dt_s / g_.derivativeTau_s);
        const double rate = (delta_mm - lastDelta_) / dt_s;
        D_ = a * D_ - (1.0 - a) * g_.Kd_V_s_per_mm * rate;
    }
    lastDelta_ = delta_mm;
    primed_ = true;
    return step;
}

void HeatOnlyPid::follow(double dt_s, double delta_ref_mm, double delta_mm, double uff_V, double uHold_V,
                         double uMax_V) {
    if (!std::isfinite(delta_mm) || !std::isfinite(delta_ref_mm)) return;
    const double uMax = std::isfinite(uMax_V) ? std::max(0.0, uMax_V) : 0.0;
    advanceDerivative(dt_s, delta_mm);
    const double rest = (std::isfinite(uff_V) ? g_.feedForward * uff_V : 0.0) +
                        g_.Kp_V_per_mm * (delta_ref_mm - delta_mm) + D_;
    I_ = std::clamp(uHold_V - rest, -uMax, uMax);
}

double HeatOnlyPid::update(double dt_s, double delta_ref_mm, double delta_mm, double uff_V, double uMax_V) {
    const double uMax = std::isfinite(uMax_V) ? std::max(0.0, uMax_V) : 0.0;
    if (!std::isfinite(delta_mm) || !std::isfinite(delta_ref_mm)) return std::clamp(uff_V, 0.0, uMax);
    const double e = delta_ref_mm - delta_mm;
    const bool step = advanceDerivative(dt_s, delta_mm);
    const double raw = (std::isfinite(uff_V) ? g_.feedForward * uff_V : 0.0) + g_.Kp_V_per_mm * e + I_ + D_;
    const double u = std::clamp(raw, 0.0, uMax);
    if (step) I_ += dt_s * (g_.Ki_V_per_mm_s * e + (u - raw) / g_.trackingTau_s);
    // The integrator alone never asks for more than the whole range: a long clamp cannot leave
    // it wound beyond what the tracking term undoes in a few Tt.
    I_ = std::clamp(I_, -uMax, uMax);
    return u;
}

} // namespace sma::ctrl
