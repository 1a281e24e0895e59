#include "control/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sma::ctrl {

const char* toString(ControlMode m) {
    switch (m) {
    case ControlMode::Closed: return "closed";
    case ControlMode::OpenLoop: return "open-loop";
    case ControlMode::Fallback: return "fallback";
    case ControlMode::Held: return "held";
    case ControlMode::Ended: return "ended";
    }
    return "?";
}

ClosedLoop::ClosedLoop(Waveform setpoint_mm, std::shared_ptr<const SteadyStateMap> map, const ControlGains& gains,
                       Feedback feedback, std::unique_ptr<est::Estimator> estimator)
    : setpoint_(std::move(setpoint_mm)), map_(std::move(map)), gains_(gains), feedback_(feedback),
      est_(std::move(estimator)), pid_(gains), health_(gains.bandLimit_mm, gains.unhealthyFor_s, gains.nisLimit) {
    if (!map_) throw std::invalid_argument("closed loop: no steady-state map");
    if (feedback_ == Feedback::Estimate && !est_) throw std::invalid_argument("closed loop: feedback from an estimate needs an estimator");
    if (est_) {
        const std::vector<std::string> names = est_->parameterNames();
        for (std::size_t i = 0; i < names.size() && i < est::kMaxParams; ++i) {
            if (names[i] == "h_scale") hIndex_ = int(i);
            if (names[i] == "dTtr_C") dTIndex_ = int(i);
        }
    }
    reset();
}

void ClosedLoop::reset() {
    pid_.reset();
    health_.reset();
    if (est_) est_->reset();
    out_ = ControlOutput{};
    haveEstimate_ = fallback_ = false;
    rising_ = true;
    coolingWeight_ = reversalWeight_ = 0.0;
    reversalRef_mm_ = NAN;
    refF_ = NAN;
    lastT_ = NAN;
    standing_s_ = 0.0;
    lastRef_ = NAN;
    holding_ = holdSpent_ = false;
    uHold_ = 0.0;
    uAvg_ = eAvg_ = NAN;
    hScaleF_ = dTtrF_ = NAN;
    event_.clear();
}

void ClosedLoop::adaptFeedForward(double dt_s) {
    if (!haveEstimate_ || !(gains_.feedForwardAdapt > 0) || feedback_ == Feedback::None) return;
    const int n = estimate_->nParams;
    // Inside the range an estimator's prior can reach (selfsense: h within x0.5-2, the
    // temperatures within 15 C), so a diverging parameter cannot command the extreme.
    const double h = hIndex_ >= 0 && hIndex_ < n && std::isfinite(estimate_->params[std::size_t(hIndex_)])
                         ? std::clamp(estimate_->params[std::size_t(hIndex_)], 0.5, 2.0) : 1.0;
    const double dT = dTIndex_ >= 0 && dTIndex_ < n && std::isfinite(estimate_->params[std::size_t(dTIndex_)])
                          ? std::clamp(estimate_->params[std::size_t(dTIndex_)], -15.0, 15.0) : 0.0;
    if (!std::isfinite(hScaleF_)) {
        hScaleF_ = 1.0;
        dTtrF_ = 0.0;
    }
    const double a = dt_s > 0 ? 1.0 - std::exp(-dt_s / gains_.feedForwardAdaptTau_s) : 0.0;
    hScaleF_ += a * (h - hScaleF_);
    dTtrF_ += a * (dT - dTtrF_);
}

double ClosedLoop::feedForwardHScale() const {
    return std::isfinite(hScaleF_) ? 1.0 + gains_.feedForwardAdapt * (hScaleF_ - 1.0) : 1.0;
}

double ClosedLoop::feedForwardDTtr_C() const {
    return std::isfinite(dTtrF_) ? gains_.feedForwardAdapt * dTtrF_ : 0.0;
}

// The steady voltage for delta_ref on the branch the set-point is moving along: the heating
// branch while it rises, the cooling branch while it falls (the hysteresis of 2.6 makes them
// ~1 V apart on the spring), the last one while it stands. After a reversal the weight moves
// from one branch to the other linearly in the set-point's travel since the reversal, over
// branchBlend_mm (0: at once): the reversed wire first crosses its hysteresis gap without moving,
// and the other outer branch at once drove it past the set-point (decision 54).
double ClosedLoop::feedForward(double t_s, double ref_mm) {
    const double now = setpoint_.voltage(t_s), before = setpoint_.voltage(std::max(0.0, t_s - 0.2));
    const bool wasRising = rising_;
    if (now > before + 1e-4) rising_ = true;
    else if (now < before - 1e-4) rising_ = false;
    if (rising_ != wasRising || !std::isfinite(reversalRef_mm_)) {
        reversalRef_mm_ = ref_mm;
        reversalWeight_ = coolingWeight_;
    }
    const double target = rising_ ? 0.0 : 1.0, blend = gains_.branchBlend_mm;
    if (!(blend > 0)) coolingWeight_ = target;
    else {
        const double moved = std::abs(ref_mm - reversalRef_mm_) / blend;
        coolingWeight_ = rising_ ? std::max(0.0, reversalWeight_ - moved) : std::min(1.0, reversalWeight_ + moved);
    }
    const double hS = feedback_ == Feedback::None ? 1.0 : feedForwardHScale();
    const double dT = feedback_ == Feedback::None ? 0.0 : feedForwardDTtr_C();
    if (coolingWeight_ <= 0.0) return map_->voltageFor(ref_mm, true, hS, dT);
    if (coolingWeight_ >= 1.0) return map_->voltageFor(ref_mm, false, hS, dT);
    return (1.0 - coolingWeight_) * map_->voltageFor(ref_mm, true, hS, dT) +
           coolingWeight_ * map_->voltageFor(ref_mm, false, hS, dT);
}

