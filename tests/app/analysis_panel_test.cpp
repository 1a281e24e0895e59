// The offline analysis panel: the parameter set the filters run with (the selector and the
// GUI's --params) gives the numbers `smasense-cli estimate --params` prints, the error view,
// the column plotter, a folder of recordings, and the replay of a simulation keeping its truth.
#include <gtest/gtest.h>

#include <QDir>
#include <algorithm>
#include <cmath>
#include <QFile>
#include <QLabel>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>

#include "app/gui/analysis_panel.h"
#include "app/gui/analysis_plots.h"
#include "app/gui/calibration/calibration_panel.h"
#include "app/gui/calibration/q_sweep_tab.h"
#include "app/gui/column_plotter.h"
#include "app/gui/command_line.h"
#include "app/gui/main_window.h"
#include "app/gui/scripted_run.h"
#include "io/recording_reader.h"
#include "json/json_value.h"
#include "cli_process.h"
#include "session_test_support.h"
#include "widgets/plot/time_series_plot.h"

using sma::gui::AnalysisPanel;
using sma::gui::MainWindow;

namespace {

// True when smasense-cli succeeded; *out gets its standard output.
bool runCli(const QStringList& args, QByteArray* out = nullptr) {
    const sma::test::CliResult r = sma::test::runCli(args);
    if (out) *out = r.out.toUtf8();
    return r.code == 0;
}

// The README's model-mismatch example: a wire whose heat transfer is 10 % below its set's.
QString simulateSlowWire(const QTemporaryDir& dir) {
    QFile set(QStringLiteral(SMA_RESOURCE_DIR) + "/params/thesis-table-3.1.json");
    if (!set.open(QIODevice::ReadOnly)) return {};
    QByteArray text = set.readAll();
    text.replace("\"model\": \"quadratic-T\",", "\"model\": \"quadratic-T\", \"scale\": 0.9,");
    const QString plant = dir.filePath("plant.json");
    QFile out(plant);
    if (!out.open(QIODevice::WriteOnly) || out.write(text) != text.size()) return {};
    out.close();
    const QString rec = dir.filePath("rec.csv");
    if (!runCli({"simulate", "--params", plant, "--waveform", "thesis-decaying", "--out", rec})) return {};
    return rec;
}

double cliRmse(const QString& rec, const QString& filter, const QStringList& extra = {}) {
    QByteArray out;
    if (!runCli(QStringList{"estimate", "--in", rec, "--filter", filter, "--json"} + extra, &out)) return NAN;
    const auto j = sma::json::parse(out.trimmed().toStdString());
    return j.find("filters")->find(filter.toStdString())->find("rmse_mm")->asNumber();
}

struct Window {
    QTemporaryDir dir;
    std::unique_ptr<MainWindow> w;
    Window() {
        w = std::make_unique<MainWindow>(dir.filePath("prefs.ini"));
        w->resize(1400, 900);
        w->show();
    }
    bool waitForAnalysis(AnalysisPanel* panel) {
        bool done = false;
        const auto c = QObject::connect(panel, &AnalysisPanel::finished, [&](bool, const QString&) { done = true; });
        const bool ok = sma::test::waitFor([&] { return done; }, 120000);
        QObject::disconnect(c);
        return ok;
    }
};

} // namespace

