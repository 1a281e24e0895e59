// smasense-cli calibrate <what>: the calibration workflows of thesis 4.3.2, 4.3.3, 4.4.2-4.4.4 and
// 6.2 (core/calibration) on files - a human summary, or one JSON object with --json. A workflow
// that changes the parameter set writes a NEW file (--out) with the fit recorded under
// "calibration"; the input set is never overwritten.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

#include "calibration/beam_modulus_fit.h"
#include "calibration/calibration_record.h"
#include "calibration/heat_fit.h"
#include "calibration/noise_calibration.h"
#include "calibration/q_sweep.h"
#include "calibration/stiffness_fit.h"
#include "calibration/transformation_temperatures.h"
#include "calibration/wire_fit.h"
#include "cli/arg_parser.h"
#include "cli/cli_output.h"
#include "cli/commands.h"
#include "io/recording_params.h"
#include "io/recording_reader.h"
#include "model/material_params.h"

namespace sma::cli {
namespace {

const char* kCalibrateUsage =
    "usage: smasense-cli calibrate <what> [options]\n"
    "\n"
    "Calibration workflows (docs/calibration.md). Each prints a summary, or one JSON object with --json.\n"
    "\n"
    "  stiffness      spring stiffness Ks from force-displacement pairs (thesis 4.3.2)\n"
    "  beam-modulus   Young's modulus and EI of the beam from a tensile test (4.4.2)\n"
    "  noise          bias and variance of the measured resistance, known resistor in place (4.3.3a)\n"
    "  q-sweep        displacement RMSE of a filter over a grid of process noise q (4.3.3b, 4.4.3)\n"
    "  heat           fit the convection coefficients to a recording, open loop (4.4.4, Table 4.1)\n"
    "  temperatures   DSC transformation temperatures: zone overlap and zone algorithm (6.2)\n"
    "  wire           fit resistivities, resistance model, pre-stress, heat balance, temperatures, stiffness\n"
    "                 jointly to recordings with the laser (R and displacement), with intervals\n"
    "  ann            train the neural network of thesis 6.3 (ANN-I on a filter's estimates, ANN-II on\n"
    "                 the measurements) on recordings with the laser; apply with --filter ann:net.json\n"
    "\n"
    "Run 'smasense-cli calibrate <what> --help' for the options of a workflow.\n";

std::string num(double v, int decimals) { return std::isfinite(v) ? fixed(v, decimals) : std::string("-"); }

std::string sci(double v) {
    if (!std::isfinite(v)) return "-";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

std::string pad(std::string s, std::size_t n) {
    if (s.size() < n) s.insert(0, n - s.size(), ' ');
    return s;
}

MaterialParams validated(MaterialParams p) {
    p.validateOrThrow();
    return p;
}

// A parameter set named on the command line; validated.
MaterialParams loadSet(const std::string& spec) { return validated(loadParams(spec)); }

SystemKind systemOf(const ArgParser& ap, const Recording* rec, const std::string& cmd) {
    try {
        if (auto s = ap.maybe("system")) return parseSystemKind(*s);
    } catch (const std::invalid_argument& e) {
        throw UsageError(cmd + ": --system: " + e.what());
    }
    return rec ? systemOfRecording(*rec) : SystemKind::Spring; // a bad recorded value names the file
}

// Writes the calibrated set to --out (named after the file unless --name), never over the input.
void writeOut(const ArgParser& ap, MaterialParams p, const std::string& inputSpec) {
    const std::string out = ap.get("out");
    p.name = ap.has("name") ? ap.get("name") : cal::paramsNameForFile(out);
    cal::writeCalibratedParams(p, out, inputSpec, ap.isSet("force"));
}

void addOutOptions(ArgParser& ap) {
    ap.option("out", "new.json", "write the calibrated parameter set to this NEW file (never the input)");
    ap.option("name", "NAME", "name of the written set (default: the file name without extension)");
    ap.flag("force", "allow --out to replace an existing file (never the input set)");
}

// A one-line progress bar on stderr, only when stderr is a terminal.
class ProgressBar {
public:
    explicit ProgressBar(std::string label) : label_(std::move(label)), on_(::isatty(STDERR_FILENO) == 1) {}
    ~ProgressBar() { finish(); }
    void update(double fraction, const std::string& detail) {
        if (!on_) return;
        const int width = 30;
        const int filled = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * width + 0.5);
        std::string bar(static_cast<std::size_t>(filled), '#');
        bar.resize(width, '-');
        std::cerr << "\r  " << label_ << " [" << bar << "] " << pad(std::to_string(static_cast<int>(fraction * 100)), 3)
                  << " %  " << detail << "   " << std::flush;
        shown_ = true;
    }
    void finish() {
        if (on_ && shown_) std::cerr << "\n";
        shown_ = false;
    }

private:
    std::string label_;
    bool on_;
    bool shown_ = false;
};

// ---------------------------------------------------------------------------------------------

int stiffness(const Args& args) {
    const std::string cmd = "smasense-cli calibrate stiffness";
    ArgParser ap(cmd,
                 "Spring stiffness from force-displacement pairs (thesis 4.3.2; the thesis found 0.24 N/mm).\n"
                 "The CSV has a header and the columns mass_g,delta_mm (F = m g, g = 9.80665 m/s^2) or\n"
                 "force_N,delta_mm. Least squares of delta on F (the load is the known quantity), Ks = 1/slope,\n"
                 "with the 95 % Student-t interval and the residuals.");
    ap.option("in", "pairs.csv", "the pairs");
    ap.option("params", "file|builtin", "parameter set to update when --out is given", "thesis-table-3.1");
    addOutOptions(ap);
    ap.flag("json", "print the result as one JSON object");
    if (!ap.parse(args)) return kOk;
    const std::string in = ap.get("in");
    const cal::StiffnessFit f = cal::fitStiffness(cal::stiffnessDataFromRecording(readRecording(in)));
    std::optional<MaterialParams> written;
    if (ap.has("out")) {
        written = cal::applyStiffness(loadSet(ap.get("params")), f, in);
        writeOut(ap, *written, ap.get("params"));
    }
    if (ap.isSet("json")) {
        json::Value j = cal::toJson(f);
        j.set("in", in);
        if (ap.has("out")) j.set("out", ap.get("out"));
        if (written) j.set("stiffness_rel_sd", written->uncertainty.stiffness_rel_sd);
        printJson(j);
        return kOk;
    }
    std::cout << "Spring stiffness from " << in << " (" << f.n << " pairs)\n"
              << "  Ks           " << fixed(f.Ks_N_per_mm, 4) << " N/mm, 95 % CI [" << fixed(f.Ks_ci95_low, 4) << ", "
              << num(f.Ks_ci95_high, 4) << "]\n"
              << "  intercept    F0 " << fixed(f.intercept_N, 4) << " N (delta0 " << fixed(f.delta0_mm, 4) << " mm)\n"
              << "  r2           " << fixed(f.r2, 6) << ", residual sd " << fixed(f.residualSd_mm, 4) << " mm\n"
              << "  residuals    force_N  resid_mm\n";
    double rmax = 0;
    for (double r : f.residuals_mm) rmax = std::max(rmax, std::abs(r));
    for (std::size_t i = 0; i < f.n; ++i) {
        const int len = rmax > 0 ? static_cast<int>(std::abs(f.residuals_mm[i]) / rmax * 20 + 0.5) : 0;
        const std::string bar(static_cast<std::size_t>(len), f.residuals_mm[i] < 0 ? '-' : '+');
        std::cout << "             " << pad(fixed(f.force_N[i], 4), 8) << "   " << pad(fixed(f.residuals_mm[i], 4), 8)
                  << "  " << bar << "\n";
    }
    if (written)
        std::cout << "  written      " << ap.get("out") << " (spring.Ks_N_per_mm; uncertainty.stiffness_rel_sd "
                  << num(written->uncertainty.stiffness_rel_sd, 4) << ", the selfsense prior)\n";
    return kOk;
}

int beamModulus(const Args& args) {
    const std::string cmd = "smasense-cli calibrate beam-modulus";
    ArgParser ap(cmd,
                 "Young's modulus of the beam sheet from a tensile test (thesis 4.4.2) and the flexural rigidity\n"
                 "EI = E b h^3 / 12 for the beam of the parameter set. Columns: strain (mm/mm) or strain_pct\n"
                 "(percent), and stress_MPa, in test order. The linear range is detected (steepest window,\n"
                 "grown while the points stay on the line) unless --range gives it.");
    ap.option("in", "tensile.csv", "the stress-strain record");
    ap.option("range", "lo:hi", "strain range to fit, in the units of the file's strain column");
    ap.option("params", "file|builtin", "parameter set with the beam geometry", "thesis-table-3.1");
    addOutOptions(ap);
    ap.flag("json", "print the result as one JSON object");
    if (!ap.parse(args)) return kOk;
    const std::string in = ap.get("in");
    const MaterialParams p = loadSet(ap.get("params"));
    const cal::TensileData data = cal::tensileDataFromRecording(readRecording(in));
    cal::BeamModulusOptions o;
    if (auto r = ap.maybe("range")) {
        const auto colon = r->find(':');
        char* end1 = nullptr;
        char* end2 = nullptr;
        const std::string a = r->substr(0, colon), b = colon == std::string::npos ? "" : r->substr(colon + 1);
        const double lo = std::strtod(a.c_str(), &end1), hi = std::strtod(b.c_str(), &end2);
        if (colon == std::string::npos || a.empty() || b.empty() || *end1 || *end2 || !(lo < hi))
            throw UsageError(cmd + ": --range must be lo:hi with lo < hi, e.g. 0.002:0.015");
        const double scale = data.percentInFile ? 0.01 : 1.0;
        o.strainRange = std::pair{lo * scale, hi * scale};
    }
    const cal::BeamModulusFit f = cal::fitBeamModulus(data, p.beam.geometry, o);
    if (ap.has("out")) writeOut(ap, cal::applyBeamModulus(p, f, in), ap.get("params"));
    if (ap.isSet("json")) {
        json::Value j = cal::toJson(f);
        j.set("in", in);
        if (ap.has("out")) j.set("out", ap.get("out"));
        printJson(j);
        return kOk;
    }
    std::cout << "Beam modulus from " << in << "\n"
              << "  E            " << fixed(f.E_MPa, 1) << " MPa, 95 % CI [" << fixed(f.E_ci95_low, 1) << ", "
              << fixed(f.E_ci95_high, 1) << "], r2 " << fixed(f.r2, 6) << "\n"
              << "  range        strain " << sci(f.strainLow) << " .. " << sci(f.strainHigh) << " (" << f.n
              << " points, data rows " << f.first + 1 << "-" << f.last + 1 << ", "
              << (f.detected ? "detected" : "given") << ")\n"
              << "  EI           " << fixed(f.EI_Nmm2, 2) << " N mm^2 (b " << f.width_mm << " mm, h " << f.thickness_mm
              << " mm; the set has " << fixed(p.beam.geometry.EI_Nmm2, 2) << ")\n";
    if (ap.has("out")) std::cout << "  written      " << ap.get("out") << " (beam.E_MPa, beam.EI_Nmm2)\n";
    return kOk;
}

int noise(const Args& args) {
    const std::string cmd = "smasense-cli calibrate noise";
    ArgParser ap(cmd,
                 "Measurement noise of the resistance channel (thesis 4.3.3a): a recording made with a known\n"
                 "resistor in place of the wire. Reads R_meas_ohm, or computes R = V_sma / (V_T - V_sma) R0 (4.2)\n"
                 "from V_T_V and V_sma_V. Reports the bias, the variance (the r of the filters) and a histogram.");
    ap.option("in", "rec.csv", "the recording");
    ap.option("nominal-ohm", "R", "the resistor's known value, ohm");
    ap.option("channel", "auto|R_meas_ohm|voltages", "where the resistance comes from", "auto");
    ap.option("r0-ohm", "R0", "the divider's reference resistor (voltages channel)", "5");
    ap.option("bins", "N", "histogram bins", "20");
    ap.flag("json", "print the result as one JSON object");
    if (!ap.parse(args)) return kOk;
    const std::string in = ap.get("in");
    const double nominal = ap.number("nominal-ohm");
    const std::string ch = ap.get("channel");
    cal::NoiseChannel channel = cal::NoiseChannel::Auto;
    if (ch == "R_meas_ohm") channel = cal::NoiseChannel::ResistanceColumn;
    else if (ch == "voltages") channel = cal::NoiseChannel::Voltages;
    else if (ch != "auto") throw UsageError(cmd + ": --channel must be auto, R_meas_ohm or voltages");
    const long long bins = ap.integer("bins");
    if (bins < 1 || bins > 200) throw UsageError(cmd + ": --bins must be in [1, 200]");
    if (!(nominal > 0)) throw UsageError(cmd + ": --nominal-ohm must be > 0");
    const cal::NoiseCalibration c = cal::calibrateNoise(
        cal::noiseDataFromRecording(readRecording(in), channel, ap.number("r0-ohm")), nominal, static_cast<int>(bins));
    if (ap.isSet("json")) {
        json::Value j = cal::toJson(c);
        j.set("in", in);
        printJson(j);
        return kOk;
    }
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
    return kOk;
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
    std::cout << "  best         q " << sci(r.best_q) << ", rmse " << fixed(r.best_rmse_mm, 5) << " mm\n";
    if (r.qInsensitive)
        std::cout << "  note         the RMSE does not depend on q: filter '" << r.filter << "' does not use settings.q\n";
}

int qSweep(const Args& args) {
    const std::string cmd = "smasense-cli calibrate q-sweep";
    ArgParser ap(cmd,
                 "Process-noise sweep (thesis 4.3.3b, 4.4.3, Figs. 4.11c-d): runs the filter over the recording\n"
                 "for each Q = q I of a log grid and reports the displacement RMSE against delta_meas_mm (the\n"
                 "standard RMSE; the thesis's printed formula divides by the sum of indices, THESIS-NOTES slip\n"
                 "14, and is listed beside it). Both cores: two filter instances run side by side.");
    ap.option("in", "rec.csv", "recording with measured displacement");
    ap.option("filter", "name", "ekf-implicit, ekf-explicit, ukf, ekf-varq, ekf-aug (selfsense/openloop ignore q)");
    ap.option("params", "file|builtin", "the filter's parameter set (default: the one the recording names)");
    ap.option("system", "spring|beam", "bias system (default: the recording's, else spring)");
    ap.option("q-min", "Q", "smallest q", "1e-8");
    ap.option("q-max", "Q", "largest q", "1");
    ap.option("per-decade", "N", "grid points per decade", "3");
    ap.option("r", "R", "measurement variance, ohm^2 (default: the recording's noise_R_ohm squared, else 0.05^2)");
    ap.option("workers", "N", "threads", "2");
    ap.flag("json", "print the result as one JSON object");
    if (!ap.parse(args)) return kOk;
    const std::string in = ap.get("in");
    const std::string filter = ap.get("filter");
    const Recording rec = readRecording(in);
    for (const auto& w : rec.warnings) std::cerr << "warning: " << w << "\n";
    const est::EstimationInput input = est::estimationInput(rec);
    std::string label;
    const MaterialParams p = ap.has("params") ? (label = ap.get("params"), loadSet(label)) : validated(paramsOfRecording(rec, &label));
    const SystemKind system = systemOf(ap, &rec, cmd);
    est::EstimatorSettings settings;
    if (ap.has("r")) settings.r = ap.number("r");
    else settings.r = measurementVarianceOfRecording(rec, settings.r);
    if (!(settings.r > 0)) throw UsageError(cmd + ": --r must be > 0");
    cal::QSweepOptions o;
    o.qMin = ap.number("q-min");
    o.qMax = ap.number("q-max");
    o.perDecade = static_cast<int>(ap.integer("per-decade"));
    o.workers = static_cast<int>(ap.integer("workers"));
    if (o.workers < 1 || o.workers > 64) throw UsageError(cmd + ": --workers must be in [1, 64]");
    try {
        (void)cal::logGrid(o.qMin, o.qMax, o.perDecade);
        est::makeEstimator(filter, p, system, settings);
    } catch (const std::invalid_argument& e) {
        throw UsageError(cmd + ": " + e.what());
    }
    ProgressBar bar("q sweep");
    cal::CalibrationControl control;
    control.onProgress = [&](const cal::CalibrationProgress& pr) {
        bar.update(pr.fraction, "q " + sci(pr.q) + "  rmse " + num(pr.objective, 4) + " mm");
    };
    const cal::QSweepResult r = cal::sweepQ(input, filter, p, system, settings, o, control, in);
    bar.finish();
    if (ap.isSet("json")) {
        json::Value j = cal::toJson(r);
        j.set("in", in);
        j.set("params", label);
        j.set("system", toString(system));
        j.set("r_ohm2", settings.r);
        printJson(j);
        return kOk;
    }
    printQSweep(r, in, input.t.size(), label, system, settings.r);
    return kOk;
}

int heat(const Args& args) {
    const std::string cmd = "smasense-cli calibrate heat";
    ArgParser ap(cmd,
                 "Fits the convection coefficients so the open-loop model reproduces the measured displacement\n"
                 "(thesis 4.4.4, objective 4.4, Nelder-Mead): h0, h1 of 2.41 for the spring rig's quadratic-T\n"
                 "set, the six heating/cooling coefficients of 4.3 for the beam rig (from the Table 4.1\n"
                 "initial values). Writes a NEW parameter file with the fit recorded under \"calibration\".");
    ap.option("in", "rec.csv", "recording with t_s, V_sma_V and delta_meas_mm");
    ap.option("params", "file|builtin", "the parameter set to start from");
    ap.option("system", "spring|beam", "bias system (default: the recording's, else spring)");
    ap.option("start", "auto|params|table-4.1", "start values (auto: spring the set, beam Table 4.1 initial)", "auto");
    ap.option("substep", "S", "plant sub-step of the final stage, s", "0.001");
    ap.option("workers", "N", "threads", "2");
    addOutOptions(ap);
    ap.flag("json", "print the result as one JSON object");
    if (!ap.parse(args)) return kOk;
    const std::string in = ap.get("in");
    const std::string paramsSpec = ap.get("params");
    const std::string out = ap.get("out");
    cal::checkCalibratedOutput(out, paramsSpec, ap.isSet("force"));  // refuse a bad --out before the work
    cal::HeatFitOptions o;
    const std::string start = ap.get("start");
    if (start == "params") o.start = cal::HeatFitStart::ParameterSet;
    else if (start == "table-4.1") o.start = cal::HeatFitStart::ThesisTable41Initial;
    else if (start != "auto") throw UsageError(cmd + ": --start must be auto, params or table-4.1");
    o.substep_s = ap.number("substep");
    if (!(o.substep_s > 0) || o.substep_s > 0.1) throw UsageError(cmd + ": --substep must be in (0, 0.1] s");
    o.workers = static_cast<int>(ap.integer("workers"));
    if (o.workers < 1 || o.workers > 64) throw UsageError(cmd + ": --workers must be in [1, 64]");
    const Recording rec = readRecording(in);
    for (const auto& w : rec.warnings) std::cerr << "warning: " << w << "\n";
    o.system = systemOf(ap, &rec, cmd);
    const MaterialParams p = loadSet(paramsSpec);
    const cal::HeatFitInput input = cal::heatFitInputFromRecording(rec);
    ProgressBar bar("heat fit");
    cal::CalibrationControl control;
    control.onProgress = [&](const cal::CalibrationProgress& pr) {
        bar.update(pr.fraction, "stage " + std::to_string(pr.stage) + "/" + std::to_string(pr.stages) + "  it " +
                                    std::to_string(pr.step) + "  f " + num(pr.objective, 4) + " mm");
    };
    const cal::HeatFitResult r = cal::fitHeatTransfer(input, p, o, control);
    bar.finish();
    writeOut(ap, cal::applyHeatFit(p, r, in), paramsSpec);
    if (ap.isSet("json")) {
        json::Value j = cal::toJson(r);
        json::Array history;
        for (double f : r.objectiveHistory) history.emplace_back(f);
        j.set("objective_history_mm", history);
        j.set("in", in);
        j.set("params", paramsSpec);
        j.set("out", out);
        printJson(j);
        return kOk;
    }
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
              << r.stopReason << ", " << fixed(r.seconds, 2) << " s\n"
              << "  written         " << out << "\n";
    return kOk;
}

int temperatures(const Args& args) {
    const std::string cmd = "smasense-cli calibrate temperatures";
    ArgParser ap(cmd,
                 "Transformation temperatures from DSC (thesis 6.2) and, if known, the stress slopes CA, CM:\n"
                 "whether the forward and reverse zones overlap (at zero stress, or above some stress when the\n"
                 "slopes differ) and which zone algorithm applies (2.7.1-2.7.2 separated, 6.2.1 overlapped).");
    ap.option("As", "C", "austenite start, °C");
    ap.option("Af", "C", "austenite finish, °C");
    ap.option("Ms", "C", "martensite start, °C");
    ap.option("Mf", "C", "martensite finish, °C");
    ap.option("CA", "MPa/C", "slope of the reverse lines (default: the set's)");
    ap.option("CM", "MPa/C", "slope of the forward lines (default: the set's)");
    ap.option("sd", "C", "sd of the values' common error, the selfsense prior of the temperature shift (default: the set's)");
    ap.option("params", "file|builtin", "parameter set the values go into", "thesis-table-3.1");
    ap.option("from", "TEXT", "where the values come from, recorded with the fit", "DSC (entered)");
    addOutOptions(ap);
    ap.flag("json", "print the result as one JSON object");
    if (!ap.parse(args)) return kOk;
    cal::TransformationTemperatures t;
    t.As_C = ap.number("As");
    t.Af_C = ap.number("Af");
    t.Ms_C = ap.number("Ms");
    t.Mf_C = ap.number("Mf");
    if (ap.has("CA")) t.CA_MPa_per_C = ap.number("CA");
    if (ap.has("CM")) t.CM_MPa_per_C = ap.number("CM");
    if (ap.has("sd")) t.sd_C = ap.number("sd");
    const MaterialParams p = loadSet(ap.get("params"));
    cal::TemperatureCheck c;
    try {
        c = cal::checkTransformationTemperatures(p, t);
    } catch (const std::invalid_argument& e) {
        throw UsageError(cmd + ": " + e.what());
    }
    if (ap.has("out")) writeOut(ap, cal::applyTransformationTemperatures(p, t, ap.get("from")), ap.get("params"));
    if (ap.isSet("json")) {
        json::Value j = cal::toJson(c);
        if (ap.has("out")) j.set("out", ap.get("out"));
        printJson(j);
        return kOk;
    }
    const SmaMaterial& m = c.material;
    std::cout << "Transformation temperatures\n"
              << "  As " << fixed(m.As, 2) << "  Af " << fixed(m.Af, 2) << "  Ms " << fixed(m.Ms, 2) << "  Mf "
              << fixed(m.Mf, 2) << " °C;  CA " << fixed(m.CA, 2) << "  CM " << fixed(m.CM, 2) << " MPa/°C\n"
              << "  overlap at 0 MPa  " << (c.overlapsAtZeroStress ? "yes" : "no") << "\n"
              << "  overlap range     ";
    if (c.overlapRange_MPa)
        std::cout << fixed(c.overlapRange_MPa->first, 1) << " .. " << fixed(c.overlapRange_MPa->second, 1)
                  << " MPa (checked up to 1000)\n";
    else
        std::cout << "none up to 1000 MPa\n";
    std::cout << "  zone algorithm    " << cal::zoneAlgorithmName(c.algorithm)
              << (c.algorithm == ZoneAlgorithm::Overlapped ? " (6.2.1: direction-aware)" : " (2.7.1-2.7.2)") << "\n";
    for (const auto& n : c.notes) std::cout << "  note              " << n << "\n";
    if (ap.has("out")) std::cout << "  written           " << ap.get("out") << "\n";
    return kOk;
}

// Every "--in X" / "--in=X" of args (the option repeats), removed from args.
std::vector<std::string> takeRepeated(Args& args, const std::string& name) {
    std::vector<std::string> values;
    Args rest;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (args[i] == "--" + name) {
            if (i + 1 >= args.size()) throw UsageError("--" + name + " needs a value");
            values.push_back(args[++i]);
        } else if (args[i].rfind("--" + name + "=", 0) == 0) {
            values.push_back(args[i].substr(name.size() + 3));
        } else {
            rest.push_back(args[i]);
        }
    }
    args = rest;
    return values;
}

std::vector<std::string> splitKeys(const std::string& s) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : s + ",") {
        if (c == ',') {
            if (!cur.empty()) out.push_back(cur);
            cur.clear();
        } else if (c != ' ') {
            cur += c;
        }
    }
    return out;
}

