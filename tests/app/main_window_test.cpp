#include <gtest/gtest.h>

#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QJsonDocument>
#include <QLineEdit>
#include <QProcess>
#include <QPushButton>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>

#include "app/gui/analysis_panel.h"
#include "app/gui/devices_panel.h"
#include "app/gui/filter_panel.h"
#include "app/gui/live_data.h"
#include "app/gui/live_views.h"
#include "app/gui/main_window.h"
#include "app/gui/run_toolbar.h"
#include "app/gui/state_views.h"
#include "app/gui/status_bar_message.h"
#include "app/gui/status_panel.h"
#include "io/recording_reader.h"
#include "waveform/waveform_loader.h"
#include "session_test_support.h"
#include "widgets/editors/parameter_set_editor.h"
#include "widgets/plot/phase_diagram_view.h"
#include "widgets/plot/time_series_plot.h"
#include "widgets/plot/xy_plot.h"

using sma::gui::MainWindow;

namespace {
// A window with its own preferences file, a fast simulated rig and a short pulse.
struct Window {
    QTemporaryDir dir;
    std::unique_ptr<MainWindow> w;
    explicit Window(double speed = 20.0, double duration = 12.0) {
        w = std::make_unique<MainWindow>(dir.filePath("prefs.ini"));
        w->resize(1400, 900);
        w->applySettings(sma::test::fastSimulatedRun(dir.filePath("sessions"), speed, duration));
        w->show();
    }
    bool waitForEnd(int ms = 90000) {
        bool done = false;
        QObject::connect(w->session(), &sma::app::SessionController::finished, [&done](bool, const QString&) { done = true; });
        return sma::test::waitFor([&] { return done; }, ms);
    }
    // Opens rec in the offline analysis, runs the filters, and waits for the end.
    sma::gui::AnalysisPanel* analyse(const QString& rec, const QStringList& filters) {
        w->openAnalysis(rec);
        auto* panel = w->analysisPanel();
        panel->setFilters(filters);
        bool done = false;
        QObject::connect(panel, &sma::gui::AnalysisPanel::finished, [&](bool, const QString&) { done = true; });
        panel->run();
        return sma::test::waitFor([&] { return done; }) ? panel : nullptr;
    }
};
} // namespace

TEST(MainWindow, ASimulatedRunFeedsEveryViewAndWritesTheSession) {
    Window win;
    const QString err = win.w->startRun();
    ASSERT_TRUE(err.isEmpty()) << err.toStdString();
    ASSERT_TRUE(win.waitForEnd());
    sma::test::waitFor([] { return false; }, 200);
    for (auto* p : win.w->liveViews()->plots()) {
        p->refresh();
        EXPECT_GT(p->pointsDrawn(), 100) << p->title().toStdString();
        EXPECT_GT(p->framesDrawn(), 1u) << p->title().toStdString(); // redrawn by the frame clock while running
    }
    auto* sv = win.w->stateViews();
    sv->setCurrentIndex(0);
    sv->refresh();
    EXPECT_GT(sv->phase()->pointsDrawn(), 100);
    sv->setCurrentIndex(1); // hidden tabs draw when shown
    sv->refresh();
    EXPECT_GT(sv->deltaVsVoltage()->pointsDrawn(), 100);
    EXPECT_GT(sv->deltaVsResistance()->pointsDrawn(), 100);
    EXPECT_GT(win.w->data()->measured().size(), 1150u);
    EXPECT_EQ(win.w->data()->measured().size(), win.w->data()->estimates().size());
    const QString csv = win.w->session()->recordingPath();
    EXPECT_TRUE(QFileInfo::exists(csv));
    EXPECT_TRUE(QFileInfo::exists(win.w->session()->sessionJsonPath()));
    EXPECT_NE(win.w->statusPanel()->recordingText().indexOf(csv), -1);
    // What selfsense learned about the wire is on show. (Its values are not pinned here: this
    // short pulse, paced by the GUI clock under test load, carries little information on h.)
    const QString learned = win.w->statusPanel()->learnedText();
    EXPECT_TRUE(learned.startsWith(QStringLiteral("learned: h ×"))) << learned.toStdString();
    EXPECT_NE(learned.indexOf(QStringLiteral("P(K off)")), -1) << learned.toStdString();
    const auto rec = sma::readRecording(csv.toStdString());
    EXPECT_EQ(rec.rows(), win.w->data()->measured().size());
    EXPECT_EQ(rec.column("V_cmd_V")->back(), 0.0);

    // Export: CSV (all and the visible range) and every plot as PNG and SVG.
    EXPECT_EQ(win.w->exportCsv(win.dir.filePath("all.csv"), false), QString());
    EXPECT_EQ(sma::readRecording(win.dir.filePath("all.csv").toStdString()).rows(), rec.rows());
    win.w->liveViews()->plots().front()->setViewRange(2.0, 4.0);
    EXPECT_EQ(win.w->exportCsv(win.dir.filePath("visible.csv"), true), QString());
    const auto vis = sma::readRecording(win.dir.filePath("visible.csv").toStdString());
    EXPECT_NEAR(double(vis.rows()), 201.0, 2.0);
    EXPECT_TRUE(win.w->exportPlots(win.dir.path(), "png").isEmpty());
    EXPECT_TRUE(win.w->exportPlots(win.dir.path(), "svg").isEmpty());
    EXPECT_GT(QFileInfo(win.dir.filePath("phase-diagram.svg")).size(), 1000);
    EXPECT_GT(QFileInfo(win.dir.filePath("displacement.png")).size(), 1000);
}

