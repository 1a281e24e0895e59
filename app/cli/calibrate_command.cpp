// smasense-cli calibrate <what>: the calibration workflows of thesis 4.3.2, 4.3.3, 4.4.2-4.4.4 and
// 6.2 (core/calibration) on files - a human summary, or one JSON object with --json. A workflow
// that changes the parameter set writes a NEW file (--out) with the fit recorded under
// "calibration"; the input set is never overwritten.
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
#include "cli/calibrate_common.h"
#include "cli/commands.h"
#include "cli/progress_bar.h"
#include "io/recording_inputs.h"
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
    "  control        the displacement controller's gains on the simulated rig (docs/control.md)\n"
    "  ann            train the neural network of thesis 6.3 (ANN-I on a filter's estimates, ANN-II on\n"
    "                 the measurements) on recordings with the laser; apply with --filter ann:net.json\n"
    "\n"
    "Run 'smasense-cli calibrate <what> --help' for the options of a workflow.\n";

// ---------------------------------------------------------------------------------------------

int stiffness(const Args& args) {
    const std::string cmd = "smasense-cli calibrate stiffness";
    ArgParser ap(cmd,
                 "Spring stiffness from force-displacement pairs (thesis 4.3.2; the thesis found 0.24 N/mm).\n"
                 "The CSV has a header and the columns mass_g,delta_mm (F = m g, g = 9.80665 m/s^2) or\n"
                 "force_N,delta_mm. Least squares of delta on F (the load is the known quantity), Ks = 1/slope,\n"
                 "with the 95 % Student-t interval and the residuals.");
    ap.repeatable("in", "pairs.csv", "the pairs (one file)", true);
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
    ap.repeatable("in", "tensile.csv", "the stress-strain record (one file)", true);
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

int temperatures(const Args& args) {
    const std::string cmd = "smasense-cli calibrate temperatures";
    ArgParser ap(cmd,
                 "Transformation temperatures from DSC (thesis 6.2) and, if known, the stress slopes CA, CM:\n"
                 "whether the forward and reverse zones overlap (at zero stress, or above some stress when the\n"
                 "slopes differ) and which zone algorithm applies (2.7.1-2.7.2 separated, 6.2.1 overlapped).");
    ap.required("As", "C", "austenite start, °C");
    ap.required("Af", "C", "austenite finish, °C");
    ap.required("Ms", "C", "martensite start, °C");
    ap.required("Mf", "C", "martensite finish, °C");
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

// The --in values (files, or folders of recordings) as the fit's files: all of them, since a
// joint fit without one is another fit (a value that gives none is an error naming it).
std::vector<std::string> wireInputs(const ArgParser& ap) {
    const RecordingInputs inputs = expandRecordingInputs(ap.all("in"));
    if (!inputs.problems.empty())
        throw std::runtime_error(inputs.problems.front().path + ": " + inputs.problems.front().message);
    for (const auto& n : inputs.notes) std::cerr << "note: " << n << "\n";
    return inputs.files;
}

int wire(const Args& args) {
    const std::string cmd = "smasense-cli calibrate wire";
    ArgParser ap(cmd,
                 "Fits, from recordings with the laser (R_meas_ohm and delta_meas_mm), jointly and by likelihood\n"
                 "over both: the resistivities rhoA, rhoM and the series resistance, the resistance model (mixture\n"
                 "3.43 or modified 6.35-6.36, by evidence), the pre-stress sigma0, the heat balance (h and Cv\n"
                 "scales), a common shift of As, Af, Ms, Mf, the bias stiffness, the latent heat and eps_l. Each\n"
                 "value gets a 95 % interval; what the records cannot tell is named and kept at the set's value.\n"
                 "Needs a full and a partial cycle of the same wire (e.g. thesis-full and thesis-partial).\n"
                 "Writes a NEW parameter file whose \"uncertainty\" is what is still unknown (docs/calibration.md).");
    ap.repeatable("in", "rec.csv|dir", "a recording with t_s, V_sma_V, R_meas_ohm and delta_meas_mm (repeat for more; a "
                                       "folder: every recording in it)",
                  true);
    ap.required("params", "file|builtin", "the parameter set to start from (the prior's centre)");
    ap.option("system", "spring|beam", "bias system (default: the first recording's, else spring)");
    ap.option("fix", "KEYS", "comma-separated parameters to hold at the set's value (keys as printed)", "");
    ap.option("model", "choose|mixture|modified", "resistance model: chosen by evidence, or given", "choose");
    ap.option("starts", "N", "further starts one prior sd away, to find a second equally good fit (0-16)", "4");
    ap.option("substep", "S", "plant sub-step, s", "0.001");
    ap.option("workers", "N", "threads", "2");
    addOutOptions(ap, true);
    ap.flag("json", "print the result as one JSON object");
    if (!ap.parse(args)) return kOk;
    const std::vector<std::string> ins = wireInputs(ap);
    const std::string paramsSpec = ap.get("params");
    const std::string out = ap.get("out");
    checkOut(out, paramsSpec, ap.isSet("force"));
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
    if (what == "noise") return calibrateNoiseCommand(rest);
    if (what == "q-sweep") return calibrateQSweepCommand(rest);
    if (what == "heat") return calibrateHeatCommand(rest);
    if (what == "temperatures") return temperatures(rest);
    if (what == "wire") return wire(rest);
    if (what == "control") return calibrateControl(rest);
    if (what == "ann") return calibrateAnnCommand(rest);
    throw UsageError("smasense-cli calibrate: unknown workflow '" + what + "'\n" + kCalibrateUsage);
}

} // namespace sma::cli