void printWireFit(const cal::WireFitResult& r, const std::string& out) {
    const cal::WireModelFit& f = r.chosen;
    std::cout << "Wire calibration on " << r.sources.size() << " recording(s) (" << r.samplesR << " R samples, "
              << r.samplesDelta << " laser samples, " << toString(r.system) << ")\n"
              << "  parameter            start         fitted        95 % interval              identified\n";
    for (const auto& w : f.params) {
        std::string key = w.key;
        key.resize(19, ' ');
        std::cout << "  " << key << "  " << pad(sci(w.start), 11) << "  " << pad(sci(w.fitted), 11) << "   ["
                  << pad(sci(w.lo95), 10) << ", " << pad(sci(w.hi95), 10) << "]   "
                  << (w.fixed ? "fixed" : w.identified ? "yes" : "no (prior)") << "\n";
    }
    std::cout << "  resistivity model    ";
    for (const auto& c : r.candidates)
        std::cout << (c.model == ResistivityModel::Mixture ? "mixture" : "modified") << " ln Z "
                  << fixed(c.logEvidence, 1) << "   ";
    std::cout << "-> " << (f.model == ResistivityModel::Mixture ? "mixture (3.43)" : "modified (6.35-6.36)")
              << (r.modelDecided ? "" : ", undecided (margin < 3): the set's model kept") << "\n"
              << "  noise                R " << sci(f.sR_ohm) << " ohm, laser " << sci(f.sDelta_mm) << " mm\n"
              << "  R rmse               " << num(f.rmseR_before_ohm, 4) << " -> " << num(f.rmseR_after_ohm, 4)
              << " ohm\n"
              << "  displacement rmse    " << num(f.rmseDelta_before_mm, 4) << " -> " << num(f.rmseDelta_after_mm, 4)
              << " mm (max " << num(f.maxDelta_after_mm, 4) << ")\n";
    if (!r.notIdentified.empty()) {
        std::cout << "  not identified       ";
        for (std::size_t i = 0; i < r.notIdentified.size(); ++i) std::cout << (i ? ", " : "") << r.notIdentified[i];
        std::cout << "\n                       (kept near the set's value; their spread is in the written set's "
                     "\"uncertainty\")\n";
    }
    std::cout << "  search               " << f.iterations << " iterations, " << f.runs << " model runs, "
              << fixed(r.seconds, 1) << " s\n"
              << "  written              " << out << "\n";
}