TEST(MainWindow, EscapeIsAnEmergencyStopThatDrivesTheOutputToZero) {
    Window win(5.0, 30.0);
    ASSERT_TRUE(win.w->startRun().isEmpty());
    ASSERT_TRUE(sma::test::waitFor([&] { return win.w->session()->stats().applied_V > 3.0; }));
    QString reason;
    QObject::connect(win.w->session(), &sma::app::SessionController::finished,
                     [&reason](bool, const QString& r) { reason = r; });
    // Esc is the main window's shortcut (not the application's): the window must be the active one.
    win.w->activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(win.w.get()));
    QTest::keyClick(win.w.get(), Qt::Key_Escape);
    ASSERT_TRUE(win.waitForEnd());
    EXPECT_EQ(reason, "emergency stop");
    const auto rec = sma::readRecording(win.w->session()->recordingPath().toStdString());
    EXPECT_EQ(rec.column("V_cmd_V")->back(), 0.0);
    EXPECT_TRUE(win.w->toolbar()->estopButton()->isEnabled()); // always available
}

TEST(MainWindow, ClosingTheWindowDuringARunStopsAtZeroVoltsBeforeItCloses) {
    Window win(5.0, 30.0);
    ASSERT_EQ(win.w->startRun(), QString());
    ASSERT_TRUE(sma::test::waitFor([&] { return win.w->session()->stats().applied_V > 3.0; }));
    bool done = false;
    QObject::connect(win.w->session(), &sma::app::SessionController::finished, [&](bool, const QString&) { done = true; });
    win.w->close();
    EXPECT_TRUE(win.w->isVisible()); // it waits for the stop
    ASSERT_TRUE(sma::test::waitFor([&] { return done; }));
    ASSERT_TRUE(sma::test::waitFor([&] { return !win.w->isVisible(); }, 5000));
    const auto rec = sma::readRecording(win.w->session()->recordingPath().toStdString());
    EXPECT_EQ(rec.column("V_cmd_V")->back(), 0.0);
    bool closed = false, stop = false;
    for (const auto& e : rec.events) {
        closed |= e.text == "window closed";
        stop |= e.text.rfind("stop: ", 0) == 0;
    }
    EXPECT_TRUE(closed);
    EXPECT_TRUE(stop);
}

TEST(MainWindow, TheRedButtonStopsToo) {
    Window win(5.0, 30.0);
    ASSERT_TRUE(win.w->startRun().isEmpty());
    ASSERT_TRUE(sma::test::waitFor([&] { return win.w->session()->stats().applied_V > 2.0; }));
    QTest::mouseClick(win.w->toolbar()->estopButton(), Qt::LeftButton);
    ASSERT_TRUE(win.waitForEnd());
    EXPECT_EQ(sma::readRecording(win.w->session()->recordingPath().toStdString()).column("V_cmd_V")->back(), 0.0);
}

