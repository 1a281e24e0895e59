// The main window on real screens: it fits 1366x768 (every control, E-STOP and the status bar
// on screen, the plots at a usable height) and 1920x1080; Esc is an E-STOP only during a run in
// the main window; an idle rig never reports one; empty docks do not come back at start; the
// last choices do. Screenshots go to $SMA_SCREENSHOT_DIR when it is set (to look at them).
#include <gtest/gtest.h>

#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QPointer>
#include <QImage>
#include <QMessageBox>
#include <QProcess>
#include <QPushButton>
#include <QScreen>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QToolBar>

#include "app/gui/analysis_panel.h"
#include "app/gui/devices_panel.h"
#include "app/gui/live_views.h"
#include "app/gui/main_window.h"
#include "app/gui/run_toolbar.h"
#include "app/gui/status_bar_message.h"
#include "widgets/editors/waveform_designer.h"
#include "session_test_support.h"
#include "waveform/waveform_loader.h"
#include "widgets/plot/time_series_plot.h"

using sma::gui::MainWindow;

namespace {

QString shotDir(const QTemporaryDir& tmp) {
    const QString d = qEnvironmentVariable("SMA_SCREENSHOT_DIR");
    return d.isEmpty() ? tmp.path() : d;
}

// w's child is inside the window and shown.
bool onScreen(const QWidget* w, const QWidget* child) {
    if (!child || !child->isVisible()) return false;
    const QRect r(child->mapTo(w, QPoint(0, 0)), child->size());
    return QRect(QPoint(0, 0), w->size()).contains(r);
}

void expectEverythingOnScreen(MainWindow* w, const QString& what) {
    SCOPED_TRACE(what.toStdString());
    EXPECT_TRUE(onScreen(w, w->toolbar()->estopButton()));
    EXPECT_TRUE(onScreen(w, w->statusBar()));
    auto* bar = w->toolbar();
    for (QAction* a : {bar->startAction(), bar->pauseAction(), bar->stopAction(), bar->markAction()})
        EXPECT_TRUE(onScreen(w, bar->widgetForAction(a))) << a->text().toStdString();
    for (auto* p : w->liveViews()->plots()) {
        EXPECT_TRUE(onScreen(w, p)) << p->title().toStdString();
        EXPECT_GE(p->height(), 160) << p->title().toStdString(); // ticks and legend readable
        EXPECT_GE(p->chart()->plotArea().height(), 60) << p->title().toStdString(); // and room for the curves
    }
    EXPECT_TRUE(onScreen(w, w->viewWidget("rig")));
    EXPECT_TRUE(onScreen(w, w->viewWidget("phase")));
}

struct Window {
    QTemporaryDir dir;
    std::unique_ptr<MainWindow> w;
    explicit Window(QSize screen = {1920, 1080}) { make(screen); }
    void make(QSize screen) {
        w = std::make_unique<MainWindow>(dir.filePath("prefs.ini"));
        w->resize(MainWindow::fittedSize(QRect(QPoint(0, 0), screen), w->minimumSizeHint()));
        w->show();
        w->activateWindow();
        EXPECT_TRUE(QTest::qWaitForWindowActive(w.get()));
        sma::test::waitFor([] { return false; }, 300); // the first layout
    }
    bool waitForEnd(int ms = 90000) {
        bool done = false;
        QObject::connect(w->session(), &sma::app::SessionController::finished, [&done](bool, const QString&) { done = true; });
        return sma::test::waitFor([&] { return done; }, ms);
    }
};

} // namespace

