// smasense-cli calibrate noise | q-sweep | heat: the workflows that read one recording, on one
// recording (a summary, or --json) or on several recordings and folders (a batch:
// calibrate_batch.h). Each says when its result is suspect: noise on a recording that is not a
// constant resistance, q-sweep with the best q at the grid's edge.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "calibration/calibration_record.h"
#include "calibration/heat_fit.h"
#include "calibration/noise_calibration.h"
#include "calibration/q_sweep.h"
#include "cli/arg_parser.h"
#include "cli/calibrate_batch.h"
#include "cli/calibrate_common.h"
#include "cli/cli_output.h"
#include "cli/commands.h"
#include "cli/progress_bar.h"
#include "estimators/offline_run.h"
#include "io/recording_params.h"
#include "io/recording_reader.h"

namespace sma::cli {
namespace {

const char* kBatchIn = " (repeat it, or name a folder, for a batch: a row per recording)";
const char* kBatchOut = "batch: write the table as CSV, a row per recording";

// In a single run --out is not the batch table; refuses it where the workflow has no --out.
void refuseSingleOut(const ArgParser& ap, const std::string& cmd) {
    if (ap.has("out")) throw UsageError(cmd + ": --out writes a batch's table (several --in, or a folder)");
}

void printWarnings(const std::vector<std::string>& warnings) {
    for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
}

void printNoise(const cal::NoiseCalibration& c, const std::string& in) {
    std::cout << "Resistance noise from " << in << " (" << c.n << " samples of " << c.channel;
    if (c.skipped) std::cout << ", " << c.skipped << " without a value skipped";
    std::cout << ")\n"
              << "  nominal      " << fixed(c.nominal_ohm, 4) << " ohm\n"
              << "  mean         " << fixed(c.mean_ohm, 5) << " ohm\n"
              << "  bias         " << fixed(c.bias_ohm, 5) << " ohm (+- " << fixed(c.bias_se_ohm, 5) << ")\n"
              << "  variance     " << sci(c.variance_ohm2) << " ohm^2 (sd " << fixed(c.sd_ohm, 5) << " ohm, +- "
              << fixed(100 * c.variance_rel_se, 1) << " %)\n"
              << "  use          --r " << sci(c.r_ohm2) << " (measurement variance of the filters)\n"
              << "  histogram\n";
    std::size_t most = 1;
    for (auto k : c.histogram.counts) most = std::max(most, k);
    for (std::size_t b = 0; b < c.histogram.counts.size(); ++b) {
        const double lo = c.histogram.low_ohm + b * c.histogram.binWidth_ohm;
        const std::size_t len = c.histogram.counts[b] * 40 / most;
        std::cout << "    " << pad(fixed(lo, 4), 10) << " " << pad(std::to_string(c.histogram.counts[b]), 6) << " "
                  << std::string(len, '#') << "\n";
    }
    if (!c.warnings.empty()) std::cout << "  suspect      yes: see the warning (stderr)\n";
}

// The grid as a table with a log-scale bar per q (as Fig. 4.11d), the best q marked.
void printQSweep(const cal::QSweepResult& r, const std::string& in, std::size_t samples, const std::string& label,
                 SystemKind system, double r_ohm2) {
    std::cout << "Q sweep of " << r.filter << " on " << in << " (" << samples << " samples, params " << label
              << ", " << toString(system) << ", r " << sci(r_ohm2) << " ohm^2, " << fixed(r.seconds, 2) << " s)\n"
              << "         q    rmse_mm  thesis_mm  max_err_mm\n";
    double lo = INFINITY, hi = 0;
    for (const auto& g : r.grid)
        if (!g.diverged) {
            lo = std::min(lo, g.rmse_mm);
            hi = std::max(hi, g.rmse_mm);
        }
    for (std::size_t i = 0; i < r.grid.size(); ++i) {
        const auto& g = r.grid[i];
        std::cout << "  " << pad(sci(g.q), 8) << "  " << pad(num(g.rmse_mm, 5), 9) << "  " << pad(num(g.rmse_thesis_mm, 5), 9)
                  << "  " << pad(num(g.max_err_mm, 4), 10) << "  ";
        if (g.diverged) std::cout << "diverged";
        else if (hi > lo && lo > 0) {  // log scale, as Fig. 4.11d
            const double t = std::log(g.rmse_mm / lo) / std::log(hi / lo);
            std::cout << std::string(static_cast<std::size_t>(1 + 30 * t), '#');
        }
        if (i == r.bestIndex) std::cout << "  <- best";
        std::cout << "\n";
    }
    std::cout << "  best         q " << sci(r.best_q) << ", rmse " << fixed(r.best_rmse_mm, 5) << " mm";
    if (!r.warnings.empty()) std::cout << " (at the grid's edge: see the warning)";
    std::cout << "\n";
    if (r.qInsensitive)
        std::cout << "  note         the RMSE does not depend on q: filter '" << r.filter << "' does not use settings.q\n";
}

cal::NoiseChannel noiseChannel(const std::string& ch, const std::string& cmd) {
    if (ch == "R_meas_ohm") return cal::NoiseChannel::ResistanceColumn;
    if (ch == "voltages") return cal::NoiseChannel::Voltages;
    if (ch != "auto") throw UsageError(cmd + ": --channel must be auto, R_meas_ohm or voltages");
    return cal::NoiseChannel::Auto;
}

} // namespace

int calibrateNoiseCommand(const Args& args) {
    const std::string cmd = "smasense-cli calibrate noise";
    ArgParser ap(cmd,
                 "Measurement noise of the resistance channel (thesis 4.3.3a): a recording made with a known\n"
                 "resistor in place of the wire. Reads R_meas_ohm, or computes R = V_sma / (V_T - V_sma) R0 (4.2)\n"
                 "from V_T_V and V_sma_V. Reports the bias, the variance (the r of the filters) and a histogram,\n"
                 "and warns when the recording is not a constant resistance (the voltage changes, R drifts).");
    ap.repeatable("in", "rec.csv|dir", std::string("the recording") + kBatchIn, true);
    ap.required("nominal-ohm", "R", "the resistor's known value, ohm");
    ap.option("channel", "auto|R_meas_ohm|voltages", "where the resistance comes from", "auto");
    ap.option("r0-ohm", "R0", "the divider's reference resistor (voltages channel)", "5");
    ap.option("bins", "N", "histogram bins", "20");
    ap.option("out", "table.csv", kBatchOut);
    ap.flag("json", "print the result as one JSON object");
    if (!ap.parse(args)) return kOk;
    const double nominal = ap.number("nominal-ohm");
    const cal::NoiseChannel channel = noiseChannel(ap.get("channel"), cmd);
    const long long bins = ap.integer("bins");
    if (bins < 1 || bins > 200) throw UsageError(cmd + ": --bins must be in [1, 200]");
    if (!(nominal > 0)) throw UsageError(cmd + ": --nominal-ohm must be > 0");
    const double r0 = ap.number("r0-ohm");
    auto one = [&](const std::string& in) {
        return cal::calibrateNoise(cal::noiseDataFromRecording(readRecording(in), channel, r0), nominal,
                                   static_cast<int>(bins));
    };
    const std::vector<std::string> ins = ap.all("in");
    if (isBatch(ins))
        return calibrateBatch(cmd, ap, ins, {"n", "mean_ohm", "bias_ohm", "sd_ohm", "r_ohm2"},
                              [&](const std::string& in) { return cal::toJson(one(in)); });
    refuseSingleOut(ap, cmd);
    const std::string in = ins.front();
    const cal::NoiseCalibration c = one(in);
    if (ap.isSet("json")) {
        json::Value j = cal::toJson(c);
        j.set("in", in);
        printJson(j);
        return kOk;
    }
    printNoise(c, in);
    printWarnings(c.warnings);
    return kOk;
}

namespace {

// What one q sweep ran on and found.
struct QSweepRun {
    cal::QSweepResult r;
    std::string label;
    SystemKind system = SystemKind::Spring;
    double r_ohm2 = 0;
    std::size_t samples = 0;
};

QSweepRun runQSweep(const ArgParser& ap, const std::string& in, const cal::QSweepOptions& o, bool progress,
                    const std::string& cmd) {
    const std::string filter = ap.get("filter");
    const Recording rec = readRecording(in);
    if (!ap.isSet("json")) printWarnings(rec.warnings);
    const est::EstimationInput input = est::estimationInput(rec);
    QSweepRun run;
    run.samples = input.t.size();
    const MaterialParams p =
        ap.has("params") ? (run.label = ap.get("params"), loadSet(run.label)) : validated(paramsOfRecording(rec, &run.label));
    run.system = systemOf(ap, &rec, cmd);
    est::EstimatorSettings settings;
    if (ap.has("r")) settings.r = ap.number("r");
    else settings.r = measurementVarianceOfRecording(rec, settings.r);
    if (!(settings.r > 0)) throw UsageError(cmd + ": --r must be > 0");
    run.r_ohm2 = settings.r;
    try {
        est::makeEstimator(filter, p, run.system, settings);
    } catch (const std::invalid_argument& e) {
        throw UsageError(cmd + ": " + e.what());
    }
    ProgressBar bar("q sweep");
    cal::CalibrationControl control;
    if (progress)
        control.onProgress = [&](const cal::CalibrationProgress& pr) {
            bar.update(pr.fraction, "q " + sci(pr.q) + "  rmse " + num(pr.objective, 4) + " mm");
        };
    run.r = cal::sweepQ(input, filter, p, run.system, settings, o, control, in);
    return run;
}

json::Value qSweepJson(const QSweepRun& run) {
    json::Value j = cal::toJson(run.r);
    j.set("params", run.label);
    j.set("system", toString(run.system));
    j.set("r_ohm2", run.r_ohm2);
    return j;
}

} // namespace

int calibrateQSweepCommand(const Args& args) {
    const std::string cmd = "smasense-cli calibrate q-sweep";
    ArgParser ap(cmd,
                 "Process-noise sweep (thesis 4.3.3b, 4.4.3, Figs. 4.11c-d): runs the filter over the recording\n"
                 "for each Q = q I of a log grid and reports the displacement RMSE against delta_meas_mm (the\n"
                 "standard RMSE; the thesis's printed formula divides by the sum of indices, THESIS-NOTES slip\n"
                 "14, and is listed beside it). Both cores: two filter instances run side by side. Warns when\n"
                 "the best q is at the edge of the grid (widen it).");
    ap.repeatable("in", "rec.csv|dir", std::string("recording with measured displacement") + kBatchIn, true);
    ap.required("filter", "name", "ekf-implicit, ekf-explicit, ukf, ekf-varq, ekf-aug (selfsense/openloop ignore q)");
    ap.option("params", "file|builtin", "the filter's parameter set (default: the one the recording names)");
    ap.option("system", "spring|beam", "bias system (default: the recording's, else spring)");
    ap.option("q-min", "Q", "smallest q", "1e-8");
    ap.option("q-max", "Q", "largest q", "1");
    ap.option("per-decade", "N", "grid points per decade", "3");
    ap.option("r", "R", "measurement variance, ohm^2 (default: the recording's noise_R_ohm squared, else 0.05^2)");
    ap.option("workers", "N", "threads", "2");
    ap.option("out", "table.csv", kBatchOut);
    ap.flag("json", "print the result as one JSON object");
    if (!ap.parse(args)) return kOk;
    cal::QSweepOptions o;
    o.qMin = ap.number("q-min");
    o.qMax = ap.number("q-max");
    o.perDecade = static_cast<int>(ap.integer("per-decade"));
    o.workers = static_cast<int>(ap.integer("workers"));
    if (o.workers < 1 || o.workers > 64) throw UsageError(cmd + ": --workers must be in [1, 64]");
    try {
        (void)cal::logGrid(o.qMin, o.qMax, o.perDecade);
    } catch (const std::invalid_argument& e) {
        throw UsageError(cmd + ": " + e.what());
    }
    const std::vector<std::string> ins = ap.all("in");
    if (isBatch(ins))
        return calibrateBatch(cmd, ap, ins, {"filter", "best_q", "best_rmse_mm"},
                              [&](const std::string& in) { return qSweepJson(runQSweep(ap, in, o, false, cmd)); });
    refuseSingleOut(ap, cmd);
    const std::string in = ins.front();
    const QSweepRun run = runQSweep(ap, in, o, true, cmd);
    if (ap.isSet("json")) {
        json::Value j = qSweepJson(run);
        j.set("in", in);
        printJson(j);
        return kOk;
    }
    printQSweep(run.r, in, run.samples, run.label, run.system, run.r_ohm2);
    printWarnings(run.r.warnings);
    return kOk;
}

namespace {

cal::HeatFitOptions heatOptions(const ArgParser& ap, const std::string& cmd) {
    cal::HeatFitOptions o;
    const std::string start = ap.get("start");
    if (start == "params") o.start = cal::HeatFitStart::ParameterSet;
    else if (start == "table-4.1") o.start = cal::HeatFitStart::ThesisTable41Initial;
    else if (start != "auto") throw UsageError(cmd + ": --start must be auto, params or table-4.1");
    o.substep_s = ap.number("substep");
    if (!(o.substep_s > 0) || o.substep_s > 0.1) throw UsageError(cmd + ": --substep must be in (0, 0.1] s");
    o.workers = static_cast<int>(ap.integer("workers"));
    if (o.workers < 1 || o.workers > 64) throw UsageError(cmd + ": --workers must be in [1, 64]");
    return o;
}

cal::HeatFitResult runHeatFit(const ArgParser& ap, const std::string& in, const MaterialParams& p,
                              cal::HeatFitOptions o, bool progress, const std::string& cmd) {
    const Recording rec = readRecording(in);
    if (!ap.isSet("json")) printWarnings(rec.warnings);
    o.system = systemOf(ap, &rec, cmd);
    const cal::HeatFitInput input = cal::heatFitInputFromRecording(rec);
    ProgressBar bar("heat fit");
    cal::CalibrationControl control;
    if (progress)
        control.onProgress = [&](const cal::CalibrationProgress& pr) {
            bar.update(pr.fraction, "stage " + std::to_string(pr.stage) + "/" + std::to_string(pr.stages) + "  it " +
                                        std::to_string(pr.step) + "  f " + num(pr.objective, 4) + " mm");
        };
    return cal::fitHeatTransfer(input, p, o, control);
}

void printHeatFit(const cal::HeatFitResult& r, const std::string& in, const std::string& paramsSpec,
                  const std::optional<std::string>& out) {
    std::cout << "Heat-transfer fit on " << in << " (" << r.measured << " measured samples, " << toString(r.system)
              << " rig, params " << paramsSpec << ")\n"
              << "  coefficient                         start       fitted\n";
    for (const auto& c : r.coefficients) {
        std::string key = c.key;
        key.resize(32, ' ');
        std::cout << "  " << key << "  " << pad(sci(c.start), 10) << "  " << pad(sci(c.fitted), 10)
                  << (c.fixed ? "  (fixed: started at 0)" : "") << "\n";
    }
    std::cout << "  objective 4.4   " << fixed(r.objective_before_mm, 4) << " -> " << fixed(r.objective_after_mm, 4)
              << " mm\n"
              << "  rmse            " << fixed(r.rmse_before_mm, 4) << " -> " << fixed(r.rmse_after_mm, 4) << " mm\n"
              << "  max error       " << fixed(r.max_err_before_mm, 4) << " -> " << fixed(r.max_err_after_mm, 4)
              << " mm\n"
              << "  search          " << r.iterations << " iterations, " << r.evaluations << " model runs, "
              << r.stopReason << ", " << fixed(r.seconds, 2) << " s\n";
    if (out) std::cout << "  written         " << *out << "\n";
    else std::cout << "  not written     (--out new.json writes the fitted set)\n";
}

// A batch row: the fit's summary and each fitted coefficient as a column of its own.
json::Value heatBatchJson(const cal::HeatFitResult& r) {
    json::Value j = cal::toJson(r);
    for (const auto& c : r.coefficients) j.set("fitted." + c.key, c.fitted);
    return j;
}

} // namespace

int calibrateHeatCommand(const Args& args) {
    const std::string cmd = "smasense-cli calibrate heat";
    ArgParser ap(cmd,
                 "Fits the convection coefficients so the open-loop model reproduces the measured displacement\n"
                 "(thesis 4.4.4, objective 4.4, Nelder-Mead): h0, h1 of 2.41 for the spring rig's quadratic-T\n"
                 "set, the six heating/cooling coefficients of 4.3 for the beam rig (from the Table 4.1\n"
                 "initial values). Prints the fit; with --out writes a NEW parameter file with the fit recorded\n"
                 "under \"calibration\". A batch (several --in, or a folder) fits each recording alone and writes\n"
                 "no set: --out is then the table as CSV.");
    ap.repeatable("in", "rec.csv|dir", std::string("recording with t_s, V_sma_V and delta_meas_mm") + kBatchIn, true);
    ap.required("params", "file|builtin", "the parameter set to start from");
    ap.option("system", "spring|beam", "bias system (default: the recording's, else spring)");
    ap.option("start", "auto|params|table-4.1", "start values (auto: spring the set, beam Table 4.1 initial)", "auto");
    ap.option("substep", "S", "plant sub-step of the final stage, s", "0.001");
    ap.option("workers", "N", "threads", "2");
    addOutOptions(ap);
    ap.flag("json", "print the result as one JSON object");
    if (!ap.parse(args)) return kOk;
    const std::string paramsSpec = ap.get("params");
    const std::vector<std::string> ins = ap.all("in");
    const bool batch = isBatch(ins);
    const std::optional<std::string> out = ap.maybe("out");
    if (out && !batch) checkOut(*out, paramsSpec, ap.isSet("force"));  // refuse a bad --out before the work
    if (out && batch && out->size() > 5 && out->substr(out->size() - 5) == ".json")
        throw UsageError(cmd + ": a batch writes no parameter set; its --out is the table (.csv): fit one recording "
                               "to write a set");
    const cal::HeatFitOptions o = heatOptions(ap, cmd);
    const MaterialParams p = loadSet(paramsSpec);
    if (batch)
        return calibrateBatch(cmd, ap, ins, {"rmse_before_mm", "rmse_after_mm", "iterations", "converged"},
                              [&](const std::string& in) { return heatBatchJson(runHeatFit(ap, in, p, o, false, cmd)); });
    const std::string in = ins.front();
    const cal::HeatFitResult r = runHeatFit(ap, in, p, o, true, cmd);
    if (out) writeOut(ap, cal::applyHeatFit(p, r, in), paramsSpec);
    if (ap.isSet("json")) {
        json::Value j = cal::toJson(r);
        json::Array history;
        for (double f : r.objectiveHistory) history.emplace_back(f);
        j.set("objective_history_mm", history);
        j.set("in", in);
        j.set("params", paramsSpec);
        if (out) j.set("out", *out);
        printJson(j);
        return kOk;
    }
    printHeatFit(r, in, paramsSpec, out);
    return kOk;
}

} // namespace sma::cli
