// smasense-cli evaluate: the evaluation matrix. Every plant case x waveform x seed is simulated
// (through the product's simulated rig, or with simulate's constant noise), every chosen filter
// runs over it next to the open loop, and each is scored against the truth: RMSE, max error, the
// share of samples whose truth lies inside ±1σ and ±2σ, mean NIS and µs/step, per run and pooled,
// with the recommended estimator's targets as a verdict column (analysis/evaluation_targets.h).
#include <QCoreApplication>
#include <QThread>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <unistd.h>

#include "analysis/evaluation_targets.h"
#include "app/session/evaluation_record.h"
#include "cli/arg_parser.h"
#include "cli/cli_output.h"
#include "cli/commands.h"
#include "devices/rig/rig_config.h"
#include "estimators/offline_run.h"
#include "io/recording_writer.h"
#include "waveform/waveform_loader.h"

namespace sma::cli {

namespace {

constexpr const char* kRecommended = "selfsense";

std::vector<std::string> splitList(const std::string& s) {
    std::vector<std::string> out;
    std::string item;
    std::istringstream is(s);
    while (std::getline(is, item, ','))
        if (!item.empty()) out.push_back(item);
    return out;
}

struct Run {
    std::string plant, waveform;
    std::size_t wave = 0;                  // index into Matrix::waves
    std::uint64_t seed = 0;
    std::vector<est::RunMetrics> metrics;  // in the order of the filter list (open loop included)
    analysis::Verdict verdict;             // the recommended estimator's, when it ran
    std::vector<std::string> limits;
    ModelAdjust wire;                      // the simulated wire against the set (drawn for "prior")
    std::string error;
};

// Pooled figures of one filter over every run: sample-weighted.
struct Pool {
    double se = 0, max = 0, us = 0, nis = 0;
    double in1 = 0, in2 = 0;
    long long n = 0, nNis = 0, runs = 0;
    void add(const est::RunMetrics& m) {
        if (!std::isfinite(m.rmse_true_mm)) return;
        const double k = double(m.steps);
        se += m.rmse_true_mm * m.rmse_true_mm * k;
        max = std::max(max, m.max_err_true_mm);
        in1 += m.cover1sigma_true * k;
        in2 += m.cover2sigma_true * k;
        us += m.us_per_step * k;
        if (std::isfinite(m.mean_nis)) {
            nis += m.mean_nis * k;
            nNis += m.steps;
        }
        n += m.steps;
        ++runs;
    }
    double rmse() const { return n ? std::sqrt(se / double(n)) : NAN; }
    double cover1() const { return n ? in1 / double(n) : NAN; }
    double cover2() const { return n ? in2 / double(n) : NAN; }
    double meanNis() const { return nNis ? nis / double(nNis) : NAN; }
    double usPerStep() const { return n ? us / double(n) : NAN; }
};

std::string padRight(std::string s, std::size_t w) {
    if (s.size() < w) s.resize(w, ' ');
    return s;
}

json::Value numberOrNull(double v) { return std::isfinite(v) ? json::Value(v) : json::Value(nullptr); }

json::Value metricsJson(const est::RunMetrics& m) {
    json::Value j;
    j.set("rmse_true_mm", numberOrNull(m.rmse_true_mm));
    j.set("max_err_true_mm", numberOrNull(m.max_err_true_mm));
    j.set("cover1sigma_true", numberOrNull(m.cover1sigma_true));
    j.set("cover2sigma_true", numberOrNull(m.cover2sigma_true));
    j.set("mean_nis", numberOrNull(m.mean_nis));
    j.set("us_per_step", numberOrNull(m.us_per_step));
    j.set("diverged", m.diverged);
    json::Array w;
    for (const auto& x : m.warnings) w.emplace_back(x);
    j.set("warnings", w);
    return j;
}

const char* plantHelp() {
    static const std::string h = [] {
        std::string s = "comma-separated plant cases (how the simulated wire differs from --params): ";
        for (const auto& c : analysis::plantCases()) s += "\n      " + c.name + ": " + c.description;
        return s;
    }();
    return h.c_str();
}

// The builtin waveforms are the thesis's spring-wire inputs across the wire. The beam's wire is
// shorter (90 mm against 250): the same field strength V/L heats it alike, so its waveforms are
// scaled by the ratio of the wire lengths (unless --voltage-scale says otherwise).
double defaultVoltageScale(const MaterialParams& set, SystemKind system) {
    if (system == SystemKind::Spring) return 1.0;
    const SmaModel beam(set, SystemKind::Beam), spring(set, SystemKind::Spring);
    return beam.bias().wireLength_mm() / spring.bias().wireLength_mm();
}

constexpr const char* kSynopsis =
    "Scores the estimators on a matrix of simulated recordings: every plant case x waveform x\n"
    "seed is measured through the product's simulated rig (--chain rig: SimulatedDaq's dividers,\n"
    "10-bit ADC and channel noise, the rig processor's conditioning, limits and interlock, the\n"
    "waveform delivered across the wire) or with simulate's constant resistance noise (--chain\n"
    "constant), and each filter is scored against the plant's truth next to the open loop:\n"
    "RMSE, max error, the share of samples whose truth lies inside ±1σ (cover1sigma_true) and\n"
    "±2σ (cover2sigma_true), mean NIS and µs/step, per run and pooled. The verdict column holds\n"
    "the recommended estimator (selfsense) to its targets (docs/selfsense-estimator.md).\n"
    "Exit status 0 whatever the verdicts; 1 on bad input, 2 on bad usage.";

// Everything one evaluation is: the setup, the filters (the open loop last), the waveforms and
// the runs, filled in by runMatrix.
struct Matrix {
    app::EvaluationSetup setup;
    std::string chain, paramsLabel, rigLabel;
    std::vector<std::string> filters;
    std::vector<std::pair<std::string, Waveform>> waves;
    std::vector<Run> runs;
    std::size_t threads = 1;
    std::ptrdiff_t recommended = -1;  // index of selfsense in filters, -1 when it does not run
    std::string saveDir;              // --save-runs: each run's samples and estimates go here
    double seconds = 0;
};

// The recommended estimator's verdicts and every filter's pooled figures.
struct Summary {
    std::vector<Pool> pools;
    int applies = 0, passes = 0, errors = 0;
    std::string bandVerdict;  // empty: the pooled band is calibrated (or selfsense did not run)
};

void declareOptions(ArgParser& ap) {
    ap.option("chain", "constant|rig", "how R is measured", "rig");
    ap.option("rig", "rig.json", "a rig file whose signal chain (divider, ADC, noise) and limits to use "
                                 "(default: the built-in simulated rig); its DAQ is simulated");
    ap.option("params", "file|builtin", "the filters' parameter set; the plants are its cases (default: "
                                        "thesis-table-3.1 on the spring, thesis-table-6.1 on the beam)", "");
    ap.option("system", "spring|beam", "bias system", "spring");
    ap.option("plants", "LIST", plantHelp(), "matched,h0.9,h1.3,cv0.9,T+5,rs0.2,ks1.05,combined");
    ap.option("waveforms", "LIST", "comma-separated waveforms (builtins or files)",
              "thesis-full,thesis-partial,thesis-decaying,square-10s");
    ap.option("seeds", "N", "seeds 1..N per plant and waveform", "5");
    ap.option("first-seed", "S", "the first seed (seeds S..S+N-1: report on seeds you did not tune on)", "1");
    ap.option("filter", "all|NAME[,NAME]", "filters to score (the open loop always runs as the reference; smoother "
                                           "and pf by name)",
              kRecommended);
    ap.option("voltage-scale", "X", "multiply every waveform's volts by X (default: 1 on the spring, the beam-to-"
                                    "spring wire-length ratio on the beam)");
    ap.option("noise-ohm", "OHM", "constant chain: sd of the measured resistance", "0.05");
    ap.option("threads", "N", "worker threads (default: the cores)");
    ap.option("save-runs", "DIR", "write each run as a recording DIR/<plant>_<waveform>_seed<N>.csv: the samples, the "
                                  "truth and every filter's delta_<filter>_mm, delta_sd_<filter>_mm, zone_<filter> "
                                  "(opens in the offline analysis)");
    ap.flag("json", "print everything as one JSON object");
    ap.flag("quiet", "no progress line");
}

// The usage part of the options (UsageError on a bad one).
void readUsage(const ArgParser& ap, const std::string& cmd, Matrix& mx, std::vector<const analysis::PlantCase*>& plants,
               long long& nSeeds, long long& firstSeed) {
    mx.chain = ap.get("chain");
    if (mx.chain == "rig") mx.setup.chain = app::EvaluationChain::Rig;
    else if (mx.chain == "constant") mx.setup.chain = app::EvaluationChain::Constant;
    else throw UsageError(cmd + ": --chain must be constant or rig, got '" + mx.chain.substr(0, 40) + "'");
    mx.setup.system = systemOption(ap, cmd);
    nSeeds = ap.integer("seeds");
    firstSeed = ap.integer("first-seed");
    if (nSeeds < 1 || nSeeds > 1000) throw UsageError(cmd + ": --seeds must be in [1, 1000]");
    if (firstSeed < 0) throw UsageError(cmd + ": --first-seed must be >= 0");
    mx.setup.constantNoise_ohm = ap.number("noise-ohm");
    if (!(mx.setup.constantNoise_ohm > 0)) throw UsageError(cmd + ": --noise-ohm must be > 0");
    try {
        for (const auto& p : splitList(ap.get("plants"))) plants.push_back(&analysis::plantCase(p));
    } catch (const std::invalid_argument& e) {
        throw UsageError(cmd + ": --plants: " + e.what());
    }
    if (plants.empty()) throw UsageError(cmd + ": --plants is empty");
    const auto names = est::estimatorNames();
    const std::string f = ap.get("filter");
    const auto offline = est::offlineEstimatorNames();  // smoother, pf: by name, not in "all"
    for (const auto& n : f == "all" ? names : splitList(f)) {
        if (std::find(names.begin(), names.end(), n) == names.end() &&
            std::find(offline.begin(), offline.end(), n) == offline.end())
            throw UsageError(cmd + ": --filter: unknown filter '" + n.substr(0, 40) + "'");
        if (n != "openloop") mx.filters.push_back(n);
    }
    mx.filters.push_back("openloop");  // the reference every verdict needs
    const auto rec = std::find(mx.filters.begin(), mx.filters.end(), std::string(kRecommended));
    if (rec != mx.filters.end()) mx.recommended = rec - mx.filters.begin();
    mx.threads = std::max(1u, std::thread::hardware_concurrency());
    if (ap.has("threads")) {
        const long long t = ap.integer("threads");
        if (t < 1 || t > 256) throw UsageError(cmd + ": --threads must be in [1, 256]");
        mx.threads = std::size_t(t);
    }
}

// The files the options name: the parameter set, the rig file, the waveforms (input errors throw
// std::exception naming the file; a bad --voltage-scale is a UsageError).
void readInputs(const ArgParser& ap, const std::string& cmd, Matrix& mx) {
    mx.paramsLabel = ap.get("params");
    if (mx.paramsLabel.empty())
        mx.paramsLabel = mx.setup.system == SystemKind::Beam ? "thesis-table-6.1" : "thesis-table-3.1";
    mx.setup.filterSet = loadParams(mx.paramsLabel);
    mx.setup.filterSet.validateOrThrow();
    mx.rigLabel = ap.has("rig") ? ap.get("rig") : std::string("simulated");
    mx.setup.rig = ap.has("rig") ? dev::loadRigConfig(ap.get("rig")) : dev::defaultSimulatedRig();
    const double scale = ap.has("voltage-scale") ? ap.number("voltage-scale")
                                                 : defaultVoltageScale(mx.setup.filterSet, mx.setup.system);
    if (!(scale > 0)) throw UsageError(cmd + ": --voltage-scale must be > 0");
    for (const auto& w : splitList(ap.get("waveforms"))) {
        const Waveform base = loadWaveform(w);
        mx.waves.emplace_back(w, scale == 1.0 ? base : scaled(base, scale));
    }
    if (mx.waves.empty()) throw UsageError(cmd + ": --waveforms is empty");
    if (ap.has("save-runs")) {
        mx.saveDir = ap.get("save-runs");
        std::error_code ec;
        std::filesystem::create_directories(mx.saveDir, ec);
        if (ec || !std::filesystem::is_directory(mx.saveDir))
            throw std::runtime_error("--save-runs: cannot create the folder '" + mx.saveDir + "': " + ec.message());
    }
}

// One run as a recording: what the filters saw, the truth, and each filter's estimate and band.
void saveRun(const Matrix& mx, const Run& r, const app::EvaluationRecord& rec,
             const std::vector<std::vector<double>>& series) {
    std::vector<std::string> cols{"t_s", "V_sma_V", "R_meas_ohm", "delta_true_mm", "T_true_C"};
    const bool hasVar = rec.Rvar.size() == rec.t.size();
    if (hasVar) cols.push_back("R_var_ohm2");
    for (const auto& f : mx.filters)
        for (const char* c : {"delta_", "delta_sd_", "zone_"}) cols.push_back(c + f + (c[0] == 'z' ? "" : "_mm"));
    RecordingInfo info;
    info.params = mx.paramsLabel;
    info.system = toString(mx.setup.system);
    info.waveform = r.waveform;
    info.device = "smasense-cli evaluate --chain " + mx.chain;
    RecordingMetadata meta = makeRecordingMetadata(info);
    meta.emplace_back("plant", r.plant);
    meta.emplace_back("seed", std::to_string(r.seed));
    RecordingWriter w(mx.saveDir + "/" + r.plant + "_" + r.waveform + "_seed" + std::to_string(r.seed) + ".csv", meta,
                      cols);
    std::vector<double> row(cols.size());
    for (std::size_t i = 0; i < rec.t.size(); ++i) {
        std::size_t c = 0;
        for (double v : {rec.t[i], rec.V[i], rec.R[i], rec.deltaTrue[i], rec.Ttrue[i]}) row[c++] = v;
        if (hasVar) row[c++] = rec.Rvar[i];
        for (const auto& s : series)
            for (int k = 0; k < 3; ++k) row[c++] = s[3 * i + std::size_t(k)];
        w.appendRow(row);
    }
    w.close();
}

void scoreRun(const Matrix& mx, const est::EstimatorSettings& settings, Run& r) {
    try {
        const app::EvaluationRecord rec =
            app::makeEvaluationRecord(mx.setup, analysis::plantCase(r.plant), mx.waves[r.wave].second, r.seed);
        const est::EstimationInput in = rec.input();
        std::vector<std::vector<double>> series;  // per filter: delta, sd, zone (only with --save-runs)
        for (const auto& f : mx.filters) {
            auto e = est::makeEstimator(f, mx.setup.filterSet, mx.setup.system, settings);
            e->setWorkerThreads(1);  // the runs themselves are spread over --threads
            std::function<void(size_t, const est::Estimate&)> keep;
            if (!mx.saveDir.empty()) {
                series.emplace_back(3 * in.t.size(), NAN);
                keep = [&series, f = series.size() - 1](size_t i, const est::Estimate& x) {
                    std::vector<double>& col = series[f];  // by index: later filters grow the vector
                    col[3 * i] = x.delta_mm;
                    col[3 * i + 1] = x.delta_sd_mm;
                    col[3 * i + 2] = x.zone;
                };
            }
            r.metrics.push_back(est::runEstimatorWatched(*e, in, mx.setup.filterSet, keep));
        }
        if (!mx.saveDir.empty()) saveRun(mx, r, rec, series);
        r.limits = rec.limits;
        r.wire = rec.wire;
        const auto fig = [](const est::RunMetrics& m) {
            return analysis::RunFigures{m.rmse_true_mm, m.max_err_true_mm, m.cover2sigma_true};
        };
        if (mx.recommended >= 0)
            r.verdict = analysis::runVerdict(mx.setup.system, r.plant, fig(r.metrics[std::size_t(mx.recommended)]),
                                             fig(r.metrics.back()));
    } catch (const std::exception& e) {
        r.error = e.what();
    }
}

// Every run, on mx.threads QThreads (the rig chain's devices need a Qt thread), with a progress
// line and an ETA on stderr.
void runMatrix(Matrix& mx, bool progress) {
    est::EstimatorSettings settings;
    if (mx.setup.chain == app::EvaluationChain::Constant)
        settings.r = mx.setup.constantNoise_ohm * mx.setup.constantNoise_ohm;
    const auto t0 = std::chrono::steady_clock::now();
    std::atomic<std::size_t> next{0}, done{0};
    std::mutex progressMutex;
    const bool tty = ::isatty(2);
    auto work = [&] {
        for (std::size_t i; (i = next.fetch_add(1)) < mx.runs.size();) {
            scoreRun(mx, settings, mx.runs[i]);
            const std::size_t n = ++done;
            if (!progress) continue;
            std::lock_guard<std::mutex> lock(progressMutex);
            const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::fprintf(stderr, "%sevaluate: %zu / %zu runs, %.0f s, ETA %.0f s%s", tty ? "\r" : "", n,
                         mx.runs.size(), el, el / double(n) * double(mx.runs.size() - n), tty ? "   " : "\n");
        }
    };
    std::vector<std::unique_ptr<QThread>> pool;
    for (std::size_t k = 1; k < std::min(mx.threads, mx.runs.size()); ++k) {
        pool.emplace_back(QThread::create(work));
        pool.back()->start();
    }
    work();
    for (auto& t : pool) t->wait();
    if (progress && tty) std::fprintf(stderr, "\n");
    mx.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Summary summarize(const Matrix& mx) {
    Summary s;
    s.pools.resize(mx.filters.size());
    for (const Run& r : mx.runs) {
        if (!r.error.empty()) {
            ++s.errors;
            continue;
        }
        for (std::size_t f = 0; f < mx.filters.size(); ++f) s.pools[f].add(r.metrics[f]);
        if (r.verdict.applies) ++s.applies;
        if (r.verdict.pass && r.verdict.applies) ++s.passes;
    }
    if (mx.recommended >= 0) {
        const Pool& p = s.pools[std::size_t(mx.recommended)];
        s.bandVerdict = analysis::pooledBandVerdict(p.cover1(), p.cover2());
    }
    return s;
}

json::Value poolJson(const Pool& p) {
    json::Value x;
    x.set("runs", double(p.runs));
    x.set("rmse_true_mm", numberOrNull(p.rmse()));
    x.set("max_err_true_mm", numberOrNull(p.max));
    x.set("cover1sigma_true", numberOrNull(p.cover1()));
    x.set("cover2sigma_true", numberOrNull(p.cover2()));
    x.set("mean_nis", numberOrNull(p.meanNis()));
    x.set("us_per_step", numberOrNull(p.usPerStep()));
    return x;
}

void printJsonReport(const Matrix& mx, const Summary& s) {
    json::Value j;
    j.set("chain", mx.chain);
    j.set("system", toString(mx.setup.system));
    j.set("params", mx.paramsLabel);
    j.set("rig", mx.rigLabel);
    json::Array jruns;
    for (const Run& r : mx.runs) {
        json::Value jr;
        jr.set("plant", r.plant);
        jr.set("waveform", r.waveform);
        jr.set("seed", double(r.seed));
        if (!r.error.empty()) jr.set("error", r.error);
        if (analysis::plantCase(r.plant).fromPrior) {
            json::Value jw;
            jw.set("h_scale", r.wire.hScale);
            jw.set("cv_scale", r.wire.cvScale);
            jw.set("dTtr_C", r.wire.dTtr_C);
            jw.set("Rs_ohm", r.wire.Rseries_ohm);
            jw.set("Ks_scale", r.wire.stiffScale);
            jr.set("wire", jw);
        }
        json::Value jf;
        for (std::size_t f = 0; f < r.metrics.size(); ++f) jf.set(mx.filters[f], metricsJson(r.metrics[f]));
        jr.set("filters", jf);
        if (mx.recommended >= 0 && r.error.empty()) {
            jr.set("target", r.verdict.applies);
            jr.set("pass", r.verdict.pass);
            if (!r.verdict.why.empty()) jr.set("why", r.verdict.why);
        }
        if (!r.limits.empty()) jr.set("limits_applied", double(r.limits.size()));
        jruns.push_back(jr);
    }
    j.set("runs", json::Value(jruns));
    json::Value jp;
    for (std::size_t f = 0; f < mx.filters.size(); ++f) jp.set(mx.filters[f], poolJson(s.pools[f]));
    j.set("pooled", jp);
    json::Value jv;
    jv.set("runs_with_target", double(s.applies));
    jv.set("runs_passed", double(s.passes));
    jv.set("band_pass", s.bandVerdict.empty());
    if (!s.bandVerdict.empty()) jv.set("band_why", s.bandVerdict);
    j.set("verdict", jv);
    j.set("errors", double(s.errors));
    j.set("seconds", mx.seconds);
    printJson(j);
}

void printTable(const Matrix& mx, const Summary& s) {
    std::cout << "Evaluation: chain " << mx.chain << ", " << toString(mx.setup.system) << ", params " << mx.paramsLabel
              << ", " << mx.runs.size() << " runs in " << fixed(mx.seconds, 1) << " s on " << mx.threads << " threads\n";
    std::cout << "  plant     waveform          seed  filter        rmse_mm  max_mm  cover1  cover2  mean_nis  "
                 "us/step  verdict\n";
    for (const Run& r : mx.runs) {
        const std::string head = "  " + padRight(r.plant, 9) + " " + padRight(r.waveform, 17) + cell(double(r.seed), 0, 5);
        if (!r.error.empty()) {
            std::cout << head << "  error: " << r.error << "\n";
            continue;
        }
        for (std::size_t f = 0; f < mx.filters.size(); ++f) {
            const auto& m = r.metrics[f];
            std::string verdict = "-";
            if (std::ptrdiff_t(f) == mx.recommended && (r.verdict.applies || !r.verdict.pass))
                verdict = r.verdict.pass ? "met" : "MISSED: " + r.verdict.why;
            std::cout << head << "  " << padRight(mx.filters[f], 12) << cell(m.rmse_true_mm, 4, 9)
                      << cell(m.max_err_true_mm, 3, 8) << cell(m.cover1sigma_true, 3, 8) << cell(m.cover2sigma_true, 3, 8)
                      << cell(m.mean_nis, 2, 10) << cell(m.us_per_step, 2, 9) << "  " << verdict << "\n";
        }
    }
    std::cout << "pooled:\n";
    for (std::size_t f = 0; f < mx.filters.size(); ++f) {
        const Pool& p = s.pools[f];
        std::cout << "  " << padRight(mx.filters[f], 12) << " runs " << p.runs << "  rmse " << cell(p.rmse(), 4, 7)
                  << "  max " << cell(p.max, 3, 6) << "  cover1 " << cell(p.cover1(), 3, 5) << "  cover2 "
                  << cell(p.cover2(), 3, 5) << "  mean NIS " << cell(p.meanNis(), 2, 5) << "  "
                  << cell(p.usPerStep(), 2, 5) << " us/step\n";
    }
    if (mx.recommended >= 0)
        std::cout << "targets (" << kRecommended << "): " << s.passes << " of " << s.applies << " runs met; pooled band "
                  << (s.bandVerdict.empty() ? std::string("met") : "MISSED: " + s.bandVerdict) << "\n";
    if (s.errors) std::cout << s.errors << " runs failed (see their rows)\n";
}

} // namespace

int evaluateCommand(const Args& args) {
    const std::string cmd = "smasense-cli evaluate";
    ArgParser ap(cmd, kSynopsis);
    declareOptions(ap);
    if (!ap.parse(args)) return kOk;

    Matrix mx;
    std::vector<const analysis::PlantCase*> plants;
    long long nSeeds = 0, firstSeed = 0;
    readUsage(ap, cmd, mx, plants, nSeeds, firstSeed);
    try {
        readInputs(ap, cmd, mx);
    } catch (const UsageError&) {
        throw;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return kInputError;
    }
    for (const auto* p : plants)
        for (std::size_t w = 0; w < mx.waves.size(); ++w)
            for (long long k = 0; k < nSeeds; ++k) {
                Run r;
                r.plant = p->name;
                r.waveform = mx.waves[w].first;
                r.wave = w;
                r.seed = std::uint64_t(firstSeed + k);
                mx.runs.push_back(r);
            }

    int argc = 1;
    char argv0[] = "smasense-cli";
    char* argv[] = {argv0, nullptr};
    QCoreApplication qapp(argc, argv);  // the rig chain's devices are QObjects
    runMatrix(mx, !ap.isSet("quiet"));
    const Summary s = summarize(mx);
    if (ap.isSet("json")) printJsonReport(mx, s);
    else printTable(mx, s);
    return s.errors ? kInputError : kOk;
}

} // namespace sma::cli