// The set-point under the rate limit, from the displacement at the start (0) so the first level
// is approached like every other one.
double ClosedLoop::filteredReference(double ref_mm, double dt_s) {
    if (!std::isfinite(refF_)) refF_ = 0.0;
    const double rate = gains_.referenceRate_mm_per_s;
    if (!(rate > 0)) return refF_ = ref_mm;
    if (dt_s > 0) refF_ += std::clamp(ref_mm - refF_, -rate * dt_s, rate * dt_s);
    return refF_;
}

const ControlOutput& ClosedLoop::step(const ControlInput& in, double programT_s, double uMax_V, bool held) {
    const double dt = std::isfinite(lastT_) ? in.t_s - lastT_ : 0.0;
    lastT_ = in.t_s;
    if (est_) {
        estimate_ = &est_->step(est::Sample{in.t_s, in.V_sma_V, in.R_meas_ohm, in.R_var_ohm2});
        haveEstimate_ = true;
        if (feedback_ == Feedback::Estimate && !fallback_ &&
            health_.update(*estimate_, std::isfinite(in.R_meas_ohm))) {
            fallback_ = true;
            event_ = "control: the estimate is unhealthy (" + health_.reason() +
                     "): heating at 0 V for the rest of the run";
        }
    }
    out_.delta_ref_mm = setpoint_.voltage(programT_s);
    out_.delta_fb_mm = feedback_ == Feedback::Estimate ? (haveEstimate_ ? estimate_->delta_mm : NAN)
                       : feedback_ == Feedback::Laser  ? in.delta_meas_mm
                                                       : NAN;
    if (fallback_ || held || !(programT_s < setpoint_.duration_s())) {
        out_.mode = fallback_ ? ControlMode::Fallback : held ? ControlMode::Held : ControlMode::Ended;
        out_.u_V = 0.0;
        pid_.freeze();
        return out_;
    }
    const double ref = filteredReference(out_.delta_ref_mm, dt);
    standing_s_ = std::abs(ref - out_.delta_ref_mm) < 1e-9 && std::abs(out_.delta_ref_mm - lastRef_) < 1e-6 ? standing_s_ + dt : 0.0;
    lastRef_ = out_.delta_ref_mm;
    adaptFeedForward(dt);
    const double uff = feedForward(programT_s, ref);
    if (feedback_ == Feedback::None) {
        out_.mode = ControlMode::OpenLoop;
        out_.u_V = std::clamp(uff, 0.0, std::max(0.0, uMax_V));
        return out_;
    }
    out_.mode = ControlMode::Closed;
    if (holdLevel(dt, ref)) {
        out_.u_V = std::clamp(uHold_, 0.0, std::max(0.0, uMax_V));
        pid_.follow(dt, ref, out_.delta_fb_mm, uff, out_.u_V, uMax_V);
        return out_;
    }
    out_.u_V = pid_.update(dt, ref, out_.delta_fb_mm, uff, uMax_V);
    // The voltage the loop has been applying (0.5 s mean): what a hold keeps.
    const double a = dt > 0 ? 1.0 - std::exp(-dt / 0.5) : 1.0;
    uAvg_ = std::isfinite(uAvg_) ? uAvg_ + a * (out_.u_V - uAvg_) : out_.u_V;
    return out_;
}

// Holding a level (gains.holdAfter_s; docs/control.md, "Holding a level"). On a level the
// estimate still changes its mind about the wire (which hypothesis explains R, how stiff it is,
// where its transformation lines are: decision 81), and a loop that holds the estimate on the
// set-point moves the wire by every such change, while at a constant voltage the wire, once at
// its steady state inside its hysteresis, stands. So after the set-point has stood for
// holdAfter_s, and the loop has brought the estimate's 1 s mean within holdEnter_mm of it (an
// overshoot the estimate sees is taken down first: its band is no tolerance for an offset it
// knows of), the loop keeps the voltage it has been applying (its 0.5 s mean), and resumes the
// PID, from the held voltage, when the set-point moves or when the estimate's 1 s mean leaves
// the set-point by more than holdBand_sd of the estimate's own sd (then not again on this level:
// the estimate has seen the wire move, or no longer believes it is there).
bool ClosedLoop::holdLevel(double dt_s, double ref_mm) {
    if (feedback_ != Feedback::Estimate || !(gains_.holdAfter_s > 0) || !haveEstimate_) return false;
    if (!(standing_s_ > 0)) {  // the set-point moves: a new level, whose error the mean starts from
        holding_ = holdSpent_ = false;
        eAvg_ = NAN;
    }
    const double e = ref_mm - out_.delta_fb_mm;
    if (!std::isfinite(e)) return holding_;
    const double a = dt_s > 0 ? 1.0 - std::exp(-dt_s / 1.0) : 1.0;
    eAvg_ = std::isfinite(eAvg_) ? eAvg_ + a * (e - eAvg_) : e;
    const double band = gains_.holdBand_sd * estimate_->delta_sd_mm;
    if (holding_ && !(std::abs(eAvg_) <= band)) holding_ = false, holdSpent_ = true;
    else if (!holding_ && !holdSpent_ && standing_s_ >= gains_.holdAfter_s && std::abs(eAvg_) <= gains_.holdEnter_mm &&
             std::isfinite(uAvg_)) {
        holding_ = true;
        uHold_ = uAvg_;
    }
    return holding_;
}

std::string ClosedLoop::takeEvent() {
    std::string e;
    e.swap(event_);
    return e;
}

} // namespace sma::ctrl