TEST(ScreenFit, TheWindowFitsALaptopScreenAndAFullHdOneWithEveryControlOnScreen) {
    for (const QSize screen : {QSize(1366, 768), QSize(1920, 1080)}) {
        Window win(screen);
        MainWindow* w = win.w.get();
        const QString name = QStringLiteral("main-%1x%2").arg(screen.width()).arg(screen.height());
        EXPECT_LE(w->width(), screen.width()) << name.toStdString();
        EXPECT_LE(w->height(), screen.height() - 40) << name.toStdString(); // the frame's room
        expectEverythingOnScreen(w, name);
        EXPECT_TRUE(w->grab().save(QDir(shotDir(win.dir)).filePath(name + ".png")));

        // The offline analysis never squeezes the plots below their usable height nor grows the
        // window off the screen: docked below them where there is room, else a window of its own.
        w->openAnalysis(QString());
        sma::test::waitFor([] { return false; }, 300);
        EXPECT_GE(w->liveViews()->height(), MainWindow::kMinPlotsHeight) << name.toStdString();
        EXPECT_LE(w->height(), screen.height() - 40) << name.toStdString();
        auto* dock = qobject_cast<QDockWidget*>(w->viewWidget("analysis"));
        ASSERT_TRUE(dock);
        if (screen.height() < 900) { // no room below the views
            EXPECT_TRUE(dock->isFloating()) << name.toStdString();
        }
        if (dock->isFloating()) {
            // On the screen it opens on (here the test platform's own).
            EXPECT_TRUE(dock->screen()->availableGeometry().contains(dock->frameGeometry())) << name.toStdString();
            EXPECT_GE(dock->height(), MainWindow::kMinAnalysisHeight);
            EXPECT_TRUE(dock->grab().save(QDir(shotDir(win.dir)).filePath(name + "-analysis-window.png")));
        } else {
            EXPECT_TRUE(onScreen(w, w->analysisPanel()));
            EXPECT_GE(dock->height(), MainWindow::kMinAnalysisHeight);
        }
        expectEverythingOnScreen(w, name + " with the analysis");
        EXPECT_TRUE(w->grab().save(QDir(shotDir(win.dir)).filePath(name + "-analysis.png")));
    }
}

TEST(ScreenFit, TheSizeFollowsTheScreenUpTo1800x1050AndNeverBelowTheLayoutsMinimum) {
    EXPECT_EQ(MainWindow::fittedSize(QRect(0, 0, 2560, 1440), QSize(900, 600)), QSize(1800, 1050));
    EXPECT_EQ(MainWindow::fittedSize(QRect(0, 0, 1366, 768), QSize(900, 600)), QSize(1350, 728));
    EXPECT_EQ(MainWindow::fittedSize(QRect(0, 0, 800, 600), QSize(900, 600)), QSize(900, 600));
    Window win({1366, 768});
    const QSize min = win.w->minimumSizeHint();
    EXPECT_LE(min.width(), 1350);
    EXPECT_LE(min.height(), 728);
}

TEST(ScreenFit, EscapeIsAnEmergencyStopOnlyDuringARunAndADialogsEscapeClosesTheDialog) {
    Window win;
    MainWindow* w = win.w.get();
    w->applySettings(sma::test::fastSimulatedRun(win.dir.filePath("sessions"), 5.0, 30.0));
    // Idle: Esc and the red button do nothing visible, log nothing.
    QTest::keyClick(w, Qt::Key_Escape);
    QTest::mouseClick(w->toolbar()->estopButton(), Qt::LeftButton);
    EXPECT_EQ(w->session()->state(), sma::app::SessionState::Idle);
    EXPECT_EQ(w->statusMessage()->fullText().indexOf("EMERGENCY", 0, Qt::CaseInsensitive), -1) << w->statusMessage()->fullText().toStdString();

    ASSERT_EQ(w->startRun(), QString());
    ASSERT_TRUE(sma::test::waitFor([&] { return w->session()->stats().applied_V > 2.0; }));
    // A dialog's Esc closes the dialog; the run goes on.
    auto* box = new QMessageBox(QMessageBox::Information, "note", "a dialog", QMessageBox::Ok | QMessageBox::Cancel, w);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
    box->activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(box));
    QPointer<QMessageBox> guard(box);
    QTest::keyClick(box, Qt::Key_Escape);
    ASSERT_TRUE(sma::test::waitFor([&] { return guard.isNull() || !guard->isVisible(); }, 5000));
    sma::test::waitFor([] { return false; }, 200);
    EXPECT_TRUE(w->session()->isActive());
    EXPECT_EQ(w->session()->state(), sma::app::SessionState::Running);

    // In the main window, during the run: E-STOP.
    w->activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(w));
    QString reason;
    QObject::connect(w->session(), &sma::app::SessionController::finished, [&reason](bool, const QString& r) { reason = r; });
    QTest::keyClick(w, Qt::Key_Escape);
    ASSERT_TRUE(win.waitForEnd());
    EXPECT_EQ(reason, "emergency stop");

    // Finished: Esc does nothing, the button zeroes the rig silently; nothing in the recording or the status.
    w->showStatus(QString(), 0);
    const QString devicesBefore = w->devicesPanel()->statusText();
    QTest::keyClick(w, Qt::Key_Escape);
    QTest::mouseClick(w->toolbar()->estopButton(), Qt::LeftButton);
    sma::test::waitFor([] { return false; }, 200);
    EXPECT_EQ(w->statusMessage()->fullText().indexOf("emergency", 0, Qt::CaseInsensitive), -1) << w->statusMessage()->fullText().toStdString();
    EXPECT_EQ(w->devicesPanel()->statusText(), devicesBefore);
}