TEST(AnalysisPanel, TheParameterSetAndTheGuisParamsGiveTheOpenLoopErrorOfTheCli) {
    Window win;
    const QString rec = simulateSlowWire(win.dir);
    ASSERT_FALSE(rec.isEmpty());
    const double cliMismatched = cliRmse(rec, "openloop", {"--params", "thesis-table-3.1"});
    const double cliOwn = cliRmse(rec, "openloop");
    ASSERT_TRUE(std::isfinite(cliMismatched) && std::isfinite(cliOwn));
    EXPECT_GT(cliMismatched, 0.1); // the README's 0.316 mm: the nominal model is off the wire
    EXPECT_LT(cliOwn, 0.05);       // the recording's own set is the plant's

    // The GUI as started with --analyze rec.csv --params thesis-table-3.1 --filter openloop.
    const auto options = sma::gui::parseCommandLine(
        QStringList{"smasense", "--analyze", rec, "--params", "thesis-table-3.1", "--filter", "openloop",
                    "--session-dir", win.dir.filePath("sessions")});
    ASSERT_TRUE(options);
    auto* script = new sma::gui::ScriptedRun(win.w.get(), *options);
    ASSERT_TRUE(script->apply());
    AnalysisPanel* panel = win.w->analysisPanel();
    script->begin();
    ASSERT_TRUE(win.waitForAnalysis(panel));
    ASSERT_EQ(panel->results().size(), 1u);
    EXPECT_EQ(panel->paramsSpec(), "thesis-table-3.1");
    EXPECT_DOUBLE_EQ(panel->results()[0]->metrics.rmse_mm, cliMismatched);

    // The selector back on "(the recording's set)": the recording's own numbers.
    panel->setParamsSpec(QString());
    panel->run();
    ASSERT_TRUE(win.waitForAnalysis(panel));
    ASSERT_EQ(panel->results().size(), 1u);
    EXPECT_DOUBLE_EQ(panel->results()[0]->metrics.rmse_mm, cliOwn);

    // A set that cannot be loaded is named, and nothing runs.
    panel->setParamsSpec(win.dir.filePath("missing.json"));
    bool failed = false;
    QObject::connect(panel, &AnalysisPanel::finished, [&](bool, const QString& e) { failed = e.contains("missing.json"); });
    panel->run();
    EXPECT_TRUE(failed);
}

TEST(AnalysisPanel, ShowsEachFiltersErrorAgainstTheTruthWithBandsCoverageAndColumns) {
    Window win;
    const QString rec = win.dir.filePath("sim.csv");
    ASSERT_TRUE(runCli({"simulate", "--waveform", "thesis-partial", "--out", rec}));
    win.w->openAnalysis(rec);
    AnalysisPanel* panel = win.w->analysisPanel();
    panel->setFilters({"openloop", "ekf-explicit"});
    panel->run();
    ASSERT_TRUE(win.waitForAnalysis(panel));
    ASSERT_EQ(panel->results().size(), 2u);
    const auto [c0, s0] = sma::gui::AnalysisPlots::filterStyle(0);
    const auto [c1, s1] = sma::gui::AnalysisPlots::filterStyle(1);
    EXPECT_NE(c0, c1);
    panel->overlay()->refresh();
    panel->errorPlot()->refresh();
    EXPECT_GT(panel->overlay()->pointsDrawn(), 300); // measured, truth and two filters
    EXPECT_GT(panel->errorPlot()->pointsDrawn(), 100);
    EXPECT_NE(panel->errorPlot()->title().indexOf("truth"), -1);
    // The coverage columns hold the metrics (ekf-explicit on its own model: most of the truth inside 2σ).
    QTableWidget* t = panel->metricsTable();
    const double cover2 = t->item(1, 5)->text().toDouble();
    EXPECT_NEAR(cover2, panel->results()[1]->metrics.cover2sigma_true, 1e-3);
    EXPECT_GT(cover2, 0.5);
    EXPECT_FALSE(t->item(1, 4)->text().isEmpty());

    // Any column against time, or against another column (points), and a second recording overlaid.
    sma::gui::ColumnPlotter* cols = panel->columnPlotter();
    auto* tabs = panel->findChild<QTabWidget*>();
    ASSERT_TRUE(tabs);
    tabs->setCurrentWidget(cols); // the Columns tab, at its size
    sma::test::waitFor([] { return false; }, 200);
    cols->refresh();
    auto settle = [cols] { // a new plot is laid out, then drawn at its width
        sma::test::waitFor([] { return false; }, 150);
        cols->refresh();
    };
    EXPECT_TRUE(cols->columns().contains("R_meas_ohm"));
    ASSERT_TRUE(cols->plot("t_s", "R_meas_ohm"));
    settle();
    EXPECT_TRUE(cols->againstTime());
    EXPECT_GT(cols->pointsDrawn(), 100);
    ASSERT_TRUE(cols->plot("T_true_C", "R_meas_ohm"));
    settle();
    EXPECT_FALSE(cols->againstTime());
    const qsizetype one = cols->pointsDrawn();
    EXPECT_GT(one, 100);
    const QString second = win.dir.filePath("sim2.csv");
    ASSERT_TRUE(runCli({"simulate", "--waveform", "square-2s", "--out", second}));
    QString err;
    ASSERT_TRUE(cols->openOverlay(second, &err)) << err.toStdString();
    settle();
    EXPECT_GT(cols->pointsDrawn(), one);
    EXPECT_FALSE(cols->plot("t_s", "no_such_column"));
}

