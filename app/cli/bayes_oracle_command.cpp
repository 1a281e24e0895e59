// smasense-cli bayes-oracle: the exact Bayes estimate of the displacement on one simulated
// recording (core/analysis/bayes_oracle.h): what an estimator that is honest about the filter
// set's stated priors, and knows R_s and the stiffness exactly (or, --unknowns 5, learns them
// too), reaches on that noise record.
// The yardstick for a single run (docs/selfsense-estimator.md, "Limits").
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include "analysis/bayes_oracle.h"
#include "analysis/evaluation_targets.h"
#include "estimators/offline_run.h"
#include "io/recording_reader.h"
#include "model/wire_deviation.h"
#include "cli/arg_parser.h"
#include "cli/cli_output.h"
#include "cli/commands.h"
#include "cli/progress_bar.h"
#include "model/material_params.h"
#include "waveform/waveform_loader.h"

namespace sma::cli {

namespace {

// What both reports print: the plant, the filter's set, the record and the oracle's result.
struct OracleReport {
    MaterialParams plant, nominal;
    SystemKind system = SystemKind::Spring;
    Waveform wave;
    long long seed = 0;
    analysis::RecordSettings rec;
    analysis::OracleResult r;
    std::string source;  // the waveform's name, or the recording judged (--in)
    std::string in;      // --in, when given
};

// --out: the estimate per sample; false (the message printed) when the file cannot be written.
bool writeOracleCsv(const std::string& path, const analysis::OracleResult& r) {
    std::ofstream f(path);
    const bool smoothed = !r.smoothedDelta_mm.empty();
    f << "t_s,delta_oracle_mm,delta_true_mm,ess,delta_oracle_sd_mm" << (smoothed ? ",delta_smoothed_mm,delta_smoothed_sd_mm" : "")
      << "\n";
    for (std::size_t k = 0; k < r.t_s.size(); ++k) {
        f << fixed(r.t_s[k], 3) << ',' << fixed(r.delta_mm[k], 6) << ',' << fixed(r.deltaTrue_mm[k], 6) << ','
          << fixed(r.ess[k], 1) << ',' << fixed(r.deltaSd_mm[k], 6);
        if (smoothed) f << ',' << fixed(r.smoothedDelta_mm[k], 6) << ',' << fixed(r.smoothedDeltaSd_mm[k], 6);
        f << '\n';
    }
    if (f.flush()) return true;
    std::cerr << "error: " << path << ": cannot write\n";
    return false;
}

// The oracle's trust rule (kOracleMinTrustedEss): below it the estimate is a few samples' average.
std::optional<std::string> essWarning(const analysis::OracleResult& r) {
    if (!(r.minEss < analysis::kOracleMinTrustedEss)) return std::nullopt;
    return "the least effective sample size is " + fixed(r.minEss, 1) + " (at t = " + fixed(r.minEssAt_s, 2) +
           " s), below " + fixed(analysis::kOracleMinTrustedEss, 0) +
           ": the estimate there rests on a few samples; do not trust it (more --samples, --final-samples or "
           "--stages)";
}

void printOracleJson(const OracleReport& o) {
    const auto& [plant, nominal, system, wave, seed, rec, r, source, in] = o;
    const auto& names = analysis::thetaNames();
    json::Value j;
    j.set("params", plant.name);
    j.set("nominal", nominal.name);
    j.set("system", toString(system));
    if (in.empty()) j.set("waveform", wave.name());
    else j.set("in", in);
    j.set("seed", static_cast<double>(seed));
    j.set("noise_ohm", rec.noiseR_ohm);
    j.set("samples", static_cast<double>(r.t_s.size()));
    j.set("plant_runs", static_cast<double>(r.runs));
    j.set("rmse_true_mm", r.rmse_mm);
    j.set("max_err_true_mm", r.maxErr_mm);
    j.set("cover1sigma_true", r.cover1sigma);
    j.set("cover2sigma_true", r.cover2sigma);
    // The RMSE of the even and the odd final samples: their spread is the Monte Carlo error.
    const auto halves = [](const double (&h)[2]) {
        json::Array a;
        a.push_back(json::Value(h[0]));
        a.push_back(json::Value(h[1]));
        return json::Value(a);
    };
    j.set("rmse_true_mm_halves", halves(r.rmseHalves_mm));
    j.set("min_ess", r.minEss);
    j.set("min_ess_t_s", r.minEssAt_s);
    if (!r.smoothedDelta_mm.empty()) {
        j.set("smoothed_rmse_true_mm", r.smoothedRmse_mm);
        j.set("smoothed_max_err_true_mm", r.smoothedMaxErr_mm);
        j.set("smoothed_rmse_true_mm_halves", halves(r.smoothedRmseHalves_mm));
        j.set("smoothed_ess", r.smoothedEss);
        j.set("smoothed_cover1sigma_true", r.smoothedCover1sigma);
        j.set("smoothed_cover2sigma_true", r.smoothedCover2sigma);
    }
    // What was learned (the rest of theta is the truth's, posterior sd 0).
    json::Array learned;
    for (int k : {analysis::kLnH, analysis::kLnCv, analysis::kDTtr, analysis::kRs, analysis::kLnKs})
        if (r.unknowns == 5 || (k != analysis::kRs && k != analysis::kLnKs)) learned.emplace_back(names[k]);
    j.set("unknowns", static_cast<double>(r.unknowns));
    j.set("prior", r.prior == analysis::OracleSettings::Prior::Selfsense ? "selfsense" : "set");
    if (!r.termProbabilityEnd.empty()) {
        // selfsense's hypotheses' posterior probabilities after the whole record.
        static const char* kTerms[] = {"A-", "A0", "A+", "N", "S-", "S+"};
        json::Value p;
        for (std::size_t k = 0; k < r.termProbabilityEnd.size() && k < 6; ++k) p.set(kTerms[k], r.termProbabilityEnd[k]);
        j.set("term_probability_end", p);
    }
    j.set("learned", learned);
    j.set("series_heating_ohm", r.seriesRun_ohm);
    json::Value truth, mean, sd;
    for (int k = 0; k < analysis::kThetaSize; ++k) {
        truth.set(names[k], r.truth(k));
        mean.set(names[k], r.posteriorMean(k));
        sd.set(names[k], r.posteriorSd(k));
    }
    j.set("theta_true", truth);
    j.set("posterior_mean", mean);
    j.set("posterior_sd", sd);
    json::Array warnings;
    if (const auto w = essWarning(r)) warnings.emplace_back(*w);
    j.set("warnings", warnings);
    printJson(j);
}

void printOracleTable(const OracleReport& o) {
    const auto& [plant, nominal, system, wave, seed, rec, r, source, in] = o;
    const auto& names = analysis::thetaNames();
    std::cout << "Bayes oracle: plant " << plant.name << ", filter set " << nominal.name << ", "
              << toString(system) << ", " << source << ", noise "
              << (in.empty() ? fixed(rec.noiseR_ohm, 4) + " ohm" : std::string("the record's"))
              << ", " << r.t_s.size() << " samples\n"
              << "  displacement RMSE " << fixed(r.rmse_mm, 5) << " mm, max " << fixed(r.maxErr_mm, 4)
              << " mm (halves of the final samples: " << fixed(r.rmseHalves_mm[0], 5) << " / "
              << fixed(r.rmseHalves_mm[1], 5) << ")\n"
              << "  " << r.runs << " plant runs; least effective sample size " << fixed(r.minEss, 1) << " at "
              << fixed(r.minEssAt_s, 2) << " s; prior: "
              << (r.prior == analysis::OracleSettings::Prior::Selfsense ? "selfsense's hypotheses" : "the set's")
              << "\n";
    if (!r.smoothedDelta_mm.empty())
        std::cout << "  smoothed (given the whole record): RMSE " << fixed(r.smoothedRmse_mm, 5) << " mm, max "
                  << fixed(r.smoothedMaxErr_mm, 4) << " mm (halves " << fixed(r.smoothedRmseHalves_mm[0], 5) << " / "
                  << fixed(r.smoothedRmseHalves_mm[1], 5) << "), effective sample size "
                  << fixed(r.smoothedEss, 1) << "\n";
    std::cout << "  theta              truth   posterior mean +- sd ("
              << (r.unknowns == 5 ? "the resistivities and sigma0: known; the runs heat with R_s at " +
                                        fixed(r.seriesRun_ohm, 4) + " ohm"
                                  : std::string("R_s, the stiffness, the resistivities and sigma0: known"))
              << ")\n";
    for (int k = 0; k < analysis::kThetaSize; ++k) {
        std::string label = "  " + std::string(names[k]);
        label.resize(18, ' ');
        std::cout << label << " " << fixed(r.truth(k), 4) << "   " << fixed(r.posteriorMean(k), 4) << " +- "
                  << fixed(r.posteriorSd(k), 4) << "\n";
    }
}

// --in: the channels the oracle judges, with errors naming the file and the column.
analysis::OracleRecord readOracleRecord(const std::string& path) {
    const Recording rec = readRecording(path);
    const est::EstimationInput in = est::estimationInput(rec);
    if (!in.deltaTrue) throw std::runtime_error(path + ": no delta_true_mm column: the oracle is judged on the truth");
    analysis::OracleRecord r;
    r.t_s = in.t;
    r.V = in.V;
    r.R = in.R;
    r.deltaTrue_mm = *in.deltaTrue;
    if (in.Rvar) r.Rvar = *in.Rvar;
    return r;
}

} // namespace


namespace {

void declareOracleOptions(ArgParser& ap) {
    ap.option("params", "file|builtin", "the plant's parameter set (the recording's truth)", "thesis-table-3.1");
    ap.option("nominal", "file|builtin", "the filter's set: prior mean and spreads", "thesis-table-3.1");
    ap.option("system", "spring|beam", "bias system", "spring");
    ap.option("waveform", "file|builtin", "voltage waveform: builtin name, JSON or CSV file", "thesis-full");
    ap.option("noise-ohm", "S", "standard deviation of the measured resistance, ohm", "0.05");
    ap.option("seed", "N", "seed of the recording's noise (as simulate --seed)", "1");
    ap.option("samples", "N", "importance samples per adaptation stage", "2048");
    ap.option("stages", "N", "adaptation stages (the first from the prior)", "3");
    ap.option("final-samples", "N", "importance samples of the final estimate", "4096");
    ap.option("checkpoint-dt", "S", "spacing of the posterior checkpoints the sampler adapts to, s (first 12 s)", "0.1");
    ap.option("threads", "N", "worker threads (0: all cores)", "0");
    ap.option("in", "rec.csv", "judge a recorded run instead of simulating one (e.g. the rig chain's, from evaluate "
                               "--save-runs): t_s, V_sma_V, R_meas_ohm (empty where the rig had none), delta_true_mm "
                               "and, where the rig knows it, R_var_ohm2 per sample, at 100 Hz; --noise-ohm then "
                               "stands in for a missing R_var_ohm2, --waveform and --seed are not used");
    ap.option("plant", "CASE", "the plant as one of evaluate's cases of --nominal (matched, h0.9, h1.3, cv0.9, T+5, "
                               "rs0.2, ks1.05, combined) instead of --params");
    ap.option("out", "oracle.csv", "write the estimate per sample: t_s,delta_oracle_mm,delta_true_mm,ess,"
                                 "delta_oracle_sd_mm (its posterior sd) and, with --smoothed, delta_smoothed_mm,"
                                 "delta_smoothed_sd_mm");
    ap.option("unknowns", "3|5", "what is learned: 3, ln h, ln Cv and dTtr (R_s and the stiffness the plant's); 5, "
                                 "also R_s (integrated out in closed form) and ln Ks, from the --nominal set's "
                                 "R_series_sd_ohm and stiffness_rel_sd (the priors pf learns them from)", "3");
    ap.option("prior", "set|selfsense", "the prior over what is learned: set, one Gaussian of the --nominal set's "
                                        "spreads; selfsense (with --unknowns 5), selfsense's own hypotheses as a "
                                        "Gaussian sum with their prior probabilities (A's three terms over h, N, and S "
                                        "with the stiffness a few % off): the exact estimate of the model selfsense "
                                        "approximates", "set");
    ap.flag("json", "print the result as one JSON object");
    ap.flag("smoothed", "also the smoothed estimate (each sample given the whole record: the yardstick of the "
                        "offline smoother); runs the final samples twice");
}

// The sampler's and the record's settings from the options (UsageError on a bad one).
void readOracleSettings(const ArgParser& ap, const std::string& cmd, OracleReport& report,
                        analysis::OracleSettings& set) {
    report.rec.noiseR_ohm = ap.number("noise-ohm");
    if (!(report.rec.noiseR_ohm > 0)) throw UsageError(cmd + ": --noise-ohm must be > 0");
    const long long samples = ap.integer("samples"), stages = ap.integer("stages"),
                    finalSamples = ap.integer("final-samples"), threads = ap.integer("threads");
    report.seed = ap.integer("seed");
    if (samples < 16 || samples > 1000000) throw UsageError(cmd + ": --samples must be in [16, 1e6]");
    if (stages < 1 || stages > 20) throw UsageError(cmd + ": --stages must be in [1, 20]");
    if (finalSamples < 16 || finalSamples > 1000000) throw UsageError(cmd + ": --final-samples must be in [16, 1e6]");
    if (threads < 0 || threads > 256) throw UsageError(cmd + ": --threads must be in [0, 256]");
    if (report.seed < 0) throw UsageError(cmd + ": --seed must be >= 0");
    set.samplesPerStage = static_cast<int>(samples);
    set.stages = static_cast<int>(stages);
    set.finalSamples = static_cast<int>(finalSamples);
    set.threads = static_cast<unsigned>(threads);
    set.checkpointEvery_s = ap.number("checkpoint-dt");
    if (!(set.checkpointEvery_s >= 0.01 && set.checkpointEvery_s <= 60))
        throw UsageError(cmd + ": --checkpoint-dt must be in [0.01, 60] s");
    report.system = systemOption(ap, cmd);
    set.smoothed = ap.isSet("smoothed");
    const long long unknowns = ap.integer("unknowns");
    if (unknowns != 3 && unknowns != 5) throw UsageError(cmd + ": --unknowns must be 3 or 5");
    set.unknowns = static_cast<int>(unknowns);
    const std::string prior = ap.get("prior");
    if (prior == "set") set.prior = analysis::OracleSettings::Prior::Set;
    else if (prior == "selfsense") set.prior = analysis::OracleSettings::Prior::Selfsense;
    else throw UsageError(cmd + ": --prior must be set or selfsense, not '" + prior + "'");
    if (set.prior == analysis::OracleSettings::Prior::Selfsense && set.unknowns != 5)
        throw UsageError(cmd + ": --prior selfsense needs --unknowns 5 (its hypothesis S is a stiffness error)");
}

// The plant: --plant as a case of the nominal set, else --params (UsageError on a bad case).
MaterialParams plantOf(const ArgParser& ap, const std::string& cmd, const MaterialParams& nominal, SystemKind system) {
    if (!ap.has("plant")) return loadParams(ap.get("params"));
    const analysis::PlantCase* c = nullptr;
    try {
        c = &analysis::plantCase(ap.get("plant"));
    } catch (const std::invalid_argument& e) {
        throw UsageError(cmd + ": --plant: " + e.what());
    }
    if (c->fromPrior) throw UsageError(cmd + ": --plant prior is drawn per seed; name a fixed case");
    MaterialParams plant = deviated(nominal, system, c->adjust);
    plant.name = nominal.name + " (" + c->name + ")";
    return plant;
}

// The sets, the waveform or the recording (input errors throw naming the file).
std::optional<analysis::OracleRecord> readOracleInputs(const ArgParser& ap, const std::string& cmd,
                                                       OracleReport& report) {
    report.nominal = loadParams(ap.get("nominal"));
    report.nominal.validateOrThrow();
    report.plant = plantOf(ap, cmd, report.nominal, report.system);
    report.plant.validateOrThrow();
    if (ap.has("in")) {
        report.in = ap.get("in");
        report.source = "recording " + report.in;
        return readOracleRecord(report.in);
    }
    report.wave = loadWaveform(ap.get("waveform"));
    report.source = "waveform " + report.wave.name() + ", seed " + std::to_string(report.seed);
    return std::nullopt;
}

} // namespace

int bayesOracleCommand(const Args& args) {
    const std::string cmd = "smasense-cli bayes-oracle";
    ArgParser ap(cmd,
                 "The posterior-mean (minimum mean-square) causal estimate of the displacement for one\n"
                 "simulated recording, by importance sampling over ln h-scale, ln Cv-scale and dTtr from the\n"
                 "filter set's priors (its \"uncertainty\"), each sample a noiseless plant run; R_s and the\n"
                 "stiffness are the plant's (known to the oracle), or with --unknowns 5 learned too (R_s\n"
                 "integrated out, ln Ks sampled: the yardstick of pf, which learns all five). The recording\n"
                 "is the one 'simulate' writes with the same --params, --waveform, --noise-ohm and --seed (or a\n"
                 "recorded run, --in). Takes about a minute for a 60 s record on two cores (progress and ETA\n"
                 "on a terminal). Trust it where the least effective sample size is >= 30 (a warning says when\n"
                 "it is not) and the halves agree.");
    declareOracleOptions(ap);
    if (!ap.parse(args)) return kOk;

    OracleReport report;
    analysis::OracleSettings set;
    readOracleSettings(ap, cmd, report, set);
    std::optional<analysis::OracleRecord> recorded;
    try {
        recorded = readOracleInputs(ap, cmd, report);
    } catch (const UsageError&) {
        throw;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return kInputError;
    }
    ProgressBar bar("bayes oracle", true);
    set.onProgress = [&bar](std::size_t done, std::size_t total) {
        if (done % std::max<std::size_t>(1, total / 200) == 0 || done == total)  // at most ~200 redraws
            bar.update(double(done) / double(total), std::to_string(done) + "/" + std::to_string(total) + " plant runs");
    };
    try {
        report.r = recorded ? analysis::bayesOracleOnRecord(report.plant, report.nominal, report.system, *recorded,
                                                            report.rec, set)
                            : analysis::bayesOracle(report.plant, report.nominal, report.system, report.wave,
                                                    static_cast<std::uint64_t>(report.seed), report.rec, set);
    } catch (const std::invalid_argument& e) {
        bar.finish();
        std::cerr << "error: " << (recorded ? report.in + ": " : std::string()) << e.what() << "\n";
        return kInputError;
    }
    bar.finish();
    if (const auto w = essWarning(report.r)) std::cerr << "warning: " << *w << "\n";
    if (ap.has("out") && !writeOracleCsv(ap.get("out"), report.r)) return kInputError;
    if (ap.isSet("json")) printOracleJson(report);
    else printOracleTable(report);
    return kOk;
}

} // namespace sma::cli
