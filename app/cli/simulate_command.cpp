// smasense-cli simulate: the plant model driven by a waveform, written as a recording.
#include <iostream>
#include <memory>
#include <optional>

#include "cli/arg_parser.h"
#include "cli/cli_output.h"
#include "cli/commands.h"
#include "io/recording_writer.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"
#include "app_version.h"

namespace sma::cli {

namespace {

// The recording's metadata: what was simulated, with which noise and seed, and the set itself.
RecordingMetadata simulationMetadata(const std::string& paramsSpec, const std::string& waveSpec, SystemKind system,
                                     const MaterialParams& params, const SimulatedExperimentOptions& opt) {
    RecordingInfo info;
    info.appVersion = SMA_APP_VERSION;
    info.params = paramsSpec;
    info.system = toString(system);
    info.waveform = waveSpec;
    info.filter = "none";
    info.device = "simulator (plant model, seed " + std::to_string(opt.seed) + ")";
    RecordingMetadata meta = makeRecordingMetadata(info);
    meta.emplace_back("noise_R_ohm", formatMetadataNumber(opt.noiseR_ohm));  // as `run` writes it
    meta.emplace_back("noise_laser_mm", formatMetadataNumber(opt.noiseLaser_mm));
    meta.emplace_back("seed", std::to_string(opt.seed));
    meta.emplace_back("params_json", json::dump(params.toJson(), -1));
    return meta;
}

void printSimulationJson(const MaterialParams& params, SystemKind system, const Waveform& wave,
                         const SimulationSummary& s, const std::optional<std::string>& out) {
    json::Value j;
    j.set("params", params.name);
    j.set("system", toString(system));
    j.set("waveform", wave.name());
    j.set("duration_s", s.duration_s);
    j.set("samples", static_cast<double>(s.samples));
    j.set("sigma_max_MPa", s.sigma_max_MPa);
    j.set("sigma_min_MPa", s.sigma_min_MPa);
    j.set("sigma_final_MPa", s.sigma_final_MPa);
    j.set("T_max_C", s.T_max_C);
    j.set("T_final_C", s.T_final_C);
    j.set("delta_min_mm", s.delta_min_mm);
    j.set("delta_max_mm", s.delta_max_mm);
    j.set("R_min_ohm", s.R_min_ohm);
    j.set("R_max_ohm", s.R_max_ohm);
    j.set("C_drift_MPa", s.C_drift_MPa);
    j.set("us_per_sample", 1e6 * s.seconds / std::max<long long>(1, s.samples));
    if (out) j.set("out", *out);
    printJson(j);
}

void printSimulationTable(const MaterialParams& params, SystemKind system, const Waveform& wave,
                          const SimulationSummary& s, const SimulatedExperimentOptions& opt,
                          const std::optional<std::string>& out) {
    std::cout << "SMA SelfSense simulation: " << params.name << ", " << toString(system) << ", waveform "
              << wave.name() << "\n"
              << "  duration        " << fixed(s.duration_s, 2) << " s, " << s.samples << " samples at "
              << fixed(1.0 / opt.dt_s, 1) << " Hz\n"
              << "  sigma_max       " << fixed(s.sigma_max_MPa, 2) << " MPa\n"
              << "  T_max           " << fixed(s.T_max_C, 2) << " °C\n"
              << "  sigma_final     " << fixed(s.sigma_final_MPa, 2) << " MPa (T_final " << fixed(s.T_final_C, 2)
              << " °C)\n"
              << "  displacement    " << fixed(s.delta_min_mm, 3) << " .. " << fixed(s.delta_max_mm, 3) << " mm\n"
              << "  resistance      " << fixed(s.R_min_ohm, 3) << " .. " << fixed(s.R_max_ohm, 3) << " ohm\n"
              << "  invariant C     drift " << fixed(s.C_drift_MPa, 5) << " MPa\n"
              << "  cost            " << fixed(1e6 * s.seconds / std::max<long long>(1, s.samples), 2)
              << " us per sample\n";
    if (out) std::cout << "  recording       " << *out << "\n";
}

} // namespace


int simulateCommand(const Args& args) {
    ArgParser ap("smasense-cli simulate",
                 "Integrates the SMA wire model (thesis chapters 2-3) for a voltage waveform and writes a\n"
                 "recording: measured channels with noise plus the true state (see README, file formats).");
    ap.option("params", "file|builtin", "parameter set: a builtin name or a JSON file", "thesis-table-3.1");
    ap.option("system", "spring|beam", "bias system", "spring");
    ap.option("waveform", "file|builtin", "voltage waveform: builtin name, JSON or CSV file", "thesis-full");
    ap.option("dt", "S", "sampling interval in seconds", "0.01");
    ap.option("substep", "S", "plant integration sub-step in seconds", "0.001");
    ap.option("noise-ohm", "S", "standard deviation of the measured resistance, ohm", "0.05");
    ap.option("noise-laser-mm", "S", "standard deviation of the laser displacement, mm", "0.003");
    ap.option("noise-v", "S", "standard deviation of the measured voltages, V", "0");
    ap.option("seed", "N", "seed of the noise generator", "1");
    ap.option("out", "run.csv", "recording to write (omit to only print the summary)");
    ap.flag("json", "print the summary as one JSON object");
    if (!ap.parse(args)) return kOk;

    SimulatedExperimentOptions opt;
    opt.dt_s = ap.number("dt");
    opt.substep_s = ap.number("substep");
    opt.noiseR_ohm = ap.number("noise-ohm");
    opt.noiseLaser_mm = ap.number("noise-laser-mm");
    opt.noiseV_V = ap.number("noise-v");
    opt.seed = static_cast<std::uint64_t>(ap.integer("seed"));
    if (!(opt.dt_s > 0) || opt.dt_s > 10) throw UsageError("smasense-cli simulate: --dt must be in (0, 10] s");
    if (!(opt.substep_s > 0)) throw UsageError("smasense-cli simulate: --substep must be > 0");
    if (opt.noiseR_ohm < 0 || opt.noiseLaser_mm < 0 || opt.noiseV_V < 0)
        throw UsageError("smasense-cli simulate: noise levels must be >= 0");
    const SystemKind system = systemOption(ap, "smasense-cli simulate");

    MaterialParams params;
    Waveform wave;
    try {
        params = loadParams(ap.get("params"));
        params.validateOrThrow(ap.get("params"));
        wave = loadWaveform(ap.get("waveform"));
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return kInputError;
    }
    SmaModel model(params, system);

    std::unique_ptr<RecordingWriter> writer;
    const auto out = ap.maybe("out");
    if (out) {
        try {
            writer = std::make_unique<RecordingWriter>();
            writer->open(*out, simulationMetadata(ap.get("params"), ap.get("waveform"), system, params, opt),
                         experimentColumns());
        } catch (const std::exception& e) {
            std::cerr << "error: " << e.what() << "\n";
            return kInputError;
        }
    }
    double row[13];
    SimulationSummary s = runSimulatedExperiment(model, wave, opt, [&](const ExperimentRow& r) {
        if (!writer) return;
        rowValues(r, row);
        writer->appendRow(row, 13);
    });
    if (writer) writer->close();

    if (ap.isSet("json")) printSimulationJson(params, system, wave, s, out);
    else printSimulationTable(params, system, wave, s, opt, out);
    return kOk;
}

} // namespace sma::cli
