// smasense-cli estimate: runs estimators over a recording and scores them.
#include <cmath>
#include <iostream>
#include <memory>

#include "cli/arg_parser.h"
#include "cli/cli_output.h"
#include "cli/commands.h"
#include "cli/estimate_job.h"
#include "estimators/offline_run.h"
#include "estimators/suspect_result.h"
#include "io/recording_inputs.h"
#include "io/recording_params.h"
#include "io/recording_reader.h"
#include "io/recording_writer.h"
#include "model/material_params.h"
#include "app_version.h"

namespace sma::cli {

json::Value estimateMetricsJson(const est::RunMetrics& m) {
    json::Value j;
    auto num = [&](const char* k, double v) {
        if (std::isfinite(v)) j.set(k, v);
        else j.set(k, nullptr);
    };
    num("rmse_mm", m.rmse_mm);
    num("max_err_mm", m.max_err_mm);
    num("mean_nis", m.mean_nis);
    num("us_per_step", m.us_per_step);
    if (std::isfinite(m.rmse_true_mm)) {
        num("rmse_true_mm", m.rmse_true_mm);
        num("max_err_true_mm", m.max_err_true_mm);
        num("cover2sigma_true", m.cover2sigma_true);
        num("cover1sigma_true", m.cover1sigma_true);
    }
    num("cover2sigma_meas", m.cover2sigma_meas);
    j.set("steps", static_cast<double>(m.steps));
    j.set("diverged", m.diverged);
    if (m.diverged) num("diverged_at_s", m.diverged_at_s);
    j.set("recoveries", static_cast<double>(m.recoveries));
    json::Array w;
    for (const auto& x : m.warnings) w.emplace_back(x);
    j.set("warnings", w);
    return j;
}

namespace {

// The columns of `estimate --out`: the inputs, the estimates, each learned parameter and its sd,
// and the displacement references the recording has.
std::vector<std::string> estimateColumns(const std::vector<std::string>& parameterNames, const est::EstimationInput& in) {
    std::vector<std::string> cols{"t_s",       "V_sma_V", "R_meas_ohm", "T_est_C", "sigma_est_MPa",
                                  "xi_est",    "xiS_est", "delta_est_mm", "delta_sd_mm", "R_pred_ohm",
                                  "innov_ohm", "nis_1",   "P_T_C2",     "P_sigma_MPa2", "zone_est"};
    // The unit stays last: dTtr_C -> dTtr_est_C (io/recording_format.h, parameterColumn).
    for (const auto& n : parameterNames) cols.push_back(parameterColumn(n, "est"));
    for (const auto& n : parameterNames) cols.push_back(parameterColumn(n, "sd"));  // the filter's sd (empty: none)
    if (in.deltaMeas) cols.push_back("delta_meas_mm");
    if (in.deltaTrue) cols.push_back("delta_true_mm");
    return cols;
}

// One row of estimateColumns() for sample k; returns the number of values written.
std::size_t fillEstimateRow(const est::EstimationInput& in, std::size_t k, const est::Estimate& s,
                            std::size_t nParams, std::vector<double>& row) {
    std::size_t c = 0;
    for (double v : {in.t[k], in.V[k], in.R[k], s.T_C, s.sigma_MPa, s.xi, s.xiS, s.delta_mm, s.delta_sd_mm,
                     s.R_pred_ohm, s.innov_ohm, s.nis, s.P_T, s.P_sigma, static_cast<double>(s.zone)})
        row[c++] = v;
    for (std::size_t i = 0; i < nParams; ++i) row[c++] = s.params[i];
    for (std::size_t i = 0; i < nParams; ++i) row[c++] = s.paramsSd[i];
    if (in.deltaMeas) row[c++] = (*in.deltaMeas)[k];
    if (in.deltaTrue) row[c++] = (*in.deltaTrue)[k];
    return c;
}

void printJsonReport(const std::string& inPath, const std::string& paramsLabel, SystemKind system,
                     const est::EstimationInput& input, const std::vector<est::RunMetrics>& results) {
    json::Value j;
    j.set("in", inPath);
    j.set("params", paramsLabel);
    j.set("system", toString(system));
    j.set("steps", static_cast<double>(input.t.size()));
    json::Value filters;
    json::Array warnings;
    for (const auto& w : input.warnings) warnings.emplace_back(w);
    for (const auto& m : results) {
        filters.set(m.filter, estimateMetricsJson(m));
        for (const auto& w : m.warnings) warnings.emplace_back(m.filter + ": " + w);
    }
    j.set("filters", filters);
    j.set("warnings", warnings);
    printJson(j);
}

void printTable(const std::string& inPath, const std::string& paramsLabel, SystemKind system,
                const est::EstimatorSettings& settings, const est::EstimationInput& input,
                const std::vector<est::RunMetrics>& results) {
    const bool truth = input.deltaTrue != nullptr;
    std::cout << "Estimation on " << inPath << " (" << input.t.size() << " samples, params " << paramsLabel << ", "
              << toString(system) << ", r " << fixed(settings.r, 5) << " ohm^2)\n";
    std::cout << "  filter         us/step   rmse_mm  max_err_mm  mean_nis";
    if (truth) std::cout << "  rmse_true  max_true  cover1sd  cover2sd";
    std::cout << "\n";
    for (const auto& m : results) {
        std::string name = m.filter;
        name.resize(12, ' ');
        std::cout << "  " << name << cell(m.us_per_step, 2, 10) << cell(m.rmse_mm, 4, 10) << cell(m.max_err_mm, 4, 12)
                  << cell(m.mean_nis, 3, 10);
        if (truth)
            std::cout << cell(m.rmse_true_mm, 4, 11) << cell(m.max_err_true_mm, 4, 10) << cell(m.cover1sigma_true, 3, 10)
                      << cell(m.cover2sigma_true, 3, 10);
        std::cout << "\n";
        if (m.diverged) std::cout << "  warning: " << m.filter << " diverged at t = " << fixed(m.diverged_at_s, 3) << " s\n";
    }
}


void declareEstimateOptions(ArgParser& ap) {
    ap.repeatable("in", "rec.csv|dir", "recording to read; repeat it, or name a folder (its *.csv), for a batch: one "
                                       "row per recording and filter",
                  true);
    ap.option("filter", "name|all", "selfsense (recommended), ekf-implicit, ekf-explicit, ukf, ekf-varq, ekf-aug, "
                                    "openloop, or all; offline also smoother (RTS smoother of selfsense), pf "
                                    "(particle filter) and ann:net.json (calibrate ann)",
              "selfsense");
    ap.option("params", "file|builtin", "the filter's parameter set (default: the one the recording names)");
    ap.option("system", "spring|beam", "bias system (default: the recording's, else spring)");
    ap.option("q", "Q", "process noise of the thesis filters, Q = q I", "1e-6");
    ap.option("r", "R", "measurement variance in ohm^2 (default: the recording's noise_R_ohm squared, else "
                        "0.05^2)");
    ap.option("out", "est.csv", "write the estimates (one filter; with --filter all, the first); in a batch: the "
                                "table as CSV, a row per recording and filter");
    ap.flag("regenerate-sigma", "ukf: regenerate sigma points for the measurement update");
    ap.flag("json", "print the metrics as one JSON object");
}

// The --out recording of one filter: a writer and the step sink that fills it.
std::unique_ptr<RecordingWriter> openEstimateOut(const std::string& outPath, const EstimateJob& job,
                                                 const std::string& filter, const est::Estimator& e,
                                                 std::vector<double>& row,
                                                 std::function<void(size_t, const est::Estimate&)>& sink) {
    const auto pn = e.parameterNames();
    const std::vector<std::string> cols = estimateColumns(pn, job.input);
    RecordingInfo info;
    info.appVersion = SMA_APP_VERSION;
    info.params = job.paramsLabel;
    info.system = toString(job.system);
    info.filter = filterDescription(filter, job.settings.q, job.settings.r);
    info.device = "offline: " + job.inPath;
    auto writer = std::make_unique<RecordingWriter>(outPath, makeRecordingMetadata(info), cols);
    row.resize(cols.size());
    RecordingWriter* w = writer.get();
    sink = [w, &row, &job, n = pn.size()](size_t k, const est::Estimate& x) {
        w->appendRow(row.data(), fillEstimateRow(job.input, k, x, n, row));
    };
    return writer;
}

} // namespace

std::string loadEstimateJob(const std::string& inPath, const std::optional<std::string>& paramsSpec,
                            EstimateJob& job, bool printWarnings) {
    job.inPath = inPath;
    std::string error;
    try {
        job.rec = readRecording(job.inPath);
        job.input = est::estimationInput(job.rec);
        if (paramsSpec) {
            job.paramsLabel = *paramsSpec;
            job.params = loadParams(*paramsSpec);
        } else {
            job.params = paramsOfRecording(job.rec, &job.paramsLabel);
        }
        job.params.validateOrThrow(job.paramsLabel);
    } catch (const std::exception& e) {
        error = e.what();
    }
    if (printWarnings) {
        for (const auto& w : job.rec.warnings) std::cerr << "warning: " << w << "\n";
        if (error.empty())
            for (const auto& w : job.input.warnings) std::cerr << "warning: " << w << "\n";
    }
    return error;
}

void readEstimateSettings(const ArgParser& ap, EstimateJob& job) {
    try {
        if (auto s = ap.maybe("system")) job.system = parseSystemKind(*s);
        else job.system = systemOfRecording(job.rec);
    } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("smasense-cli estimate: ") + e.what());
    }
    est::EstimatorSettings& settings = job.settings;
    settings.q = ap.number("q");
    if (ap.has("r")) settings.r = ap.number("r");
    else settings.r = measurementVarianceOfRecording(job.rec, settings.r);
    if (!(settings.q >= 0) || !(settings.r > 0)) throw UsageError("smasense-cli estimate: --q must be >= 0, --r > 0");
    settings.regenerateSigmaPoints = ap.isSet("regenerate-sigma");
}