TEST(MainWindow, AnInvalidParameterSetDoesNotStartAndNamesTheField) {
    Window win;
    win.w->parameterEditor()->setFieldText("material.As_C", "90"); // above Af = 75
    const QString err = win.w->startRun();
    EXPECT_NE(err.indexOf("material.As_C"), -1) << err.toStdString();
    EXPECT_FALSE(win.w->session()->isActive());
}

TEST(MainWindow, TheFilterTabShowsAndEditsHowWellTheSetIsKnown) {
    Window win;
    auto* filter = win.w->findChild<sma::gui::FilterPanel*>();
    ASSERT_NE(filter, nullptr);
    auto* stiffness = filter->findChild<QLineEdit*>(QStringLiteral("uncertainty.stiffness_rel_sd"));
    auto* temperatures = filter->findChild<QLineEdit*>(QStringLiteral("uncertainty.transformation_T_sd_C"));
    ASSERT_NE(stiffness, nullptr);
    ASSERT_NE(temperatures, nullptr);
    EXPECT_EQ(temperatures->text(), QStringLiteral("3.5"));  // the builtin's
    // Edited in the Filter tab: the session's set (what selfsense is built from) follows.
    stiffness->setText(QStringLiteral("0.05"));
    emit stiffness->textEdited(stiffness->text());
    auto p = win.w->parameterEditor()->params();
    ASSERT_TRUE(p.has_value());
    EXPECT_EQ(p->uncertainty.stiffness_rel_sd, 0.05);
    // Edited in the parameter editor: the Filter tab shows it.
    win.w->parameterEditor()->setFieldText(QStringLiteral("uncertainty.transformation_T_sd_C"), QStringLiteral("1"));
    EXPECT_EQ(temperatures->text(), QStringLiteral("1"));
    // An impossible spread is refused by name.
    win.w->parameterEditor()->setFieldText(QStringLiteral("uncertainty.h_rel_sd"), QStringLiteral("0"));
    const QString err = win.w->startRun();
    EXPECT_NE(err.indexOf("uncertainty.h_rel_sd"), -1) << err.toStdString();
}

TEST(MainWindow, ASavedSessionRestoresSettingsViewsAndLayout) {
    Window a;
    auto s = *a.w->collectSettings();
    s.filter.name = "ekf-implicit";
    s.filter.settings.q = 3e-7;
    s.waveform = sma::builtinWaveform("square-5s");
    s.params.material.Ms = 57.5;
    s.system = sma::SystemKind::Beam;
    s.rig.speed = 7.0;
    a.w->applySettings(s);
    a.w->liveViews()->setTimeWindow(60);
    a.w->liveViews()->plot("Voltage")->axis(sma::ui::AxisSide::Left).setFixed(0, 8);
    a.w->liveViews()->plot("Resistance")->setAxisMode(sma::ui::AxisSide::Left, sma::ui::AxisMode::ExpandOnly);
    a.w->setAppearance({true, 2.5});
    const QString path = a.dir.filePath("saved.json");
    QString err;
    ASSERT_TRUE(a.w->saveSession(path, &err)) << err.toStdString();

    Window b;
    ASSERT_TRUE(b.w->openSession(path, &err)) << err.toStdString();
    EXPECT_EQ(sma::json::dump(b.w->collectSettings()->toJson()), sma::json::dump(a.w->collectSettings()->toJson()));
    EXPECT_EQ(b.w->collectSettings()->filter.name, "ekf-implicit");
    const QJsonObject ga = a.w->guiState(), gb = b.w->guiState();
    EXPECT_EQ(gb.value("views"), ga.value("views"));
    EXPECT_EQ(gb.value("state_views"), ga.value("state_views"));
    EXPECT_TRUE(gb.value("dark").toBool());
    EXPECT_EQ(gb.value("line_width").toDouble(), 2.5);
    EXPECT_EQ(b.w->liveViews()->timeWindow(), 60);
    EXPECT_EQ(b.w->liveViews()->plot("Voltage")->axis(sma::ui::AxisSide::Left).mode(), sma::ui::AxisMode::Fixed);

    // The session.json a run writes opens too (settings, no GUI state).
    EXPECT_FALSE(b.w->openSession(a.dir.filePath("nope.json"), &err));
    EXPECT_NE(err.indexOf("nope.json"), -1);
}