TEST(ScreenFit, TheLastChoicesComeBackAtStartAndEmptyDocksDoNot) {
    QTemporaryDir dir;
    const QString prefs = dir.filePath("prefs.ini");
    sma::app::SessionSettings s = sma::test::fastSimulatedRun(dir.filePath("sessions"));
    {
        MainWindow a(prefs);
        a.show();
        s = *a.collectSettings();
        s.waveform = sma::builtinWaveform("square-5s");
        s.filter.name = "ekf-explicit";
        s.filter.settings.q = 2e-7;
        s.params = sma::loadParams("thesis-table-6.1");
        s.paramsSpec = "thesis-table-6.1";
        s.rig.kind = sma::app::RigChoice::Kind::RigFile;
        s.rig.rigFile = std::string(SMA_RESOURCE_DIR) + "/rigs/thesis-arduino.json";
        s.rig.daqPort = "/dev/ttyFAKE0";
        s.rig.psuPort = "/dev/ttyFAKE1";
        a.applySettings(s);
        a.openAnalysis(QString());
        a.showView("replay");
        a.close();
    }
    MainWindow b(prefs);
    b.show();
    sma::test::waitFor([] { return false; }, 200);
    const auto got = b.collectSettings();
    ASSERT_TRUE(got);
    EXPECT_EQ(got->waveform.name(), "square-5s");
    EXPECT_EQ(got->filter.name, "ekf-explicit");
    EXPECT_DOUBLE_EQ(got->filter.settings.q, 2e-7);
    EXPECT_EQ(got->paramsSpec, "thesis-table-6.1");
    EXPECT_EQ(got->params.name, s.params.name);
    EXPECT_EQ(got->rig.kind, sma::app::RigChoice::Kind::RigFile);
    EXPECT_EQ(got->rig.rigFile, s.rig.rigFile);
    EXPECT_EQ(got->rig.daqPort, "/dev/ttyFAKE0");
    EXPECT_EQ(got->rig.psuPort, "/dev/ttyFAKE1");
    EXPECT_FALSE(b.viewWidget("analysis")->isVisible());
    EXPECT_FALSE(b.viewWidget("replay")->isVisible());
    EXPECT_TRUE(b.viewWidget("rig")->isVisible());
}

TEST(ScreenFit, TheGuiOnALaptopSizedScreenSavesAScreenshotThatFitsIt) {
    // smasense itself on an offscreen 1366x768 screen (the platform's configuration file).
    QTemporaryDir dir;
    const QString config = dir.filePath("screen.json");
    {
        QFile f(config);
        ASSERT_TRUE(f.open(QIODevice::WriteOnly));
        f.write(R"({"screens": [{"name": "laptop", "x": 0, "y": 0, "width": 1366, "height": 768, "logicalDpi": 96, "dpr": 1}]})");
    }
    const QString shot = QDir(shotDir(dir)).filePath("smasense-1366x768.png");
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("QT_QPA_PLATFORM", "offscreen:configfile=" + config);
    env.insert("XDG_CONFIG_HOME", dir.filePath("config")); // own preferences
    p.setProcessEnvironment(env);
    p.start(QStringLiteral(SMA_GUI_PATH), {"--screenshot", shot, "--quit-at-end", "--session-dir", dir.filePath("s")});
    ASSERT_TRUE(p.waitForFinished(60000));
    EXPECT_EQ(p.exitCode(), 0) << p.readAllStandardError().toStdString();
    const QImage img(shot);
    ASSERT_FALSE(img.isNull());
    EXPECT_LE(img.width(), 1366);
    EXPECT_LE(img.height(), 768);
    EXPECT_GE(img.width(), 1200); // it uses the screen
}
#include <iostream>
TEST(ScreenFitDebug, Widths) {
    Window win({1366, 768});
    for (QWidget* top : {static_cast<QWidget*>(win.w->devicesPanel()), static_cast<QWidget*>(win.w->findChild<sma::ui::WaveformDesigner*>())})
    for (QWidget* c : top->findChildren<QWidget*>())
        if (c->isVisibleTo(top) && c->minimumSizeHint().width() > 200)
            std::cerr << c->metaObject()->className() << " " << c->objectName().toStdString() << " " << c->minimumSizeHint().width() << " sh " << c->sizeHint().width() << "\n";
}
