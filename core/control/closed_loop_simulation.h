#pragma once
// The closed loop against the plant simulator, without Qt or devices: a wire (the parameter set
// moved by a ModelAdjust, wire_deviation.h) sampled at 100 Hz with the rig's noise on R and on
// the laser, the loop stepped on every sample and its voltage applied from the end of each
// block of 5 samples (the DAQ takes one set-point per block, as on the rig). Used by the tests,
// `smasense-cli calibrate control` and `smasense-cli control-targets`; the session runs the same
// ClosedLoop on the simulated rig.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "control/closed_loop.h"
#include "control/control_gains.h"
#include "model/material_params.h"
#include "model/sma_model.h"
#include "waveform/waveform.h"

namespace sma::ctrl {

struct ClosedLoopSimOptions {
    double dt_s = 0.01;
    int blockSamples = 5;
    double noiseR_ohm = 0.05;
    double noiseLaser_mm = 0.003;
    double maxVoltage_V = 7.0;      // across the wire
    double maxTemperature_C = 150.0;
    std::uint64_t seed = 1;
    std::string filter = "selfsense";  // the feedback estimator (Feedback::Estimate)
    double q = 1e-6, r = 0.0025;
    // Run the feedback filter beside any feedback (an observer: its estimate, band and NIS in
    // the rows), as `control-targets --nis-survey` does.
    bool observe = false;
};

struct ClosedLoopRow {
    double t_s, delta_ref_mm, delta_true_mm, delta_fb_mm, u_V, T_true_C;
    ControlMode mode;
    double delta_est_mm = NAN, delta_sd_mm = NAN, nis = NAN;  // the filter's, when it runs (NaN nis: no R)
};

// What the health rule would have seen (docs/control.md, "The NIS limit"): the highest level the
// NIS window mean (200 measured samples, as ControlHealth) stayed above for hold_s, i.e. the
// nis_limit at which the run would have fallen back; and the estimate's displacement error
// (RMS, the share inside +-2 sigma) after the first 5 s.
struct ObserverFigures {
    double nisHeld = 0, estRms_mm = NAN, within2sd = NAN;
};
ObserverFigures observerFigures(const std::vector<ClosedLoopRow>& rows, double hold_s = 2.0);

// The loop's figures on a profile (docs/control.md, "Targets").
struct TrackingFigures {
    double rms_mm = 0;        // after each step settled (its last 10 s if it never did), or after the first 10 s
    double overshoot_mm = 0;  // the largest excursion beyond a step's new level
    double settle_s = 0;      // the slowest 2 % settling of a step (settlingIndex in the .cpp; NaN: one never settled)
    double maxU_V = 0;
    bool fellBack = false;    // the health rule cut the heating (ctrl_mode 3)
    // The true error (delta_ref - delta_true) split over the same samples as rms_mm: the
    // feedback's own error (delta_fb - delta_true: the estimate's, or the laser's noise) and the
    // loop's (delta_ref - delta_fb: what the controller left). Their sum is the true error; the
    // RMS of each, and their correlation. NaN without feedback (none).
    double fbErr_rms_mm = NAN, loopErr_rms_mm = NAN, corr = NAN;
};

// The wire actually simulated: params moved by wire, on system; the loop's model is params.
std::vector<ClosedLoopRow> simulateClosedLoop(const MaterialParams& params, SystemKind system, const ModelAdjust& wire,
                                              const Waveform& setpoint_mm, const ControlGains& gains, Feedback fb,
                                              const ClosedLoopSimOptions& o = {});
// steps: the profile is piecewise constant (each level a step to settle); otherwise tracking.
TrackingFigures trackingFigures(const std::vector<ClosedLoopRow>& rows, bool steps);

} // namespace sma::ctrl
