#include "app/gui/scripted_run.h"

#include <QApplication>
#include <QFileInfo>
#include <QPixmap>
#include <QTimer>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "app/gui/analysis_panel.h"
#include "app/gui/live_views.h"
#include "app/gui/main_window.h"
#include "app/gui/state_views.h"
#include "app/session/rig_files.h"
#include "control/control_gains.h"
#include "control/setpoint_profile.h"
#include "waveform/waveform_loader.h"

namespace sma::gui {

ScriptedRun::ScriptedRun(MainWindow* window, const CommandLine& options) : QObject(window), window_(window), options_(options) {}

bool ScriptedRun::apply() {
    try {
        if (!options_.sessionFile.isEmpty()) {
            QString err;
            if (!window_->openSession(options_.sessionFile, &err)) throw std::runtime_error(err.toStdString());
        }
        QStringList problems;
        app::SessionSettings s = window_->session()->settings();
        if (auto cur = window_->collectSettings(&problems)) s = *cur;
        if (!options_.rig.isEmpty()) {
            s.rig.kind = options_.rig == QLatin1String("simulated") ? app::RigChoice::Kind::Simulated
                         : options_.rig.endsWith(QLatin1String(".csv")) ? app::RigChoice::Kind::Replay
                                                                   : app::RigChoice::Kind::RigFile;
            if (s.rig.kind == app::RigChoice::Kind::RigFile) s.rig.rigFile = app::resolveRigFile(options_.rig.toStdString());
            if (s.rig.kind == app::RigChoice::Kind::Replay) s.rig.replayFile = options_.rig.toStdString();
        }
        if (!options_.daqPort.isEmpty()) s.rig.daqPort = options_.daqPort.toStdString();
        if (!options_.psuPort.isEmpty()) s.rig.psuPort = options_.psuPort.toStdString();
        if (options_.speed) s.rig.speed = *options_.speed;
        ModelAdjust& wire = s.rig.plantDeviation;
        for (auto [opt, target] : {std::pair{&options_.wireH, &wire.hScale}, {&options_.wireCv, &wire.cvScale}, {&options_.wireDT, &wire.dTtr_C},
                                   {&options_.wireRs, &wire.Rseries_ohm}, {&options_.wireK, &wire.stiffScale}})
            if (*opt) *target = **opt;
        // Checked here, before the Rig tab's spin boxes would clamp an impossible value silently.
        if (const auto e = validateDeviation(wire); !e.empty()) throw std::runtime_error("simulated wire: " + e.front());
        if (!options_.waveform.isEmpty()) s.waveform = loadWaveform(options_.waveform.toStdString());
        // --analyze takes a comma-separated list; a run takes one filter.
        if (!options_.filter.isEmpty() && !options_.filter.contains(QLatin1Char(','))) s.filter.name = options_.filter.toStdString();
        if (options_.q) s.filter.settings.q = *options_.q;
        if (options_.r) s.filter.settings.r = *options_.r;
        if (!options_.params.isEmpty()) {
            s.paramsSpec = options_.params.toStdString();
            s.params = loadParams(s.paramsSpec);
            // Name the file: the editor's later message ("parameter set: material.Mf_C ...") would not.
            try {
                s.params.validateOrThrow();
            } catch (const std::invalid_argument& e) {
                throw std::runtime_error("--params " + s.paramsSpec + ": " + e.what());
            }
        }
        if (!options_.system.isEmpty()) s.system = parseSystemKind(options_.system.toStdString());
        if (!options_.sessionDir.isEmpty()) s.sessionDir = options_.sessionDir.toStdString();
        if (options_.control) applyControl(s.control);
        window_->applySettings(s);
        if (options_.dark) {
            ui::PlotAppearance a = window_->appearance();
            a.dark = true;
            window_->setAppearance(a);
        }
        return true;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "smasense: %s\n", e.what());
        return false;
    }
}

// --control displacement [--setpoint W] [--feedback F] [--gains FILE] into the Control tab's choice;
// a set-point or gains file that does not load, or a feedback that is no filter, names itself.
void ScriptedRun::applyControl(app::ControlChoice& c) const {
    // A loader's error with the option and the value it was given in front.
    auto load = [](const char* option, const std::string& value, auto loader) {
        try {
            return loader(value);
        } catch (const std::exception& e) {
            throw std::runtime_error(std::string(option) + " " + value + ": " + e.what());
        }
    };
    c.enabled = true;
    if (!options_.setpoint.isEmpty()) {
        c.setpointSpec = options_.setpoint.toStdString();
        c.setpoint = load("--setpoint", c.setpointSpec, [](const std::string& v) { return ctrl::loadSetpoint(v); });
    }
    if (!options_.feedback.isEmpty()) c.feedback = options_.feedback.toStdString();
    if (!options_.gains.isEmpty()) {
        c.gainsFile = options_.gains.toStdString();
        c.gains = load("--gains", c.gainsFile, [](const std::string& v) { return ctrl::loadGains(v); });
    }
    if (const auto p = c.problems(); !p.empty()) throw std::runtime_error(p.front());
}