est::RunMetrics runEstimateFilter(est::Estimator& e, const EstimateJob& job, const std::string& filter,
                                  const std::function<void(size_t, const est::Estimate&)>& sink, bool printWarnings,
                                  const std::string& prefix) {
    est::RunMetrics m = est::runEstimatorWatched(e, job.input, job.params, sink);
    for (auto& w : est::suspectResultWarnings(m)) m.warnings.push_back(std::move(w));
    if (printWarnings)
        for (const auto& w : m.warnings) std::cerr << "warning: " << prefix << filter << ": " << w << "\n";
    return m;
}

std::vector<std::string> estimateFilterNames(const std::string& which) {
    if (which == "all") return est::estimatorNames();
    return {which};  // makeEstimator names an unknown one (a usage error)
}

int estimateCommand(const Args& args) {
    ArgParser ap("smasense-cli estimate",
                 "Runs a state estimator (or all of them) over a recording - measured or simulated - and\n"
                 "scores the displacement it infers from the resistance against the laser (and the truth\n"
                 "columns when the recording has them). 'openloop' is the model with no measurement: a\n"
                 "filter that does not beat it did not help. Several --in, or a folder, make a batch: one\n"
                 "table (--json one object, --out one CSV) with a row per recording and filter; a bad\n"
                 "recording is named and skipped (exit 1 after the rest).");
    declareEstimateOptions(ap);
    if (!ap.parse(args)) return kOk;
    const std::vector<std::string> ins = ap.all("in");
    if (ins.size() > 1 || expandRecordingInputs(ins).batch) return estimateBatch(ap, ins);
    EstimateJob job;
    if (const std::string error = loadEstimateJob(ins.front(), ap.maybe("params"), job, true); !error.empty()) {
        std::cerr << "error: " << error << "\n";
        return kInputError;
    }
    readEstimateSettings(ap, job);

    const std::string which = ap.get("filter");
    const std::vector<std::string> names = estimateFilterNames(which);
    std::vector<est::RunMetrics> results;
    for (size_t f = 0; f < names.size(); ++f) {
        std::unique_ptr<est::Estimator> e;
        try {
            e = est::makeEstimator(names[f], job.params, job.system, job.settings);
        } catch (const std::invalid_argument& ex) {
            if (which == "all") {
                std::cerr << "note: " << ex.what() << "\n";
                continue;
            }
            throw UsageError(std::string("smasense-cli estimate: --filter: ") + ex.what());
        }
        std::function<void(size_t, const est::Estimate&)> sink;
        std::vector<double> row;
        std::unique_ptr<RecordingWriter> writer;
        if (f == 0 && ap.maybe("out")) {
            try {
                writer = openEstimateOut(*ap.maybe("out"), job, names[f], *e, row, sink);
            } catch (const std::exception& ex) {
                std::cerr << "error: " << ex.what() << "\n";
                return kInputError;
            }
        }
        results.push_back(runEstimateFilter(*e, job, names[f], sink, !ap.isSet("json")));
        if (writer) writer->close();
    }

    if (ap.isSet("json")) printJsonReport(job.inPath, job.paramsLabel, job.system, job.input, results);
    else printTable(job.inPath, job.paramsLabel, job.system, job.settings, job.input, results);
    for (const auto& m : results)
        if (m.diverged && names.size() == 1) return kRuntimeError;
    return kOk;
}

} // namespace sma::cli
