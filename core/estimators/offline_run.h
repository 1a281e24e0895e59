#pragma once
// Runs an estimator over a recording and scores it: the one implementation behind
// `smasense-cli estimate`, the GUI's offline analysis and the calibration sweeps.
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "estimators/estimator.h"
#include "io/recording_data.h"
#include "model/material_params.h"

namespace sma::est {

struct RunMetrics {
    std::string filter;
    long long steps = 0;
    double us_per_step = 0;           // wall time of step() only
    double rmse_mm = NAN, max_err_mm = NAN;            // against delta_meas_mm
    double rmse_true_mm = NAN, max_err_true_mm = NAN;  // against delta_true_mm, when present
    double cover2sigma_true = NAN;    // fraction of samples with |delta - true| <= 2 sd
    double cover1sigma_true = NAN;    // ... <= 1 sd: a calibrated Gaussian band gives 0.68 and 0.95
    double cover2sigma_meas = NAN;
    double mean_nis = NAN;            // over samples that had a measurement
    long long nis_count = 0;          // those samples (the degrees of freedom of the NIS test)
    bool diverged = false;
    double diverged_at_s = NAN;
    long long recoveries = 0;
    std::vector<std::string> warnings;  // what says the model does not fit (model_adequacy_monitor.h)
};

// The channels an estimator needs, pulled out of a recording with clear errors.
struct EstimationInput {
    std::vector<double> t, V, R;
    const std::vector<double>* deltaMeas = nullptr;  // optional
    const std::vector<double>* deltaTrue = nullptr;  // optional
    const std::vector<double>* Rvar = nullptr;       // optional per-sample var(R), ohm^2 (column R_var_ohm2)
    // What makes the result doubtful, each naming the file: time gaps (steps > 10 s, after which
    // the filters restart: time_gap_guard.h), all times equal, R <= 0, no usable R at all.
    std::vector<std::string> warnings;
};
// Requires t_s, V_sma_V and R_meas_ohm (names the file and the missing column otherwise).
EstimationInput estimationInput(const Recording& rec);

// Steps the estimator over every sample (after reset()). onStep may be empty.
RunMetrics runEstimator(Estimator& e, const EstimationInput& in,
                        const std::function<void(size_t, const Estimate&)>& onStep = {});

// runEstimator with the model-adequacy monitor (model_adequacy_monitor.h) watching every step:
// its warnings, one line each, end up in RunMetrics::warnings. set: the estimator's parameter set.
RunMetrics runEstimatorWatched(Estimator& e, const EstimationInput& in, const MaterialParams& set,
                               const std::function<void(size_t, const Estimate&)>& onStep = {});

// Standard RMSE (divides by the number of samples; thesis 4.3.3 divides by the sum of
// indices, docs/thesis-errata.md slip 14).
double rmse(const std::vector<double>& a, const std::vector<double>& b);

} // namespace sma::est