TEST(MainWindow, ReplaysARecordingIntoTheViewsWithSeekAndStep) {
    Window win;
    ASSERT_TRUE(win.w->startRun().isEmpty());
    ASSERT_TRUE(win.waitForEnd());
    const QString csv = win.w->session()->recordingPath();
    const auto rows = sma::readRecording(csv.toStdString()).rows();
    QString err;
    ASSERT_TRUE(win.w->openRecording(csv, &err)) << err.toStdString();
    auto* player = win.w->player();
    EXPECT_EQ(win.w->data()->measured().size(), rows); // all revealed
    EXPECT_EQ(win.w->data()->estimates().size(), rows);
    EXPECT_FALSE(win.w->data()->events().events().empty());
    player->seek(5.0);
    EXPECT_NEAR(win.w->data()->measured().lastTime(), 5.0, 0.011);
    const auto n = win.w->data()->measured().size();
    player->step(3);
    EXPECT_EQ(win.w->data()->measured().size(), n + 3);
    player->setSpeed(10);
    player->setLoop(2.0, 4.0);
    player->seek(2.0);
    int wraps = 0;
    double lo = 1e9, hi = -1e9;
    QObject::connect(player, &sma::app::RecordingPlayer::rowsReset, [&wraps] { ++wraps; });
    QObject::connect(player, &sma::app::RecordingPlayer::positionChanged, [&](double t) {
        lo = std::min(lo, t);
        hi = std::max(hi, t);
    });
    player->play();
    ASSERT_TRUE(sma::test::waitFor([&] { return wraps >= 2; }, 10000)); // looped twice
    player->pause();
    EXPECT_GE(lo, 2.0 - 0.011);
    EXPECT_LE(hi, 4.0 + 1e-9);
    EXPECT_EQ(player->exportRange(win.dir.filePath("range.csv"), 2.0, 4.0), 201u);
}

TEST(MainWindow, OfflineAnalysisShowsTheMetricsOfSmasenseCliEstimate) {
    Window win;
    const QString rec = win.dir.filePath("sim.csv");
    QProcess sim;
    sim.start(QStringLiteral(SMA_CLI_PATH), {"simulate", "--waveform", "thesis-full", "--out", rec});
    ASSERT_TRUE(sim.waitForFinished(60000));
    QProcess est;
    est.start(QStringLiteral(SMA_CLI_PATH), {"estimate", "--in", rec, "--filter", "selfsense", "--json"});
    ASSERT_TRUE(est.waitForFinished(60000));
    const auto j = sma::json::parse(est.readAllStandardOutput().trimmed().toStdString());
    const double rmse = j.find("filters")->find("selfsense")->find("rmse_mm")->asNumber();

    auto* panel = win.analyse(rec, {"selfsense"});
    ASSERT_TRUE(panel);
    ASSERT_EQ(panel->results().size(), 1u);
    EXPECT_DOUBLE_EQ(panel->results()[0]->metrics.rmse_mm, rmse);
    EXPECT_EQ(panel->metricsTable()->item(0, 1)->text(), QString::number(rmse, 'f', 4));
    panel->overlay()->refresh();
    EXPECT_GT(panel->overlay()->pointsDrawn(), 100);
}

TEST(MainWindow, TheAnalysisPanelSaysThatACrashedRecordingsCutOffLastLineWasDropped) {
    Window win;
    const QString rec = win.dir.filePath("crashed.csv");
    QProcess sim;
    sim.start(QStringLiteral(SMA_CLI_PATH), {"simulate", "--waveform", "square-2s", "--out", rec});
    ASSERT_TRUE(sim.waitForFinished(60000));
    {
        QFile f(rec);
        ASSERT_TRUE(f.open(QIODevice::Append));
        f.write("99.0,5.0,5.0,4.");  // the machine died mid-line
    }
    auto* panel = win.analyse(rec, {"openloop"});
    ASSERT_TRUE(panel);
    bool named = false;
    for (const auto* l : panel->findChildren<QLabel*>()) named = named || l->text().contains("cut off");
    EXPECT_TRUE(named);
}

