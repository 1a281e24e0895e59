#pragma once
// Finds the controller's gains on the simulated plant for a parameter set (issue 23,
// `smasense-cli calibrate control`): a Nelder-Mead search (calibration/nelder_mead.h) over
// log Kp, log Ki and log Kd, each candidate run in closed loop on the matched wire through the
// steps profile (1/4, 1/2, 3/4 of the stroke) on the tuning seeds, scored by a step-response
// cost: the mean squared error after each step settled, the overshoot squared (x10), and the
// slowest 2 % settling time (x1e-3 mm^2/s, so it breaks ties). The search never sees the
// reporting seeds: the figures it returns are from those.
// The targets cost (`calibrate control --cost targets`, decision 54) runs each candidate on the
// wires control-targets scores (matched and off the set) through both the steps and the sine
// profile and averages the step-response cost (the sine: its mean squared error alone): gains
// tuned on matched steps alone lost on the beam's sine off the set (decision 50).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "control/closed_loop_simulation.h"
#include "control/control_gains.h"

namespace sma::ctrl {

// The wires `smasense-cli control-targets` scores (docs/control.md, "Targets"): matched and off
// the set by h, Cv, the transformation temperatures and the bias stiffness.
struct TargetWire {
    const char* name;
    ModelAdjust adjust;
};
const std::vector<TargetWire>& targetWires();

struct GainTuningOptions {
    std::vector<std::uint64_t> tuneSeeds{1, 2};
    std::vector<std::uint64_t> reportSeeds{11, 12, 13};
    Feedback feedback = Feedback::Estimate;
    ClosedLoopSimOptions sim;
    int maxEvaluations = 80;
    ControlGains start;
    // The targets cost: every target wire, steps and sine (false: the matched wire's steps).
    bool targetsCost = false;
    // The options of the targets cost: tuned on seed 21 alone, reported on seeds 22-25.
    static GainTuningOptions targets();
};

struct GainTuningResult {
    ControlGains gains;
    double cost = 0;
    int evaluations = 0;
    TrackingFigures tuned;               // steps: mean over the tuning seeds (and the wires)
    std::vector<TrackingFigures> report; // steps: one per reporting seed (mean over the wires)
    // The targets cost only (empty / zero otherwise): the sine's figures, as tuned and report.
    TrackingFigures tunedSine;
    std::vector<TrackingFigures> reportSine;
    bool targetsCost = false;
    std::vector<std::uint64_t> reportSeeds;  // the seed of each report entry
};

// One line of a tuning's figures, as `calibrate control` and the Controller tab print them: the
// tuning seeds, then each reporting seed; for the targets cost the steps and the sine apart (a
// sine has no overshoot or settling: steps = false).
struct TuningReportRow {
    std::string label;
    TrackingFigures figures;
    bool steps = true;
};
std::vector<TuningReportRow> reportRows(const GainTuningResult& r);

double stepResponseCost(const TrackingFigures& f);
// A tracking run's cost (the sine): its mean squared error.
double trackingCost(const TrackingFigures& f);
GainTuningResult tuneGains(const MaterialParams& p, SystemKind system, const GainTuningOptions& o,
                           const std::function<void(int evaluation, double cost)>& progress = {});

} // namespace sma::ctrl
