// smasense-cli run: a whole live experiment without the GUI, through the same
// SessionController the GUI uses: connect, stream, filter, record, and always leave the
// heating output at 0 V - at the end, on Ctrl-C / SIGTERM / SIGHUP (a graceful stop; a
// second signal is an emergency stop; see app/session/stop_signals.h), on an exception that
// reaches the event loop (an emergency stop, exit 3) and on a device fault (exit 3, naming
// device and time).
#include <QCoreApplication>
#include <QFileInfo>
#include <QTimer>

#include <csignal>
#include <cstdio>
#include <iostream>

#include "app/session/guarded_application.h"
#include "app/session/session_controller.h"
#include "app/session/session_options.h"
#include "app/session/stop_signals.h"
#include "control/control_gains.h"
#include "control/setpoint_profile.h"
#include "devices/rig/rig_config.h"
#include "io/recording_reader.h"
#include "app/session/rig_files.h"
#include "cli/arg_parser.h"
#include "cli/cli_output.h"
#include "cli/commands.h"
#include "waveform/waveform_loader.h"

namespace sma::cli {

namespace {

// --control displacement --setpoint W [--feedback F] [--gains FILE]; the set-point is checked
// against the stroke the rig's limits reach here, so a profile beyond it is an input error (exit 1).
app::ControlChoice controlFrom(const ArgParser& ap, const app::SessionSettings& s) {
    app::ControlChoice c;
    const auto mode = ap.maybe("control");
    if (!mode) {
        for (const char* o : {"setpoint", "feedback", "gains"})
            if (ap.has(o)) throw UsageError(std::string("smasense-cli run: --") + o + " needs --control displacement");
        return c;
    }
    if (*mode != "displacement")
        throw UsageError("smasense-cli run: --control must be \"displacement\", got \"" + *mode + "\"");
    if (!ap.has("setpoint")) throw UsageError("smasense-cli run: --control displacement needs --setpoint");
    if (s.rig.kind == app::RigChoice::Kind::Replay)
        throw UsageError("smasense-cli run: --control needs a rig, not a replayed recording");
    c.enabled = true;
    c.setpointSpec = ap.get("setpoint");
    c.setpoint = ctrl::loadSetpoint(c.setpointSpec);
    if (auto f = ap.maybe("feedback")) c.feedback = *f;
    if (auto g = ap.maybe("gains")) {
        c.gainsFile = *g;
        c.gains = ctrl::loadGains(*g);
    }
    if (const auto p = c.problems(); !p.empty()) throw UsageError("smasense-cli run: " + p.front());
    const dev::RigConfig cfg =
        s.rig.kind == app::RigChoice::Kind::Simulated ? dev::defaultSimulatedRig() : dev::loadRigConfig(s.rig.rigFile);
    const app::ControlRange range{cfg.limits.maxVoltage_V, cfg.conditioning.R0_ohm, cfg.limits.maxCurrent_A,
                                  cfg.limits.maxWireTemperature_C};
    app::makeControlLoop(c, s.params, s.system, s.filter.settings, app::controlMap(s.params, s.system, range));
    return c;
}

app::SessionSettings settingsFrom(const ArgParser& ap) {
    app::SessionSettings s = app::SessionSettings::defaults();
    const std::string given = ap.get("rig");
    // "simulated" is the built-in rig; another bare name is an installed rig file (rig_files.h).
    const std::string rig = given == "simulated" ? given : app::resolveRigFile(given);
    if (rig == "simulated") {
        s.rig.kind = app::RigChoice::Kind::Simulated;
    } else if (rig.size() > 4 && rig.substr(rig.size() - 4) == ".csv") {
        s.rig.kind = app::RigChoice::Kind::Replay;
        s.rig.replayFile = rig;
    } else {
        s.rig.kind = app::RigChoice::Kind::RigFile;
        s.rig.rigFile = rig;
    }
    // Input errors are found here, before anything is connected, so they exit 1 (as every
    // other command's bad files) and not 3 like a device that fails once the run has started.
    if (s.rig.kind == app::RigChoice::Kind::RigFile) {
        const dev::RigConfig cfg = dev::loadRigConfig(rig); // throws RigConfigError naming the file
        if (cfg.daqKind == dev::RigConfig::DaqKind::Simulated && !cfg.simulation.params.empty()) {
            try {
                loadParams(cfg.simulation.params);
            } catch (const std::exception& e) {
                throw std::runtime_error(rig + ": simulation.params: " + e.what());
            }
        }
    } else if (s.rig.kind == app::RigChoice::Kind::Replay) {
        readRecording(rig); // the replay rig reads it again; a bad file is an input error
    }
    if (auto p = ap.maybe("port")) s.rig.daqPort = *p;
    if (auto p = ap.maybe("psu-port")) s.rig.psuPort = *p;
    if (ap.has("baud")) s.rig.daqBaud = int(ap.integer("baud"));
    s.rig.speed = ap.number("speed");
    s.rig.asFastAsPossible = ap.isSet("as-fast-as-possible");
    s.rig.recordTruth = ap.isSet("record-truth");
    if (s.rig.recordTruth && s.rig.kind == app::RigChoice::Kind::Replay)
        throw UsageError("smasense-cli run: --record-truth is for a simulated rig (only a simulation knows its truth), "
                         "not a replay");
    if (!(s.rig.speed > 0)) throw UsageError("smasense-cli run: --speed must be > 0");
    ModelAdjust& d = s.rig.plantDeviation;
    d.hScale = ap.number("wire-h-scale");
    d.cvScale = ap.number("wire-cv-scale");
    d.dTtr_C = ap.number("wire-T-shift");
    d.Rseries_ohm = ap.number("wire-r-series");
    d.stiffScale = ap.number("wire-stiffness-scale");
    if (!isNoDeviation(d) && s.rig.kind != app::RigChoice::Kind::Simulated)
        throw UsageError("smasense-cli run: --wire-* options are for --rig simulated (a rig file has its \"simulation\" section)");
    if (const auto e = validateDeviation(d); !e.empty()) throw UsageError("smasense-cli run: simulated wire: " + e.front());
    s.waveform = loadWaveform(ap.get("waveform"));
    s.filter.name = ap.get("filter");
    s.filter.settings.q = ap.number("q");
    s.filter.settings.r = ap.number("r");
    s.filter.settings.regenerateSigmaPoints = ap.isSet("regenerate-sigma");
    s.paramsSpec = ap.get("params");
    s.params = loadParams(s.paramsSpec);
    s.system = systemOption(ap, "smasense-cli run");
    s.outPath = ap.get("out");
    s.control = controlFrom(ap, s);
    return s;
}

void declareRunOptions(ArgParser& ap) {
    for (const app::SessionOption& o : app::kSessionOptions) {
        if (o.cliDefault) ap.option(o.name, o.valueName, o.help, o.cliDefault);
        else ap.option(o.name, o.valueName, o.help);
    }
    ap.required("out", "rec.csv", "recording to write");
    ap.flag("as-fast-as-possible", "simulated rig: no real-time pacing");
    ap.flag("record-truth", "simulated rig (built-in or a rig file with a simulated DAQ): record the plant's truth columns (T_true_C, sigma_true_MPa, xi_true, "
                            "xiS_true, R_true_ohm, delta_true_mm) so `estimate` can score the recording");
    ap.flag("regenerate-sigma", "ukf: regenerate sigma points for the measurement update");
    ap.flag("quiet", "no progress lines");
}

// SIGINT / SIGTERM / SIGHUP: the first stops the session (0 V first), a second is an emergency
// stop; an exception anywhere is an emergency stop too. lastSignal / crashed tell the exit code.
void connectStopPaths(app::StopSignals& stopSignals, app::GuardedApplication<QCoreApplication>& qapp,
                      app::SessionController& session, int& lastSignal, bool& crashed) {
    QObject::connect(&stopSignals, &app::StopSignals::received, &session, [&session, &lastSignal](int sig, int count) {
        lastSignal = sig;
        const char* what = app::StopSignals::name(sig);
        if (count == 1) {
            std::cerr << "smasense-cli run: " << what << ": stopping (output to 0 V first)\n";
            session.addEvent(QStringLiteral("stop requested by %1").arg(QString::fromLatin1(what)));
            session.stop();
        } else {
            std::cerr << "smasense-cli run: " << what << " again: emergency stop\n";
            session.emergencyStop();
        }
    });
    qapp.onException([&session, &crashed](const std::string& what) {
        crashed = true;
        std::cerr << "smasense-cli run: internal error: " << what << ": emergency stop (output to 0 V)\n";
        session.addEvent(QStringLiteral("internal error: %1").arg(QString::fromStdString(what)));
        session.emergencyStop();
    });
}

// The session's messages and device faults on stderr, and a progress line every second.
void connectReporting(app::SessionController& session, QTimer& progress, bool quiet) {
    QObject::connect(&session, &app::SessionController::message, [quiet](const QString& m) {
        if (!quiet) std::cerr << m.toStdString() << "\n";
    });
    QObject::connect(&session, &app::SessionController::deviceFault, [](const dev::DeviceFault& f) {
        std::cerr << "device fault: " << f.describe().toStdString() << "\n";
    });
    QObject::connect(&progress, &QTimer::timeout, [&session, quiet] {
        if (quiet) return;
        const auto& st = session.stats();
        std::fprintf(stderr, "t %7.2f / %.2f s  V %5.2f V  %6.1f Hz  filter %.1f us/step  NIS %s  gaps %llu\n",
                     session.waveformTime_s(), session.duration_s(), st.applied_V, st.deviceRate_Hz, st.us_per_step,
                     app::toString(st.nis), static_cast<unsigned long long>(st.seqGaps));
    });
    progress.start(1000);
}

// The end of the run: the summary on stdout, the exit code (device fault 3, a signal 128 + it).
void connectFinish(app::SessionController& session, QCoreApplication& qapp, const int& lastSignal,
                   const bool& crashed, int& exitCode) {
    QObject::connect(&session, &app::SessionController::finished,
                     [&session, &qapp, &lastSignal, &crashed, &exitCode](bool ok, const QString& reason) {
        if (!ok) {
            if (auto f = session.lastFault(); f && session.state() == app::SessionState::Faulted)
                std::cerr << "error: " << f->describe().toStdString() << "; heating output set to 0 V\n";
            else
                std::cerr << "error: " << reason.toStdString() << "\n";
            exitCode = kRuntimeError;
        } else if (lastSignal != 0) {
            exitCode = 128 + lastSignal; // an interrupted run is not a success (shell convention)
        }
        const auto& st = session.stats();
        std::cout << "recording: " << session.recordingPath().toStdString() << " (" << st.rows << " rows)\n"
                  << "session:   " << session.sessionJsonPath().toStdString() << "\n"
                  << "samples " << st.samples << ", filtered " << st.filtered << ", lost " << st.seqGaps
                  << ", mean NIS " << fixed(st.nisMean, 3) << ", filter " << fixed(st.us_per_step, 2) << " us/step\n";
        if (crashed) exitCode = kRuntimeError;
        qapp.quit();
    });
}

} // namespace

int runCommand(const Args& args) {
    ArgParser ap("smasense-cli run",
                 "Runs a live experiment without the GUI: connects to the rig, plays the waveform into\n"
                 "it, runs the filter on the streamed samples and records the measured channels and the\n"
                 "estimates (T_est_C, sigma_est_MPa, xi_est, xiS_est, delta_est_mm, delta_sd_mm, R_pred_ohm,\n"
                 "innov_ohm, nis_1, P_T_C2, P_sigma_MPa2). The heating output is left at 0 V on every exit: the end\n"
                 "of the waveform, Ctrl-C / SIGTERM / SIGHUP, and any device fault (exit status 3, with the device\n"
                 "and the time). The recording's last row shows the commanded 0 V; next to it,\n"
                 "<out>.session.json holds the parameter set, waveform, filter and rig settings.\n"
                 "With --control displacement --setpoint W the rig's I/O thread runs a closed loop on the\n"
                 "displacement instead of the waveform (docs/control.md; columns delta_ref_mm, u_ctrl_V, ctrl_mode).");
    declareRunOptions(ap);
    if (!ap.parse(args)) return kOk;  // --out is required (parse names it)

    app::SessionSettings settings;
    try {
        settings = settingsFrom(ap);
    } catch (const UsageError&) {
        throw;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return kInputError;
    }

    int argc = 1;
    char name[] = "smasense-cli";
    char* argv[] = {name, nullptr};
    app::GuardedApplication<QCoreApplication> qapp(argc, argv);
    app::SessionController session;
    const QStringList problems = session.configure(settings);
    if (!problems.isEmpty()) {
        for (const QString& p : problems) std::cerr << "error: " << p.toStdString() << "\n";
        return kInputError;
    }
    app::StopSignals stopSignals;
    if (!stopSignals.install()) {
        std::perror("smasense-cli run: signal pipe");
        return kRuntimeError;
    }
    int lastSignal = 0, exitCode = kOk;
    bool crashed = false;
    connectStopPaths(stopSignals, qapp, session, lastSignal, crashed);
    QTimer progress;
    connectReporting(session, progress, ap.isSet("quiet"));
    connectFinish(session, qapp, lastSignal, crashed, exitCode);
    QTimer::singleShot(0, &session, &app::SessionController::start);
    qapp.exec();
    return exitCode;
}

} // namespace sma::cli
