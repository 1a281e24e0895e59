#pragma once
// Process-noise sweep (thesis 4.3.3b / 4.4.3, Figs. 4.11c-d and 4.17c-d): run a filter over a
// recording with measured displacement for each Q = q I of a log grid and pick the q with the
// smallest displacement RMSE.
//
// RMSE is the standard one, sqrt(sum e^2 / n). The thesis prints sqrt(sum e^2 / sum_{i=1}^{n} i)
// (docs/thesis-errata.md slip 14), which is the standard RMSE times sqrt(2 / (n + 1)): same minimum, values
// smaller by that factor. Both are reported so the numbers can be set beside Fig. 4.11d.
//
// The grid points are independent, so `workers` threads (default 2, the machine's cores) take them
// in turn; each builds its own estimator through the factory, so no filter state is shared.
// A filter run that diverges is kept in the grid (diverged = true) but never picked.
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calibration/calibration_control.h"
#include "estimators/estimator.h"
#include "estimators/offline_run.h"
#include "json/json_value.h"
#include "model/material_params.h"

namespace sma::cal {

// qMin, qMin 10^(1/perDecade), ... up to qMax (inclusive within rounding). Throws
// std::invalid_argument for qMin <= 0, qMax < qMin or perDecade < 1.
std::vector<double> logGrid(double qMin, double qMax, int perDecade);

struct QSweepOptions {
    double qMin = 1e-8, qMax = 1.0;
    int perDecade = 3;
    std::vector<double> grid;   // explicit grid (overrides qMin/qMax/perDecade) if not empty
    int workers = 2;
};

struct QSweepPoint {
    double q = 0;
    double rmse_mm = NAN;            // against delta_meas_mm
    double rmse_thesis_mm = NAN;     // the printed formula of 4.3.3 (slip 14), for comparison
    double max_err_mm = NAN;
    double rmse_true_mm = NAN;       // against delta_true_mm, when the recording has it
    bool diverged = false;
};

struct QSweepResult {
    std::string filter;
    std::vector<QSweepPoint> grid;   // in grid order
    std::size_t bestIndex = 0;
    double best_q = NAN, best_rmse_mm = NAN;
    bool qInsensitive = false;       // every RMSE equal: the filter does not use settings.q
    double seconds = 0;
    std::vector<std::string> warnings;  // e.g. the best q at the grid's edge (gridEdgeWarning)
};

// The best q at the first or last grid point (the optimum may lie outside the grid), naming the
// source and the option that widens the grid; none when q does not matter or it is inside.
std::optional<std::string> gridEdgeWarning(const QSweepResult& r, const std::string& source = {});

// Builds one estimator for a given q; called concurrently from the workers (it must not share
// mutable state between the estimators it returns).
using EstimatorFactory = std::function<std::unique_ptr<est::Estimator>(double q)>;

// Throws std::invalid_argument when the input has no measured displacement (naming source) or
// every run diverged, CalibrationCancelled when cancelled. Progress: one report per grid point.
QSweepResult sweepQ(const est::EstimationInput& input, const EstimatorFactory& factory,
                    const QSweepOptions& options = {}, const CalibrationControl& control = {},
                    const std::string& source = {});

// The filter by name (est::makeEstimator), settings.q replaced by each grid value.
QSweepResult sweepQ(const est::EstimationInput& input, const std::string& filter, const MaterialParams& params,
                    SystemKind system, const est::EstimatorSettings& base, const QSweepOptions& options = {},
                    const CalibrationControl& control = {}, const std::string& source = {});

// Keys best_q, best_rmse_mm, grid [{q, rmse_mm, ...}], filter, q_insensitive, seconds, warnings.
json::Value toJson(const QSweepResult& r);

} // namespace sma::cal
