// smasense-cli estimate over several recordings and folders (issue 24, item 4): each recording
// as the single report runs it, the results in one table (--json one object, --out one CSV)
// with a row per recording and filter. A bad recording is reported by name and skipped; the
// rest is analysed, and the exit status is then 1.
#include <algorithm>
#include <iostream>
#include <memory>

#include "cli/arg_parser.h"
#include "cli/batch_table.h"
#include "cli/cli_output.h"
#include "cli/estimate_job.h"
#include "cli/progress_bar.h"
#include "io/recording_inputs.h"

namespace sma::cli {
namespace {

struct BatchRow {
    std::string in, params, system;
    est::RunMetrics m;
};
struct Skipped {
    std::string in, error;
};

// The error with the file's name in front, unless it starts with it already (the reader's do).
std::string namedError(const std::string& file, const std::string& error) {
    return error.rfind(file, 0) == 0 ? error : file + ": " + error;
}

// Every filter of --filter over one loaded recording; unavailable ones are noted (filter all).
void runJob(const ArgParser& ap, const EstimateJob& job, bool json, std::vector<BatchRow>& rows) {
    const std::string which = ap.get("filter");
    for (const std::string& name : estimateFilterNames(which)) {
        std::unique_ptr<est::Estimator> e;
        try {
            e = est::makeEstimator(name, job.params, job.system, job.settings);
        } catch (const std::invalid_argument& ex) {
            if (which != "all") throw UsageError(std::string("smasense-cli estimate: --filter: ") + ex.what());
            if (!json) std::cerr << "note: " << job.inPath << ": " << ex.what() << "\n";
            continue;
        }
        rows.push_back({job.inPath, job.paramsLabel, toString(job.system),
                        runEstimateFilter(*e, job, name, {}, !json, job.inPath + ": ")});
    }
}

const std::vector<std::string>& batchColumns() {
    static const std::vector<std::string> c{
        "in",           "filter",          "params",           "system",           "steps",
        "us_per_step",  "rmse_mm",         "max_err_mm",       "mean_nis",         "rmse_true_mm",
        "max_err_true_mm", "cover1sigma_true", "cover2sigma_true", "cover2sigma_meas", "diverged",
        "diverged_at_s", "recoveries",     "warnings",         "error"};
    return c;
}

void writeCsv(const std::string& path, const std::vector<BatchRow>& rows, const std::vector<Skipped>& skipped) {
    BatchTable t(batchColumns());
    auto n = BatchTable::number;
    for (const auto& r : rows) {
        const est::RunMetrics& m = r.m;
        std::string warnings;
        for (const auto& w : m.warnings) warnings += (warnings.empty() ? "" : "; ") + w;
        t.addRow({{"in", r.in}, {"filter", m.filter}, {"params", r.params}, {"system", r.system},
                  {"steps", std::to_string(m.steps)}, {"us_per_step", n(m.us_per_step)}, {"rmse_mm", n(m.rmse_mm)},
                  {"max_err_mm", n(m.max_err_mm)}, {"mean_nis", n(m.mean_nis)}, {"rmse_true_mm", n(m.rmse_true_mm)},
                  {"max_err_true_mm", n(m.max_err_true_mm)}, {"cover1sigma_true", n(m.cover1sigma_true)},
                  {"cover2sigma_true", n(m.cover2sigma_true)}, {"cover2sigma_meas", n(m.cover2sigma_meas)},
                  {"diverged", m.diverged ? "1" : "0"}, {"diverged_at_s", n(m.diverged_at_s)},
                  {"recoveries", std::to_string(m.recoveries)}, {"warnings", warnings}});
    }
    for (const auto& s : skipped) t.addRow({{"in", s.in}, {"error", namedError(s.in, s.error)}});
    t.write(path);
}

void printBatchJson(const std::vector<BatchRow>& rows, const std::vector<Skipped>& skipped,
                    const std::vector<std::string>& notes, std::size_t analysed) {
    json::Value j;
    j.set("recordings", static_cast<double>(analysed));
    json::Array jr, js, jw;
    for (const auto& r : rows) {
        json::Value row = estimateMetricsJson(r.m);
        row.set("in", r.in);
        row.set("filter", r.m.filter);
        row.set("params", r.params);
        row.set("system", r.system);
        for (const auto& w : r.m.warnings) jw.emplace_back(r.in + ": " + r.m.filter + ": " + w);
        jr.push_back(row);
    }
    for (const auto& s : skipped) {
        json::Value o;
        o.set("in", s.in);
        o.set("error", namedError(s.in, s.error));
        js.push_back(o);
    }
    for (const auto& n : notes) jw.emplace_back(n);
    j.set("rows", jr);
    j.set("skipped", js);
    j.set("warnings", jw);
    printJson(j);
}

void printBatchTable(const std::vector<BatchRow>& rows, std::size_t analysed, std::size_t skipped) {
    const bool truth = std::any_of(rows.begin(), rows.end(), [](const BatchRow& r) { return std::isfinite(r.m.rmse_true_mm); });
    std::size_t width = 9;
    for (const auto& r : rows) width = std::max(width, std::min<std::size_t>(r.in.size(), 48));
    std::cout << "Estimation of " << analysed << " recording(s)" << (skipped ? ", " + std::to_string(skipped) + " skipped" : "")
              << "\n  " << std::string("recording").append(width - 9, ' ') << "  filter         us/step   rmse_mm  max_err_mm  mean_nis";
    if (truth) std::cout << "  rmse_true  max_true  cover1sd  cover2sd";
    std::cout << "\n";
    for (const auto& r : rows) {
        std::string in = r.in.size() > width ? "..." + r.in.substr(r.in.size() - width + 3) : r.in;
        in.resize(width, ' ');
        std::string name = r.m.filter;
        name.resize(12, ' ');
        const est::RunMetrics& m = r.m;
        std::cout << "  " << in << "  " << name << cell(m.us_per_step, 2, 10) << cell(m.rmse_mm, 4, 10)
                  << cell(m.max_err_mm, 4, 12) << cell(m.mean_nis, 3, 10);
        if (truth)
            std::cout << cell(m.rmse_true_mm, 4, 11) << cell(m.max_err_true_mm, 4, 10) << cell(m.cover1sigma_true, 3, 10)
                      << cell(m.cover2sigma_true, 3, 10);
        std::cout << (m.warnings.empty() ? "" : "  !") << "\n";
        if (m.diverged) std::cout << "  warning: " << r.in << ": " << m.filter << " diverged at t = " << fixed(m.diverged_at_s, 3) << " s\n";
    }
    if (std::any_of(rows.begin(), rows.end(), [](const BatchRow& r) { return !r.m.warnings.empty(); }))
        std::cout << "  (!: the filter has warnings, printed above on stderr)\n";
}

} // namespace

int estimateBatch(const ArgParser& ap, const std::vector<std::string>& inValues) {
    const bool json = ap.isSet("json");
    const RecordingInputs inputs = expandRecordingInputs(inValues);
    std::vector<Skipped> skipped;
    for (const auto& p : inputs.problems) skipped.push_back({p.path, p.message});
    if (!json)
        for (const auto& n : inputs.notes) std::cerr << "note: " << n << "\n";
    std::vector<BatchRow> rows;
    std::size_t analysed = 0;
    ProgressBar bar("estimate", true);
    for (std::size_t i = 0; i < inputs.files.size(); ++i) {
        const std::string& file = inputs.files[i];
        bar.update(double(i) / double(inputs.files.size()), std::to_string(i + 1) + "/" +
                                                                std::to_string(inputs.files.size()) + " " + file);
        EstimateJob job;
        std::string error = loadEstimateJob(file, ap.maybe("params"), job, false);
        if (error.empty()) {
            try {
                readEstimateSettings(ap, job);
            } catch (const UsageError&) {
                throw;
            } catch (const std::exception& e) {
                error = e.what();  // a bad recorded value (it names the file)
            }
        }
        if (!error.empty()) {
            skipped.push_back({file, error});
            continue;
        }
        bar.finish();
        if (!json)
            for (const auto* list : {&job.rec.warnings, &job.input.warnings})
                for (const auto& w : *list) std::cerr << "warning: " << w << "\n";
        runJob(ap, job, json, rows);
        ++analysed;
    }
    bar.finish();
    for (const auto& s : skipped) std::cerr << "skipped: " << namedError(s.in, s.error) << "\n";
    if (auto out = ap.maybe("out")) {
        try {
            writeCsv(*out, rows, skipped);
        } catch (const std::exception& e) {
            std::cerr << "error: " << e.what() << "\n";
            return kInputError;
        }
    }
    if (json) printBatchJson(rows, skipped, inputs.notes, analysed);
    else printBatchTable(rows, analysed, skipped.size());
    return skipped.empty() ? kOk : kInputError;
}

} // namespace sma::cli