// Each --in file as fit input (warnings to stderr); first: the first recording, for its system.
std::vector<cal::WireFitInput> readWireInputs(const std::vector<std::string>& files, std::optional<Recording>& first) {
    std::vector<cal::WireFitInput> inputs;
    for (const auto& file : files) {
        Recording rec = readRecording(file);
        for (const auto& w : rec.warnings) std::cerr << "warning: " << w << "\n";
        inputs.push_back(cal::wireFitInputFromRecording(rec));
        if (!first) {
            rec.data.clear();  // only the metadata is kept
            first = std::move(rec);
        }
    }
    return inputs;
}

// --fix: every key must be a parameter the fit knows (UsageError listing them otherwise).
std::vector<std::string> fixedKeys(const std::string& list, const std::string& cmd) {
    const std::vector<std::string> fixed = splitKeys(list);
    const auto& keys = cal::wireParamKeys();
    for (const auto& k : fixed) {
        if (std::find(keys.begin(), keys.end(), k) != keys.end()) continue;
        std::string known;
        for (const auto& x : keys) known += (known.empty() ? "" : ", ") + x;
        throw UsageError(cmd + ": --fix: unknown parameter '" + k.substr(0, 40) + "' (one of: " + known + ")");
    }
    return fixed;
}

int wire(const Args& argsIn) {
    const std::string cmd = "smasense-cli calibrate wire";
    Args args = argsIn;
    const std::vector<std::string> ins = takeRepeated(args, "in");
    ArgParser ap(cmd,
                 "Fits, from recordings with the laser (R_meas_ohm and delta_meas_mm), jointly and by likelihood\n"
                 "over both: the resistivities rhoA, rhoM and the series resistance, the resistance model (mixture\n"
                 "3.43 or modified 6.35-6.36, by evidence), the pre-stress sigma0, the heat balance (h and Cv\n"
                 "scales), a common shift of As, Af, Ms, Mf, the bias stiffness, the latent heat and eps_l. Each\n"
                 "value gets a 95 % interval; what the records cannot tell is named and kept at the set's value.\n"
                 "Needs a full and a partial cycle of the same wire (e.g. thesis-full and thesis-partial).\n"
                 "Writes a NEW parameter file whose \"uncertainty\" is what is still unknown (docs/calibration.md).");
    ap.option("in", "rec.csv", "a recording with t_s, V_sma_V, R_meas_ohm and delta_meas_mm (repeat for more)");
    ap.option("params", "file|builtin", "the parameter set to start from (the prior's centre)");
    ap.option("system", "spring|beam", "bias system (default: the first recording's, else spring)");
    ap.option("fix", "KEYS", "comma-separated parameters to hold at the set's value (keys as printed)", "");
    ap.option("model", "choose|mixture|modified", "resistance model: chosen by evidence, or given", "choose");
    ap.option("starts", "N", "further starts one prior sd away, to find a second equally good fit (0-16)", "4");
    ap.option("substep", "S", "plant sub-step, s", "0.001");
    ap.option("workers", "N", "threads", "2");
    addOutOptions(ap);
    ap.flag("json", "print the result as one JSON object");
    if (!ap.parse(args)) return kOk;
    if (ins.empty()) throw UsageError(cmd + ": --in is required (a recording with the laser)");
    const std::string paramsSpec = ap.get("params");
    const std::string out = ap.get("out");
    cal::checkCalibratedOutput(out, paramsSpec, ap.isSet("force"));
    cal::WireFitOptions o;
    o.fixed = fixedKeys(ap.get("fix"), cmd);
    o.extraStarts = static_cast<int>(ap.integer("starts"));
    if (o.extraStarts < 0 || o.extraStarts > 16) throw UsageError(cmd + ": --starts must be in [0, 16]");
    for (const auto& k : o.fixed) {
        const auto& keys = cal::wireParamKeys();
        if (std::find(keys.begin(), keys.end(), k) == keys.end()) {
            std::string list;
            for (const auto& x : keys) list += (list.empty() ? "" : ", ") + x;
            throw UsageError(cmd + ": --fix: unknown parameter '" + k.substr(0, 40) + "' (one of: " + list + ")");
        }
    }
    o.substep_s = ap.number("substep");
    if (!(o.substep_s > 0) || o.substep_s > 0.1) throw UsageError(cmd + ": --substep must be in (0, 0.1] s");
    o.workers = static_cast<int>(ap.integer("workers"));
    if (o.workers < 1 || o.workers > 64) throw UsageError(cmd + ": --workers must be in [1, 64]");
    MaterialParams p = loadSet(paramsSpec);
    const std::string model = ap.get("model");
    if (model == "mixture" || model == "modified") {
        p.resistivity = model == "mixture" ? ResistivityModel::Mixture : ResistivityModel::Modified;
        o.chooseModel = false;
    } else if (model != "choose") {
        throw UsageError(cmd + ": --model must be choose, mixture or modified");
    }
    std::optional<Recording> first;
    const std::vector<cal::WireFitInput> inputs = readWireInputs(ins, first);
    o.system = systemOf(ap, &*first, cmd);
    ProgressBar bar("wire fit");
    cal::CalibrationControl control;
    control.onProgress = [&](const cal::CalibrationProgress& pr) {
        bar.update(pr.fraction, "pass " + std::to_string(pr.stage) + "/" + std::to_string(pr.stages) + "  it " +
                                    std::to_string(pr.step) + "  cost " + sci(pr.objective));
    };
    const cal::WireFitResult r = cal::fitWire(inputs, p, o, control);
    bar.finish();
    writeOut(ap, cal::applyWireFit(p, r, ins), paramsSpec);
    if (ap.isSet("json")) {
        json::Value j = cal::toJson(r);
        json::Array jin;
        for (const auto& f : ins) jin.emplace_back(f);
        j.set("in", jin);
        j.set("params", paramsSpec);
        j.set("out", out);
        printJson(j);
        return kOk;
    }
    printWireFit(r, out);
    return kOk;
}

} // namespace

int calibrateCommand(const Args& args) {
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
        (args.empty() ? std::cerr : std::cout) << kCalibrateUsage;
        return args.empty() ? kUsageError : kOk;
    }
    const std::string what = args[0];
    const Args rest(args.begin() + 1, args.end());
    if (what == "stiffness") return stiffness(rest);
    if (what == "beam-modulus") return beamModulus(rest);
    if (what == "noise") return noise(rest);
    if (what == "q-sweep") return qSweep(rest);
    if (what == "heat") return heat(rest);
    if (what == "temperatures") return temperatures(rest);
    if (what == "wire") return wire(rest);
    if (what == "ann") return calibrateAnnCommand(rest);
    throw UsageError("smasense-cli calibrate: unknown workflow '" + what + "'\n" + kCalibrateUsage);
}

} // namespace sma::cli
