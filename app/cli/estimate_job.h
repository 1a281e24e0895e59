#pragma once
// What `smasense-cli estimate` runs on one recording: shared by the single-recording report
// (estimate_command.cpp) and the batch over several recordings and folders (estimate_batch.cpp).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "estimators/offline_run.h"
#include "io/recording_data.h"
#include "json/json_value.h"
#include "model/material_params.h"

namespace sma::cli {

class ArgParser;

struct EstimateJob {
    std::string inPath, paramsLabel;
    Recording rec;
    est::EstimationInput input;
    MaterialParams params;
    SystemKind system = SystemKind::Spring;
    est::EstimatorSettings settings;
};

// The recording, its input channels and the filter's set (paramsSpec, else the recording's).
// Returns the error text (file and line) on bad input, empty on success; the reader's and the
// input's warnings go to stderr when printWarnings.
std::string loadEstimateJob(const std::string& inPath, const std::optional<std::string>& paramsSpec,
                            EstimateJob& job, bool printWarnings);

// --system, --q, --r and --regenerate-sigma, defaulting to what the recording says. UsageError
// for a bad option; std::exception for a bad recorded value (it names the file).
void readEstimateSettings(const ArgParser& ap, EstimateJob& job);

// The filters --filter names ("all": every one; an unknown name is makeEstimator's usage error).
std::vector<std::string> estimateFilterNames(const std::string& which);

// One filter over the recording, with the model-adequacy monitor and the suspect-result checks
// (estimators/suspect_result.h): their warnings go into the metrics, and to stderr as
// "warning: <prefix><filter>: ..." when printWarnings.
est::RunMetrics runEstimateFilter(est::Estimator& e, const EstimateJob& job, const std::string& filter,
                                  const std::function<void(size_t, const est::Estimate&)>& sink, bool printWarnings,
                                  const std::string& prefix = {});

// A filter's metrics as the --json report writes them (NaN as null, "warnings" array).
json::Value estimateMetricsJson(const est::RunMetrics& m);

// The batch (several --in, or a folder): one table, --json one object and --out one CSV, with a
// row per recording and filter; bad recordings are reported by name and skipped.
int estimateBatch(const ArgParser& ap, const std::vector<std::string>& inValues);

} // namespace sma::cli
