// smasense-cli calibrate control and smasense-cli control-targets: the displacement controller
// (core/control, docs/control.md) tuned and scored against the plant simulator, without the GUI
// or a rig: tuned on some seeds, reported on others.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "cli/arg_parser.h"
#include "cli/cli_output.h"
#include "cli/commands.h"
#include "control/closed_loop_simulation.h"
#include "control/gain_tuning.h"
#include "control/setpoint_profile.h"
#include "control/steady_state_map.h"
#include "model/material_params.h"
#include "model/wire_deviation.h"

namespace sma::cli {

namespace {
ctrl::Feedback feedbackOption(const std::string& f, const std::string& cmd) {
    if (f == "selfsense") return ctrl::Feedback::Estimate;
    if (f == "laser") return ctrl::Feedback::Laser;
    if (f == "none") return ctrl::Feedback::None;
    throw UsageError(cmd + ": --feedback must be selfsense, laser or none");
}

// A sine (steps = false) has no overshoot or settling: only its RMS and the largest command.
void printFigures(const char* label, const ctrl::TrackingFigures& f, bool steps) {
    if (!steps) {
        std::printf("  %-22s rms %.4f mm  max u %.2f V\n", label, f.rms_mm, f.maxU_V);
        return;
    }
    std::printf("  %-22s rms %.4f mm  overshoot %.4f mm  settle %6.2f s  max u %.2f V\n", label, f.rms_mm,
                f.overshoot_mm, f.settle_s, f.maxU_V);
}
// --trace: one run as CSV, by default the matched wire's setpoint-steps with selfsense feedback;
// --trace-wire and --trace-profile pick another row of the table (a wire by its name there).
void writeTrace(const std::string& path, const ArgParser& ap, const MaterialParams& p, SystemKind system,
                const ctrl::SteadyStateMap& map, const ctrl::ControlGains& g, const ctrl::ClosedLoopSimOptions& o,
                const std::string& cmd) {
    const std::string wireName = ap.get("trace-wire");
    const ctrl::TargetWire* wire = nullptr;
    std::string names;
    for (const ctrl::TargetWire& w : ctrl::targetWires()) {
        if (wireName == w.name) wire = &w;
        names += (names.empty() ? "" : ", ") + std::string(w.name);
    }
    if (!wire) throw UsageError(cmd + ": --trace-wire '" + wireName + "' is not a targets wire (" + names + ")");
    const std::string prof = ap.get("trace-profile");
    const Waveform sp = ctrl::loadSetpoint(prof).resolve(map.stroke_mm());
    const auto rows = simulateClosedLoop(p, system, wire->adjust, sp, g, ctrl::Feedback::Estimate, o);
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw std::runtime_error(path + ": cannot write the trace");
    std::fprintf(f, "t_s,delta_ref_mm,delta_true_mm,delta_est_mm,u_ctrl_V,T_true_C,ctrl_mode\n");
    for (const auto& r : rows)
        std::fprintf(f, "%.2f,%.5f,%.5f,%.5f,%.4f,%.3f,%d\n", r.t_s, r.delta_ref_mm, r.delta_true_mm, r.delta_fb_mm,
                     r.u_V, r.T_true_C, int(r.mode));
    std::fclose(f);
}
// --nis-survey FIRST-LAST (docs/control.md, "The NIS limit"): every row on every seed with the
// NIS rule off and a selfsense filter observing beside any feedback: the level its NIS window mean
// held for 2 s (the nis_limit at which the run would fall back), and its displacement error.
int nisSurvey(const std::string& range, const MaterialParams& p, SystemKind system, const ctrl::SteadyStateMap& map,
              ctrl::ControlGains g, ctrl::ClosedLoopSimOptions o, const std::string& cmd) {
    long long first = 0, last = -1;
    if (std::sscanf(range.c_str(), "%lld-%lld", &first, &last) != 2 || first < 0 || last < first || last - first > 99)
        throw UsageError(cmd + ": --nis-survey wants FIRST-LAST seeds (at most 100), not '" + range + "'");
    const double limit = g.nisLimit;
    g.nisLimit = 1e6;
    o.observe = true;
    const char* names[3] = {"none", "laser", "selfsense"};
    const ctrl::Feedback fbs[3] = {ctrl::Feedback::None, ctrl::Feedback::Laser, ctrl::Feedback::Estimate};
    std::printf("%-5s %-16s %-22s %-9s %9s %10s %9s\n", "seed", "wire", "profile", "feedback", "nis_held", "est_rms_mm",
                "in_2sd");
    int runs = 0, at95 = 0, atLimit = 0;
    double highest = 0.0;
    for (long long seed = first; seed <= last; ++seed) {
        o.seed = std::uint64_t(seed);
        for (const char* prof : {"setpoint-steps", "setpoint-sine-0.05Hz"}) {
            const Waveform sp = ctrl::loadSetpoint(prof).resolve(map.stroke_mm());
            for (const ctrl::TargetWire& w : ctrl::targetWires())
                for (int i = 0; i < 3; ++i) {
                    const auto f = ctrl::observerFigures(simulateClosedLoop(p, system, w.adjust, sp, g, fbs[i], o));
                    std::printf("%-5lld %-16s %-22s %-9s %9.3f %10.4f %8.1f%%\n", seed, w.name, prof, names[i], f.nisHeld,
                                f.estRms_mm, 100.0 * f.within2sd);
                    ++runs;
                    at95 += f.nisHeld > ctrl::ControlHealth(1, 1, 0).nisLimit();
                    atLimit += f.nisHeld > limit;
                    highest = std::max(highest, f.nisHeld);
                }
        }
    }
    std::printf("%d runs: would fall back at the 95 %% bound (%.3f) %d, at nis_limit %g %d; highest 2 s level %.3f\n", runs,
                ctrl::ControlHealth(1, 1, 0).nisLimit(), at95, limit, atLimit, highest);
    return kOk;
}
} // namespace

int calibrateControl(const Args& args) {
    const std::string cmd = "smasense-cli calibrate control";
    ArgParser ap(cmd,
                 "Tunes the displacement controller's gains (Kp, Ki, Kd; docs/control.md) on the simulated\n"
                 "rig for a parameter set: Nelder-Mead over a step-response cost of the setpoint-steps profile\n"
                 "on the matched wire, on the tuning seeds; prints the figures on other seeds and writes a\n"
                 "gains file for `smasense-cli run --control displacement --gains FILE`.");
    ap.option("params", "file|builtin", "the parameter set", "thesis-table-3.1");
    ap.option("system", "spring|beam", "bias system", "spring");
    ap.option("feedback", "selfsense|laser", "the feedback to tune for", "selfsense");
    ap.option("gains", "FILE", "start from these gains (default: the built-in ones)");
    ap.option("evaluations", "N", "most closed-loop runs per tuning seed", "60");
    ap.option("cost", "steps|targets",
              "steps: the matched wire's setpoint-steps on seeds 1-2; targets: every control-targets wire, steps and\n"
              "sine, on seed 21 (reported on seeds 22-25)",
              "steps");
    ap.option("out", "gains.json", "the gains file to write");
    if (!ap.parse(args)) return kOk;
    if (!ap.has("out")) throw UsageError(cmd + ": --out gains.json is required\n" + ap.help());
    const MaterialParams p = loadParams(ap.get("params"));
    const std::string cost = ap.get("cost");
    if (cost != "steps" && cost != "targets") throw UsageError(cmd + ": --cost must be steps or targets, not '" + cost + "'");
    ctrl::GainTuningOptions o = cost == "targets" ? ctrl::GainTuningOptions::targets() : ctrl::GainTuningOptions{};
    o.feedback = feedbackOption(ap.get("feedback"), cmd);
    if (o.feedback == ctrl::Feedback::None) throw UsageError(cmd + ": feedback none has no gains to tune");
    if (auto g = ap.maybe("gains")) o.start = ctrl::loadGains(*g);
    o.maxEvaluations = int(ap.integer("evaluations"));
    if (o.maxEvaluations < 4 || o.maxEvaluations > 2000) throw UsageError(cmd + ": --evaluations must be in [4, 2000]");
    const SystemKind system = systemOption(ap, cmd);
    const ctrl::GainTuningResult r = ctrl::tuneGains(p, system, o, [](int n, double c) {
        std::fprintf(stderr, "\r  run %3d  cost %.5f", n, c);
    });
    std::fprintf(stderr, "\n");
    ctrl::saveGains(ap.get("out"), r.gains);
    std::printf("gains: Kp %.4g V/mm  Ki %.4g V/(mm s)  Kd %.4g V s/mm  (%d runs, cost %.5f)\n", r.gains.Kp_V_per_mm,
                r.gains.Ki_V_per_mm_s, r.gains.Kd_V_s_per_mm, r.evaluations, r.cost);
    for (const ctrl::TuningReportRow& row : ctrl::reportRows(r)) printFigures(row.label.c_str(), row.figures, row.steps);
    std::printf("written: %s\n", ap.get("out").c_str());
    return kOk;
}

int controlTargetsCommand(const Args& args) {
    const std::string cmd = "smasense-cli control-targets";
    ArgParser ap(cmd,
                 "The displacement controller's targets (issue 23, docs/control.md): the closed loop against the\n"
                 "plant simulator (100 Hz, R noise 0.05 ohm, laser 3 um, one set-point per 5-sample block) on\n"
                 "wires matched and off the set, for setpoint-steps and setpoint-sine-0.05Hz, with feedback\n"
                 "selfsense, laser and none. Errors are of the TRUE displacement against the set-point.");
    ap.option("params", "file|builtin", "the parameter set", "thesis-table-3.1");
    ap.option("system", "spring|beam", "bias system", "spring");
    ap.option("gains", "FILE", "the gains (default: the built-in ones)");
    ap.option("seed", "N", "noise seed (not one calibrate control tunes on)", "21");
    ap.option("trace", "FILE", "also write one run with selfsense feedback as CSV (--trace-wire, --trace-profile)");
    ap.option("trace-wire", "NAME", "the --trace run's wire, as the table names it (e.g. \"h x1.3\")", "matched");
    ap.option("trace-profile", "NAME", "the --trace run's set-point profile", "setpoint-steps");
    ap.option("nis-survey", "FIRST-LAST", "instead: on these seeds, what the NIS health rule would see (docs/control.md)");
    if (!ap.parse(args)) return kOk;
    const MaterialParams p = loadParams(ap.get("params"));
    const SystemKind system = systemOption(ap, cmd);
    ctrl::ControlGains g;
    if (auto f = ap.maybe("gains")) g = ctrl::loadGains(*f);
    ctrl::ClosedLoopSimOptions o;
    o.seed = std::uint64_t(ap.integer("seed"));
    const ctrl::SteadyStateMap map(SmaModel(p, system), ctrl::SteadyStateOptions{o.maxVoltage_V, o.maxTemperature_C});
    if (auto r = ap.maybe("nis-survey")) return nisSurvey(*r, p, system, map, g, o, cmd);
    std::printf("%s, %s, stroke %.3f mm, seed %llu\n", p.name.c_str(), toString(system), map.stroke_mm(),
                static_cast<unsigned long long>(o.seed));
    if (auto tr = ap.maybe("trace")) writeTrace(*tr, ap, p, system, map, g, o, cmd);
    // settle_x_laser: this row's settling time over the laser loop's (the target: <= 1.5).
    // fb_err_mm, loop_err_mm: rms_mm's samples split into the feedback's error (the estimate's or the
    // laser's, delta_fb - delta_true) and the loop's (delta_ref - delta_fb); nan for none.
    std::printf("%-16s %-22s %-9s %9s %9s %8s %14s %9s %9s %11s\n", "wire", "profile", "feedback", "rms_mm", "overshoot",
                "settle_s", "settle_x_laser", "vs_none", "fb_err_mm", "loop_err_mm");
    for (const char* prof : {"setpoint-steps", "setpoint-sine-0.05Hz"}) {
        const bool steps = std::string(prof) == "setpoint-steps";
        const Waveform sp = ctrl::loadSetpoint(prof).resolve(map.stroke_mm());
        for (const ctrl::TargetWire& w : ctrl::targetWires()) {
            double none = NAN;
            ctrl::TrackingFigures fs[3];
            const ctrl::Feedback fbs[3] = {ctrl::Feedback::None, ctrl::Feedback::Laser, ctrl::Feedback::Estimate};
            for (int i = 0; i < 3; ++i) fs[i] = ctrl::trackingFigures(simulateClosedLoop(p, system, w.adjust, sp, g, fbs[i], o), steps);
            none = fs[0].rms_mm;
            const char* names[3] = {"none", "laser", "selfsense"};
            for (int i = 0; i < 3; ++i)
                std::printf("%-16s %-22s %-9s %9.4f %9.4f %8.2f %14.2f %9.1f %9.4f %11.4f%s\n", w.name, prof, names[i],
                            fs[i].rms_mm, fs[i].overshoot_mm, fs[i].settle_s, fs[i].settle_s / fs[1].settle_s,
                            none / fs[i].rms_mm, fs[i].fbErr_rms_mm, fs[i].loopErr_rms_mm,
                            fs[i].fellBack ? "  fallback" : "");
        }
    }
    return kOk;
}

} // namespace sma::cli