void ScriptedRun::begin() {
    auto* session = window_->session();
    connect(session, &app::SessionController::progress, this, [this](double t, double) {
        if (std::isfinite(options_.testThrowAt_s) && t >= options_.testThrowAt_s) {
            options_.testThrowAt_s = NAN;
            throw std::runtime_error("--test-throw-at: thrown at run time " + std::to_string(t) + " s");
        }
        if (!shotTaken_ && !options_.screenshot.isEmpty() && std::isfinite(options_.screenshotAt_s) && t >= options_.screenshotAt_s)
            takeScreenshot();
    });
    connect(session, &app::SessionController::stateChanged, this, [this](app::SessionState st) {
        if (st == app::SessionState::Running) started_ = true;
    });
    connect(session, &app::SessionController::finished, this, [this](bool ok, const QString& reason) {
        ended_ = true;
        if (!ok) std::fprintf(stderr, "smasense: %s: %s\n", started_ ? "run ended" : "run did not start", qPrintable(reason));
        exitCode_ = ok || reason == QLatin1String("operator stop") ? 0 : 3;
        // One more frame so the views show the end, then the screenshot and the exit.
        QTimer::singleShot(150, this, [this] {
            if (!shotTaken_ && !options_.screenshot.isEmpty()) takeScreenshot();
            if (options_.quitAtEnd) finish(exitCode_);
        });
    });
    if (!options_.analyze.isEmpty()) {
        window_->openAnalysis(options_.analyze);
        AnalysisPanel* panel = window_->analysisPanel();
        if (!options_.filter.isEmpty()) panel->setFilters(options_.filter.split(QLatin1Char(',')));
        // The filters' set, system, q and r as `smasense-cli estimate` takes them (unset: the recording's).
        if (!options_.params.isEmpty()) panel->setParamsSpec(options_.params);
        app::AnalysisOverrides o;
        if (!options_.system.isEmpty()) o.system = parseSystemKind(options_.system.toStdString());
        o.q = options_.q;
        o.r = options_.r;
        panel->setOverrides(o);
        connect(window_->analysisPanel(), &AnalysisPanel::finished, this, [this](bool cancelled, const QString& error) {
            if (!error.isEmpty()) std::fprintf(stderr, "smasense: analysis: %s\n", qPrintable(error));
            QTimer::singleShot(150, this, [this, cancelled, error] {
                if (!shotTaken_ && !options_.screenshot.isEmpty()) takeScreenshot();
                if (options_.quitAtEnd) finish(error.isEmpty() && !cancelled ? 0 : 1);
            });
        });
        QTimer::singleShot(300, window_->analysisPanel(), &AnalysisPanel::run);
    }
    if (options_.start) {
        QTimer::singleShot(300, this, [this] {
            const QString err = window_->startRun();
            if (!err.isEmpty()) {
                std::fprintf(stderr, "smasense: %s\n", qPrintable(err));
                if (options_.quitAtEnd) finish(1);
            }
        });
    } else if (options_.analyze.isEmpty() && (!options_.screenshot.isEmpty() || options_.quitAtEnd)) {
        QTimer::singleShot(800, this, [this] {
            if (!options_.screenshot.isEmpty()) takeScreenshot();
            if (options_.quitAtEnd) finish(0);
        });
    }
}

void ScriptedRun::takeScreenshot() {
    shotTaken_ = true;
    if (!options_.screenshotView.isEmpty()) window_->showView(options_.screenshotView);
    // Screenshots are smooth whatever the live views do.
    const ui::PlotAppearance live = window_->appearance();
    ui::PlotAppearance smooth = live;
    smooth.antialias = true;
    window_->setAppearance(smooth);
    QApplication::processEvents();
    window_->liveViews()->refresh();
    window_->stateViews()->refresh();
    QApplication::processEvents();
    QWidget* target = options_.screenshotCrop && window_->viewWidget(options_.screenshotView) ? window_->viewWidget(options_.screenshotView)
                                                                              : static_cast<QWidget*>(window_);
    const QPixmap pm = target->grab();
    window_->setAppearance(live);
    if (pm.save(options_.screenshot, "PNG"))
        std::fprintf(stderr, "smasense: screenshot %s (%dx%d) at run time %.2f s\n", qPrintable(options_.screenshot), pm.width(),
                     pm.height(), window_->session()->waveformTime_s());
    else
        std::fprintf(stderr, "smasense: %s: cannot write the screenshot\n", qPrintable(options_.screenshot));
}

void ScriptedRun::finish(int code) {
    // The last window's close would quit() with 0, possibly after exit(code): keep our status.
    QApplication::setQuitOnLastWindowClosed(false);
    window_->close();
    QApplication::exit(code);
}

} // namespace sma::gui
