#pragma once
// Convective heat-transfer fit (thesis 4.4.4, Table 4.1, Fig. 4.19): the coefficients of h(T) that
// make the open-loop model reproduce the measured displacement of a recording.
//
//  * Model: the plant simulator (sim/plant_simulator.h) driven by the recording's V_sma_V at the
//    recording's timestamps (linear between samples), starting from the set's initial state;
//    its displacement is zeroed at the start like the laser (4.1).
//  * Objective 4.4: f = sqrt(sum_i (delta_model_i - delta_meas_i)^2), mm, over the samples that
//    have a measured displacement.
//  * Variables: the coefficients of the convection model of the chosen rig - h0, h1 of 2.41 for
//    quadratic-T (the spring rig), h0, alpha1 of 6.33 for linear-alpha, the six a0, b0, c0 of
//    4.3 (heating and cooling; c0 per Table 4.1, docs/thesis-errata.md slip 15) for heating-cooling. The
//    beam rig starts by default from the "Initial" column of Table 4.1, as the thesis did.
//    A set's convection "scale" is folded into the coefficients (the fitted set has scale 1).
//  * Search: Nelder-Mead (nelder_mead.h) in a scaled space. The coefficients are first taken as
//    u_i = ln(c_i / c_i,start) (positive by construction, all on one relative scale although
//    they differ by 1e5). Their effects on the displacement are nearly collinear (h0 against h1,
//    the six of 4.3 even more), which leaves a plain simplex crawling along a narrow valley for
//    thousands of evaluations. So the search runs in cycles: each probes the displacement's
//    sensitivity J = d delta / d u by central differences (+-2 %, 2n + 1 runs, in parallel) and
//    runs at most 10 n simplex iterations in the whitened coordinates z of the Gauss-Newton
//    metric, u = u_s + V L^-1/2 z with J^T J = V L V^T: there the valley is round. The simplex
//    starts from the better of u_s and the Gauss-Newton step, with an edge as long as that step;
//    the next cycle re-probes where it ended. The objective is still exactly 4.4.
//  * Stages: coarse plant sub-steps first (coarseSubsteps_s, 5 and 2.5 ms: 5x and 2.5x cheaper)
//    get close - each stops once a cycle gains < 3 % - and the final stage at substep_s re-probes
//    and polishes, so the result is that of the accurate model.
//  * Stopping: the objective is not smooth at the 0.1 % level (the zone status is judged once per
//    plant sub-step, so a tiny change of h can move a zone entry by one sub-step and the
//    displacement by a few um; docs/calibration.md). No simplex converges below that jitter, so
//    the fit ends when a whole cycle gains less than relTolerance (1 %) of the objective.
//  * A coefficient that starts at 0 (or below) cannot be scaled and stays fixed.
//  * Both cores: each worker owns a simulator; the probes run side by side and the simplex
//    evaluates its reflection with a speculative point (see nelder_mead.h).
#include <cstddef>
#include <string>
#include <vector>

#include "calibration/calibration_control.h"
#include "io/recording_data.h"
#include "json/json_value.h"
#include "model/material_params.h"
#include "model/sma_model.h"

namespace sma::cal {

struct HeatFitInput {
    std::vector<double> t_s;
    std::vector<double> V_sma_V;
    std::vector<double> delta_meas_mm;  // NaN: no measurement at that sample (skipped)
    std::string source;
};

// Needs t_s, V_sma_V (finite) and delta_meas_mm (at least 10 values, not constant); errors name
// the file and what is missing.
HeatFitInput heatFitInputFromRecording(const Recording& rec);

enum class HeatFitStart {
    Auto,                  // spring: the parameter set; beam: Table 4.1 initial values
    ParameterSet,          // the convection the set gives the rig
    ThesisTable41Initial,  // heating-cooling with the "Initial" column of Table 4.1
};

struct HeatFitOptions {
    SystemKind system = SystemKind::Spring;
    HeatFitStart start = HeatFitStart::Auto;
    double substep_s = 1e-3;        // plant sub-step of the final stage (the simulator's default)
    std::vector<double> coarseSubsteps_s{5e-3, 2.5e-3};  // earlier stages, coarsest first (<= substep_s: skipped)
    int workers = 2;
    int maxIterations = 1000;       // Nelder-Mead iterations per stage
    int maxEvaluations = 3000;      // objective evaluations per stage
    double relTolerance = 1e-2;     // the fit ends when a cycle gains less than this fraction of f
    double simplexTolerance = 0.02; // a cycle's simplex is converged at this size (whitened units / f)
};
struct HeatCoefficient {
    std::string key;           // JSON key under the convection object, e.g. "h0_W_per_mm2K", "heating.a0_W_per_mm2K"
    double start = 0, fitted = 0;
    bool fixed = false;        // started at <= 0: not searched
};

struct HeatFitResult {
    SystemKind system = SystemKind::Spring;
    ConvectionParams start, fitted;
    std::vector<HeatCoefficient> coefficients;
    double objective_before_mm = 0, objective_after_mm = 0;  // Eq. 4.4
    double rmse_before_mm = 0, rmse_after_mm = 0;
    double max_err_before_mm = 0, max_err_after_mm = 0;
    int iterations = 0, evaluations = 0;
    bool converged = false;
    std::string stopReason;
    std::vector<double> objectiveHistory;                    // best f per iteration, both stages (Fig. 4.19a)
    int stages = 0;
    std::vector<double> t_s, delta_meas_mm, delta_before_mm, delta_after_mm;  // overlay (Fig. 4.19b)
    std::size_t measured = 0;                                // samples with a measured displacement
    double seconds = 0;
};

// Table 4.1, "Initial" column (heating a0 1.8e-4, cooling a0 2e-4, b0 1e-6, c0 1e-8).
ConvectionParams thesisTable41Initial();

// The convection the model of `system` uses for set p (the beam's own if it has one).
ConvectionParams convectionOf(const MaterialParams& p, SystemKind system);

// The open-loop displacement (mm, zeroed at the start) for the recording's voltage with the given
// convection in the rig's place. NaN from the sample where the model stopped being finite.
std::vector<double> openLoopDisplacement(const HeatFitInput& in, const MaterialParams& p, SystemKind system,
                                         const ConvectionParams& c, double substep_s = 1e-3);

// Throws std::invalid_argument for bad input (naming in.source) or nothing to fit,
// CalibrationCancelled when cancelled. Progress: one report per Nelder-Mead iteration.
HeatFitResult fitHeatTransfer(const HeatFitInput& in, const MaterialParams& p, const HeatFitOptions& options = {},
                              const CalibrationControl& control = {});

// Keys max_err_before_mm, max_err_after_mm, rmse_before_mm, rmse_after_mm, iterations,
// objective_before_mm, objective_after_mm, convection (the fitted object as in a parameter
// file), coefficients {key: {start, fitted}}, evaluations, converged, seconds, system.
json::Value toJson(const HeatFitResult& r);

// The set with the fitted convection in the rig's place (thermal.convection for the spring,
// beam.convection for the beam), recorded under "calibration" (what "heat").
MaterialParams applyHeatFit(const MaterialParams& p, const HeatFitResult& r, const std::string& from);

} // namespace sma::cal
