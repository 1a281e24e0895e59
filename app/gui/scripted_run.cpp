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
#include "waveform/waveform_loader.h"

namespace sma::gui {

ScriptedRun::ScriptedRun(MainWindow* window, const CommandLine& options) : QObject(window), w_(window), o_(options) {}

bool ScriptedRun::apply() {
    try {
        if (!o_.sessionFile.isEmpty()) {
            QString err;
            if (!w_->openSession(o_.sessionFile, &err)) throw std::runtime_error(err.toStdString());
        }
        QStringList problems;
        app::SessionSettings s = w_->session()->settings();
        if (auto cur = w_->collectSettings(&problems)) s = *cur;
        if (!o_.rig.isEmpty()) {
            s.rig.kind = o_.rig == QLatin1String("simulated") ? app::RigChoice::Kind::Simulated
                         : o_.rig.endsWith(QLatin1String(".csv")) ? app::RigChoice::Kind::Replay
                                                                   : app::RigChoice::Kind::RigFile;
            if (s.rig.kind == app::RigChoice::Kind::RigFile) s.rig.rigFile = o_.rig.toStdString();
            if (s.rig.kind == app::RigChoice::Kind::Replay) s.rig.replayFile = o_.rig.toStdString();
        }
        if (!o_.daqPort.isEmpty()) s.rig.daqPort = o_.daqPort.toStdString();
        if (!o_.psuPort.isEmpty()) s.rig.psuPort = o_.psuPort.toStdString();
        if (o_.speed) s.rig.speed = *o_.speed;
        ModelAdjust& wire = s.rig.plantDeviation;
        for (auto [opt, target] : {std::pair{&o_.wireH, &wire.hScale}, {&o_.wireCv, &wire.cvScale}, {&o_.wireDT, &wire.dTtr_C},
                                   {&o_.wireRs, &wire.Rseries_ohm}, {&o_.wireK, &wire.stiffScale}})
            if (*opt) *target = **opt;
        // Checked here, before the Rig tab's spin boxes would clamp an impossible value silently.
        if (const auto e = validateDeviation(wire); !e.empty()) throw std::runtime_error("simulated wire: " + e.front());
        if (!o_.waveform.isEmpty()) s.waveform = loadWaveform(o_.waveform.toStdString());
        // --analyze takes a comma-separated list; a run takes one filter.
        if (!o_.filter.isEmpty() && !o_.filter.contains(QLatin1Char(','))) s.filter.name = o_.filter.toStdString();
        if (o_.q) s.filter.settings.q = *o_.q;
        if (o_.r) s.filter.settings.r = *o_.r;
        if (!o_.params.isEmpty()) {
            s.paramsSpec = o_.params.toStdString();
            s.params = loadParams(s.paramsSpec);
            // Name the file: the editor's later message ("parameter set: material.Mf_C ...") would not.
            try {
                s.params.validateOrThrow();
            } catch (const std::invalid_argument& e) {
                throw std::runtime_error("--params " + s.paramsSpec + ": " + e.what());
            }
        }
        if (!o_.system.isEmpty()) s.system = parseSystemKind(o_.system.toStdString());
        if (!o_.sessionDir.isEmpty()) s.sessionDir = o_.sessionDir.toStdString();
        w_->applySettings(s);
        if (o_.dark) {
            ui::PlotAppearance a = w_->appearance();
            a.dark = true;
            w_->setAppearance(a);
        }
        return true;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "smasense: %s\n", e.what());
        return false;
    }
}

void ScriptedRun::begin() {
    auto* session = w_->session();
    connect(session, &app::SessionController::progress, this, [this](double t, double) {
        if (std::isfinite(o_.testThrowAt_s) && t >= o_.testThrowAt_s) {
            o_.testThrowAt_s = NAN;
            throw std::runtime_error("--test-throw-at: thrown at run time " + std::to_string(t) + " s");
        }
        if (!shotTaken_ && !o_.screenshot.isEmpty() && std::isfinite(o_.screenshotAt_s) && t >= o_.screenshotAt_s)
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
            if (!shotTaken_ && !o_.screenshot.isEmpty()) takeScreenshot();
            if (o_.quitAtEnd) finish(exitCode_);
        });
    });
    if (!o_.analyze.isEmpty()) {
        w_->openAnalysis(o_.analyze);
        if (!o_.filter.isEmpty()) w_->analysisPanel()->setFilters(o_.filter.split(QLatin1Char(',')));
        connect(w_->analysisPanel(), &AnalysisPanel::finished, this, [this](bool cancelled, const QString& error) {
            if (!error.isEmpty()) std::fprintf(stderr, "smasense: analysis: %s\n", qPrintable(error));
            QTimer::singleShot(150, this, [this, cancelled, error] {
                if (!shotTaken_ && !o_.screenshot.isEmpty()) takeScreenshot();
                if (o_.quitAtEnd) finish(error.isEmpty() && !cancelled ? 0 : 1);
            });
        });
        QTimer::singleShot(300, w_->analysisPanel(), &AnalysisPanel::run);
    }
    if (o_.start) {
        QTimer::singleShot(300, this, [this] {
            const QString err = w_->startRun();
            if (!err.isEmpty()) {
                std::fprintf(stderr, "smasense: %s\n", qPrintable(err));
                if (o_.quitAtEnd) finish(1);
            }
        });
    } else if (o_.analyze.isEmpty() && (!o_.screenshot.isEmpty() || o_.quitAtEnd)) {
        QTimer::singleShot(800, this, [this] {
            if (!o_.screenshot.isEmpty()) takeScreenshot();
            if (o_.quitAtEnd) finish(0);
        });
    }
}

void ScriptedRun::takeScreenshot() {
    shotTaken_ = true;
    if (!o_.screenshotView.isEmpty()) w_->showView(o_.screenshotView);
    // Screenshots are smooth whatever the live views do.
    const ui::PlotAppearance live = w_->appearance();
    ui::PlotAppearance smooth = live;
    smooth.antialias = true;
    w_->setAppearance(smooth);
    QApplication::processEvents();
    w_->liveViews()->refresh();
    w_->stateViews()->refresh();
    QApplication::processEvents();
    QWidget* target = o_.screenshotCrop && w_->viewWidget(o_.screenshotView) ? w_->viewWidget(o_.screenshotView)
                                                                              : static_cast<QWidget*>(w_);
    const QPixmap pm = target->grab();
    w_->setAppearance(live);
    if (pm.save(o_.screenshot, "PNG"))
        std::fprintf(stderr, "smasense: screenshot %s (%dx%d) at run time %.2f s\n", qPrintable(o_.screenshot), pm.width(),
                     pm.height(), w_->session()->waveformTime_s());
    else
        std::fprintf(stderr, "smasense: %s: cannot write the screenshot\n", qPrintable(o_.screenshot));
}

void ScriptedRun::finish(int code) {
    // The last window's close would quit() with 0, possibly after exit(code): keep our status.
    QApplication::setQuitOnLastWindowClosed(false);
    w_->close();
    QApplication::exit(code);
}

} // namespace sma::gui