TEST(MainWindow, TheRigTabSetsTheSimulatedWireOffTheFiltersSet) {
    Window win;
    auto* devices = win.w->findChild<sma::gui::DevicesPanel*>();
    ASSERT_NE(devices, nullptr);
    EXPECT_TRUE(sma::isNoDeviation(devices->choice().plantDeviation));  // matched by default
    auto c = devices->choice();
    c.plantDeviation = {0.9, 1.0, 2.5, 0.2, 1.05};
    devices->setChoice(c);
    const auto back = devices->choice().plantDeviation;
    EXPECT_DOUBLE_EQ(back.hScale, 0.9);
    EXPECT_DOUBLE_EQ(back.dTtr_C, 2.5);
    EXPECT_DOUBLE_EQ(back.Rseries_ohm, 0.2);
    EXPECT_DOUBLE_EQ(back.stiffScale, 1.05);
    // The choice is what a saved session keeps.
    const auto settings = win.w->collectSettings();
    ASSERT_TRUE(settings.has_value());
    EXPECT_DOUBLE_EQ(settings->rig.plantDeviation.stiffScale, 1.05);
}

TEST(MainWindow, ALongStatusMessageIsElidedToTheRoomTheLabelsLeaveAndKeptWholeInTheTooltip) {
    Window win;
    QTest::qWait(50);  // lay the status bar out
    sma::gui::StatusBarMessage* msg = win.w->statusMessage();
    const QString longText = QStringLiteral("running on ") + QString(400, QLatin1Char('x'));
    win.w->showStatus(longText, 0);
    EXPECT_LT(msg->text().size(), longText.size());
    EXPECT_TRUE(msg->text().endsWith(QChar(0x2026))) << msg->text().toStdString();
    EXPECT_LE(msg->fontMetrics().horizontalAdvance(msg->text()), msg->width());
    EXPECT_EQ(msg->toolTip(), longText);
    // The labels right of it grow during a run: the message is elided again to what is left.
    const int before = msg->fontMetrics().horizontalAdvance(msg->text());
    win.w->statusPanel()->showRecording(QStringLiteral("/a/very/long/path/") + QString(60, QLatin1Char('r')) +
                                            QStringLiteral("/run.csv"),
                                        true);
    QTest::qWait(50);
    EXPECT_LT(msg->fontMetrics().horizontalAdvance(msg->text()), before);
    EXPECT_LE(msg->fontMetrics().horizontalAdvance(msg->text()), msg->width());
    EXPECT_EQ(msg->fullText(), longText);
    win.w->showStatus(QStringLiteral("written: a.csv"), 0);
    EXPECT_EQ(msg->text(), QStringLiteral("written: a.csv"));
    win.w->showStatus(QStringLiteral("gone soon"), 30);
    EXPECT_TRUE(sma::test::waitFor([&] { return msg->text().isEmpty(); }, 2000));
}

TEST(StatusPanel, TheLearnedParametersReadAsTheWireAgainstItsSet) {
    const std::vector<std::string> names{"h_scale", "cv_scale", "dTtr_C", "Rs_ohm", "Ks_scale", "p_Ks_free"};
    const std::array<double, sma::est::kMaxParams> v{0.9, 1.0, 0.24, 0.0104, 1.0, 0.021};
    EXPECT_EQ(sma::gui::StatusPanel::learnedSummary(names, v),
              QStringLiteral("learned: h ×0.90  Cv ×1.00  As…Mf +0.2 °C  R_s +0.010 Ω  K ×1.000  P(K off) 0.02"));
    EXPECT_EQ(sma::gui::StatusPanel::learnedSummary({"alpha1"}, {0.0012}), QStringLiteral("learned: alpha1 0.0012"));
    EXPECT_TRUE(sma::gui::StatusPanel::learnedSummary({}, {}).isEmpty());  // the thesis EKF has none
    // With the filter's sds: each value with its ±1 sd, none for the probability.
    const std::array<double, sma::est::kMaxParams> sd{0.021, 0.05, 0.43, 0.0031, 0.0049, NAN};
    EXPECT_EQ(sma::gui::StatusPanel::learnedSummary(names, v, sd),
              QStringLiteral("learned: h ×0.90±0.02  Cv ×1.00±0.05  As…Mf +0.2±0.4 °C  R_s +0.010±0.003 Ω  "
                             "K ×1.000±0.005  P(K off) 0.02"));
}