TEST(AnalysisPanel, AFilterWhoseModelDoesNotFitTheRecordIsMarkedWithEstimatesWarnings) {
    // The same monitor as `estimate`'s warnings: the ukf told that R is nearly exact (r 1e-6 ohm^2)
    // sees innovations far outside its chi-square band (the CLI test pins the same case).
    Window win;
    const QString rec = win.dir.filePath("full.csv");
    ASSERT_TRUE(runCli({"simulate", "--waveform", "thesis-full", "--out", rec}));
    win.w->openAnalysis(rec);
    AnalysisPanel* panel = win.w->analysisPanel();
    sma::app::AnalysisOverrides o;
    o.r = 1e-6;
    panel->setOverrides(o);
    panel->setFilters({"openloop", "ukf"});
    panel->run();
    ASSERT_TRUE(win.waitForAnalysis(panel));
    ASSERT_EQ(panel->results().size(), 2u);
    const int ukf = panel->results()[0]->filter == "ukf" ? 0 : 1;  // rows in the order the filters ran
    ASSERT_EQ(panel->results()[std::size_t(ukf)]->filter, "ukf");
    const auto& warned = panel->results()[std::size_t(ukf)]->metrics.warnings;
    ASSERT_FALSE(warned.empty());
    QTableWidget* t = panel->metricsTable();
    EXPECT_TRUE(t->item(ukf, 0)->text().startsWith(QStringLiteral("⚠"))) << t->item(ukf, 0)->text().toStdString();
    EXPECT_TRUE(t->item(ukf, 0)->toolTip().contains(QString::fromStdString(warned.front())));
    EXPECT_FALSE(t->item(1 - ukf, 0)->text().startsWith(QStringLiteral("⚠")));  // the open loop has nothing to say
    bool listed = false;
    // Listed under the file: the first lines are the monitor's (its NIS rules fire first), the
    // rest on the row.
    for (const QLabel* l : panel->findChildren<QLabel*>())
        listed = listed || (l->text().contains("ukf: the model does not fit") && l->text().contains("mean NIS"));
    EXPECT_TRUE(listed);
}

