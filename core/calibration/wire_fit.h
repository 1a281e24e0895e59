#pragma once
// The wire calibration (`smasense-cli calibrate wire`): fits, from one or more recordings with the
// laser, what a self-sensing estimator cannot learn on its own — the resistivities ρA, ρM (3.43 /
// 6.35-6.36) and the series resistance, the mounting pre-stress σ0 (3.6.1.3), the heat balance
// (one scale on h of 2.39 and on Cv), a common shift of As, Af, Ms, Mf, the bias stiffness, the
// latent heat λ and the maximum residual strain ε_l — jointly, by likelihood over the measured
// resistance and the measured displacement, and chooses the resistivity model (mixture 3.43 or
// modified 6.35-6.36) by its evidence.
//
//  * Model: the plant simulator driven by each recording's V_sma_V at its timestamps (linear
//    between samples) from the set's initial state, R at the terminals and the displacement
//    zeroed at the start like the laser (4.1).
//  * Likelihood: independent Gaussian errors, R with sd s_R and the laser with sd s_δ. Both are
//    unknown a priori (divider and ADC, the laser's own noise): the first pass takes them from the
//    recording's noise_R_ohm (else 0.05 Ω) and 0.01 mm, the second re-estimates them from the
//    residuals of the first (a concentrated likelihood) and refits from there.
//  * Prior: each parameter Gaussian around the set's value with the spread a wire's tolerance
//    gives (WireFitOptions); the fit is the posterior mode (MAP). A parameter the records do not
//    inform stays at the set's value with its prior spread, and is reported as not identified
//    (posterior sd above half the prior's): that is the statement "these records cannot tell".
//  * Search: Levenberg-Marquardt on the whitened residual vector [R; δ; prior], the Jacobian by
//    central differences (2n plant runs, in parallel). The residuals are not smooth below the
//    sub-step's zone-entry jitter, so the differences use steps of a tenth of each prior sd.
//  * Intervals: the Laplace approximation, Σ = (JᵀJ)⁻¹ at the mode, widened by the spread of every
//    other mode as good (further starts one prior sd away find them); 95 % intervals are ±1.96 sd
//    in the fitted coordinate (ln of a scale, or the value itself), mapped to the value.
//  * Resistivity model: both are fitted; the Laplace log-evidence ln p(data | model) decides.
//    A difference below 3 (a factor 20) is called undecided and the set's model is kept.
#include <cstddef>
#include <string>
#include <vector>

#include "calibration/calibration_control.h"
#include "io/recording_data.h"
#include "json/json_value.h"
#include "model/material_params.h"
#include "model/sma_model.h"

namespace sma::cal {

struct WireFitInput {
    std::vector<double> t_s, V_sma_V, R_meas_ohm, delta_meas_mm;  // NaN R / δ: not measured there
    double noiseR_ohm = 0.05;  // the recording's noise_R_ohm when it states one
    std::string source;
};

// Needs t_s, V_sma_V (finite), R_meas_ohm and delta_meas_mm (each at least 10 finite values, the
// displacement not constant); errors name the file and what is missing.
WireFitInput wireFitInputFromRecording(const Recording& rec);

// The fitted parameters, in this order.
enum WireParam { kRhoA, kRhoM, kRseries, kSigma0, kHScale, kCvScale, kTshift, kStiffness, kLambda, kEpsL, kWireParams };

// The keys of the parameters in WireParam order ("rhoA_ohm_mm", ..., "eps_l").
const std::vector<std::string>& wireParamKeys();

struct WireFitOptions {
    SystemKind system = SystemKind::Spring;
    double substep_s = 1e-3;
    int workers = 2;
    int maxIterations = 40;     // Levenberg-Marquardt iterations per pass
    int extraStarts = 4;        // further starts one prior sd away (0: only from the set)
    // Prior sds (a wire's tolerance); h, Cv, the temperatures and the series resistance default
    // to the set's "uncertainty" when < 0.
    double rho_rel_sd = 0.03;          // ρA, ρM: ln scale
    double sigma0_sd_MPa = 15.0;
    double h_rel_sd = -1, Cv_rel_sd = -1, T_sd_C = -1, Rs_sd_ohm = -1;
    double stiffness_rel_sd = -1;      // < 0: the set's (a calibrated spring or beam)
    double lambda_rel_sd = 0.3;        // not in the thesis: an estimate
    double epsL_rel_sd = 0.1;
    std::vector<std::string> fixed;    // keys (WireParameter::key) held at the set's value
    bool chooseModel = true;           // false: keep the set's resistivity model
    // The least spread the written set's "uncertainty" keeps (applyWireFit): what one session's fit
    // can promise for the next.
    double floorH_rel = 0.05, floorCv_rel = 0.03, floorT_C = 1.0, floorRs_ohm = 0.05;
};

struct WireParameter {
    std::string key, unit;            // "rhoA_ohm_mm", ...
    double start = 0, fitted = 0;     // values
    double lo95 = 0, hi95 = 0;        // 95 % interval of the value
    double priorSd = 0, posteriorSd = 0;  // in the fitted coordinate (ln scale or value)
    bool identified = false;          // posterior sd below half the prior's
    bool fixed = false;
};

struct WireModelFit {
    ResistivityModel model = ResistivityModel::Mixture;
    std::vector<WireParameter> params;
    double logEvidence = 0;            // Laplace, up to a constant common to both models
    double sR_ohm = 0, sDelta_mm = 0;  // noise estimated from the residuals
    double rmseR_before_ohm = 0, rmseR_after_ohm = 0;
    double rmseDelta_before_mm = 0, rmseDelta_after_mm = 0, maxDelta_after_mm = 0;
    int iterations = 0, runs = 0;
    std::size_t samplesR = 0, samplesDelta = 0;  // measured samples the fit used
    int equalModes = 0;                // starts that ended in a mode as good as the best (itself included)
    bool converged = false;
};

struct WireFitResult {
    SystemKind system = SystemKind::Spring;
    WireModelFit chosen;
    std::vector<WireModelFit> candidates;  // every model fitted (chosen among them)
    double logEvidenceMargin = 0;          // chosen minus the other (0 with one candidate)
    bool modelDecided = false;             // margin >= 3, or only one candidate
    std::vector<std::string> notIdentified;  // keys the records cannot tell
    std::vector<std::string> sources;
    std::size_t samplesR = 0, samplesDelta = 0;
    double seconds = 0;
    // The first recording against the model before (the set) and after (the chosen fit).
    struct Overlay {
        std::vector<double> t_s, R_meas, R_before, R_after, delta_meas, delta_before, delta_after;
    } overlay;
};

// Throws std::invalid_argument for bad input (naming the source) or nothing to fit,
// CalibrationCancelled when cancelled. Progress: one report per iteration.
WireFitResult fitWire(const std::vector<WireFitInput>& in, const MaterialParams& p, const WireFitOptions& o = {},
                      const CalibrationControl& control = {});

// The set moved to the fitted values (the chosen resistivity model), its "uncertainty" section the
// posterior spreads of h, Cv, the temperatures, the series resistance and the stiffness, and the fit
// recorded under "calibration" (what "wire", with every parameter's interval and what is unknown).
MaterialParams applyWireFit(const MaterialParams& p, const WireFitResult& r, const std::vector<std::string>& from);

json::Value toJson(const WireFitResult& r);

// The set p with parameter vector x (fitted coordinates, 0 = the set) applied: for tests and the
// overlay. model: the resistivity model to use.
MaterialParams wireAt(const MaterialParams& p, SystemKind system, const std::vector<double>& x, ResistivityModel model);

} // namespace sma::cal
