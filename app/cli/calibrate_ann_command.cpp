// smasense-cli calibrate ann: trains the network of thesis 6.3 (ANN-I on a base filter's
// estimates, ANN-II on the measurements) on recordings with the laser, and writes it as JSON
// for `estimate --filter ann:net.json` (docs/calibration.md, "ANN").
#include <sys/stat.h>

#include <iostream>
#include <optional>

#include "calibration/ann_training.h"
#include "cli/arg_parser.h"
#include "cli/cli_output.h"
#include "cli/commands.h"
#include "io/recording_params.h"
#include "io/recording_inputs.h"
#include "io/recording_reader.h"

namespace sma::cli {
namespace {

const std::string kCmd = "smasense-cli calibrate ann";

void declare(ArgParser& ap) {
    ap.option("kind", "ekf|direct", "ekf: ANN-I on (T_est, dT_est/dt, delta_est) of --filter; direct: ANN-II on "
                                    "(V, dV/dt, R_meas)", "ekf");
    ap.option("filter", "name", "ANN-I's base filter (ekf-explicit as the thesis, selfsense, ...)", "ekf-explicit");
    ap.repeatable("in", "rec.csv|dir",
                  "a recording with t_s, V_sma_V, R_meas_ohm and delta_meas_mm (repeat for more; a folder: every "
                  "recording in it)",
                  true);
    ap.option("out", "net.json", "the trained network to write (a NEW file unless --force)");
    ap.option("params", "file|builtin", "the base filter's parameter set (default: the first recording's)");
    ap.option("system", "spring|beam", "bias system (default: the first recording's)");
    ap.option("q", "Q", "process noise of the thesis filters, Q = q I", "1e-6");
    ap.option("r", "R", "measurement variance in ohm^2 (default: the recording's noise_R_ohm squared)");
    ap.option("seed", "N", "seed of the data division and the initial weights", "1");
    ap.option("tau", "S", "time constant of the causal rate inputs dT/dt, dV/dt, s", "0.2");
    ap.option("max-epochs", "N", "Levenberg-Marquardt epochs at most", "1000");
    ap.flag("force", "allow --out to replace an existing file");
    ap.flag("json", "print the result (with the validation curve) as one JSON object");
}

// The options into training options; first: the first recording (its set, system and noise).
cal::AnnTrainingOptions readOptions(const ArgParser& ap, const Recording& first) {
    cal::AnnTrainingOptions o;
    try {
        o.kind = est::parseAnnKind(ap.get("kind"));
        o.system = ap.maybe("system") ? parseSystemKind(*ap.maybe("system")) : systemOfRecording(first);
    } catch (const std::invalid_argument& e) {
        throw UsageError(kCmd + ": " + e.what());
    }
    o.baseFilter = ap.get("filter");
    const auto names = est::estimatorNames();
    if (o.kind == est::AnnKind::Ekf && std::find(names.begin(), names.end(), o.baseFilter) == names.end())
        throw UsageError(kCmd + ": --filter: unknown filter '" + o.baseFilter.substr(0, 40) + "'");
    std::string label;
    o.params = ap.maybe("params") ? loadParams(*ap.maybe("params")) : paramsOfRecording(first, &label);
    o.params.validateOrThrow(ap.maybe("params") ? *ap.maybe("params") : label);
    o.settings.q = ap.number("q");
    o.settings.r = ap.has("r") ? ap.number("r") : measurementVarianceOfRecording(first, o.settings.r);
    if (!(o.settings.q >= 0) || !(o.settings.r > 0)) throw UsageError(kCmd + ": --q must be >= 0, --r > 0");
    o.seed = ap.integer("seed");
    o.derivativeTau_s = ap.number("tau");
    if (!(o.derivativeTau_s > 0) || o.derivativeTau_s > 100) throw UsageError(kCmd + ": --tau must be in (0, 100] s");
    o.maxEpochs = static_cast<int>(ap.integer("max-epochs"));
    if (o.maxEpochs < 1 || o.maxEpochs > 100000) throw UsageError(kCmd + ": --max-epochs must be in [1, 100000]");
    return o;
}

void printResult(const cal::AnnTrainingResult& r, const std::string& out) {
    const auto& n = r.net;
    std::cout << "ANN calibration (thesis 6.3): " << (n.kind == est::AnnKind::Ekf ? "ANN-I on " + n.baseFilter : "ANN-II")
              << ", 3-" << est::AnnNetwork::kHidden << "-1 tanh, Levenberg-Marquardt\n"
              << "  inputs            ";
    const auto names = n.inputNames();
    for (std::size_t i = 0; i < names.size(); ++i) std::cout << (i ? ", " : "") << names[i];
    std::cout << "\n  samples           " << r.samplesTrain << " train, " << r.samplesValidation << " validation, "
              << r.samplesTest << " test\n"
              << "  epochs            " << (r.history.empty() ? 0 : r.history.back().epoch) << " (best " << r.bestEpoch
              << ", stopped: " << r.stopReason << ")\n"
              << "  rmse              train " << fixed(r.trainRmse_mm, 4) << " mm, validation "
              << fixed(r.validationRmse_mm, 4) << " mm, test " << fixed(r.testRmse_mm, 4) << " mm\n"
              << "  time              " << fixed(r.seconds, 2) << " s\n"
              << "  written           " << out << "\n";
}

} // namespace

int calibrateAnnCommand(const Args& args) {
    ArgParser ap(kCmd, "Trains the EKF-assisted network of thesis 6.3 (ANN-I: the base filter's T, dT/dt and\n"
                       "displacement -> the laser's displacement) or the direct one (ANN-II: V, dV/dt, R -> the\n"
                       "displacement): 3 inputs, 10 tanh neurons, 1 output, Levenberg-Marquardt with 15 % of the\n"
                       "samples held out for early stopping. Apply it with estimate --filter ann:net.json.");
    declare(ap);
    if (!ap.parse(args)) return kOk;
    // Files and folders, as every batch command takes them (a value that gives no recording is an
    // error naming it: the net would be trained on other data than asked).
    const RecordingInputs given = expandRecordingInputs(ap.all("in"));
    if (!given.problems.empty())
        throw std::runtime_error(given.problems.front().path + ": " + given.problems.front().message);
    for (const auto& n : given.notes) std::cerr << "note: " << n << "\n";
    const std::vector<std::string>& ins = given.files;
    const std::string out = ap.get("out");
    struct stat st{};
    if (!ap.isSet("force") && ::stat(out.c_str(), &st) == 0)
        throw UsageError(kCmd + ": --out " + out + " exists (use --force to replace it)");
    std::vector<cal::AnnTrainingInput> inputs;
    std::optional<Recording> first;
    for (const auto& file : ins) {
        Recording rec = readRecording(file);
        for (const auto& w : rec.warnings) std::cerr << "warning: " << w << "\n";
        inputs.push_back(cal::annTrainingInput(rec));
        inputs.back().source = file;
        if (!first) {
            rec.data.clear();
            first = std::move(rec);
        }
    }
    const cal::AnnTrainingOptions o = readOptions(ap, *first);
    const cal::AnnTrainingResult r = cal::trainAnn(inputs, o);
    r.net.save(out);
    if (ap.isSet("json")) {
        json::Value j = cal::toJson(r);
        j.set("out", out);
        printJson(j);
    } else {
        printResult(r, out);
    }
    return kOk;
}

} // namespace sma::cli