TEST(AnalysisPanel, AFolderOfRecordingsIsAnalysedOneRowPerRecordingAndFilterAndABadOneIsNamedAndSkipped) {
    Window win;
    QDir(win.dir.path()).mkpath("runs/a");
    QDir(win.dir.path()).mkpath("runs/b");
    ASSERT_TRUE(runCli({"simulate", "--waveform", "square-2s", "--out", win.dir.filePath("runs/a/run.csv")}));
    ASSERT_TRUE(runCli({"simulate", "--waveform", "square-5s", "--out", win.dir.filePath("runs/b/run.csv")}));
    {
        QFile bad(win.dir.filePath("runs/notes.csv"));
        ASSERT_TRUE(bad.open(QIODevice::WriteOnly));
        bad.write("just,some,table\n1,2,3\n");
    }
    win.w->openAnalysis(QString());
    AnalysisPanel* panel = win.w->analysisPanel();
    ASSERT_TRUE(panel->openFolder(win.dir.filePath("runs")));
    EXPECT_EQ(panel->recordings().size(), 3);
    panel->setFilters({"openloop"});
    QString error;
    QObject::connect(panel, &AnalysisPanel::finished, [&](bool, const QString& e) { error = e; });
    panel->runAll();
    ASSERT_TRUE(win.waitForAnalysis(panel));
    QTableWidget* t = panel->metricsTable();
    ASSERT_EQ(t->rowCount(), 3);
    QStringList recs;
    for (int r = 0; r < 3; ++r) recs << t->item(r, t->columnCount() - 1)->text();
    EXPECT_TRUE(recs.contains("a/run.csv"));
    EXPECT_TRUE(recs.contains("b/run.csv"));
    EXPECT_TRUE(recs.contains("notes.csv"));
    EXPECT_NE(error.indexOf("notes.csv"), -1) << error.toStdString();
    for (int r = 0; r < 3; ++r) {
        if (recs[r] != "notes.csv") {
            EXPECT_GT(t->item(r, 9)->text().toInt(), 100); // steps
        }
    }
}

TEST(AnalysisPanel, TheReplayOfASimulatedRecordingKeepsItsTruthColumns) {
    Window win;
    const QString rec = win.dir.filePath("sim.csv");
    ASSERT_TRUE(runCli({"simulate", "--waveform", "square-2s", "--out", rec}));
    auto s = sma::test::fastSimulatedRun(win.dir.filePath("sessions"), 100.0);
    s.rig.kind = sma::app::RigChoice::Kind::Replay;
    s.rig.replayFile = rec.toStdString();
    s.rig.speed = 100.0;
    s.filter.name = "openloop";
    win.w->applySettings(s);
    bool done = false;
    QObject::connect(win.w->session(), &sma::app::SessionController::finished, [&](bool, const QString&) { done = true; });
    ASSERT_EQ(win.w->startRun(), QString());
    ASSERT_TRUE(sma::test::waitFor([&] { return done; }, 120000));
    const auto out = sma::readRecording(win.w->session()->recordingPath().toStdString());
    const auto in = sma::readRecording(rec.toStdString());
    ASSERT_NE(out.column("delta_true_mm"), nullptr);
    ASSERT_NE(out.column("T_true_C"), nullptr);
    ASSERT_GT(out.rows(), 100u);
    // The same sample (by its time) has the same truth.
    const double t50 = (*out.column("t_s"))[50];
    const auto& tin = *in.column("t_s");
    const std::size_t j = std::size_t(std::lower_bound(tin.begin(), tin.end(), t50) - tin.begin());
    ASSERT_LT(j, tin.size());
    EXPECT_DOUBLE_EQ(tin[j], t50);
    EXPECT_DOUBLE_EQ((*out.column("T_true_C"))[50], (*in.column("T_true_C"))[j]);
    EXPECT_DOUBLE_EQ((*out.column("delta_true_mm"))[50], (*in.column("delta_true_mm"))[j]);

    // The calibration window offers that recording ("Use the last recording"), in the tabs that read one.
    sma::gui::CalibrationPanel* cal = win.w->calibrationPanel();
    EXPECT_EQ(cal->lastRecording(), win.w->session()->recordingPath());
    cal->showTab(sma::gui::CalibrationPanel::Stiffness);
    EXPECT_FALSE(cal->useLastRecording()); // reads load-stretch pairs, not a recording
    cal->showTab(sma::gui::CalibrationPanel::QSweep);
    EXPECT_TRUE(cal->useLastRecording());
    bool shown = false; // the tab names the file it opened
    for (const QLabel* l : cal->qSweep()->findChildren<QLabel*>()) shown = shown || l->text().contains(cal->lastRecording());
    EXPECT_TRUE(shown);
}
