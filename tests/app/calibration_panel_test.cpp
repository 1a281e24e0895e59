// The calibration panels (app/gui/calibration): each tab drives its core workflow, shows the
// result or the core's error message, runs the long fits on a worker with progress and cancel,
// and "Apply" writes a NEW parameter file with the fit recorded, never over an existing one.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QFile>
#include <QFileInfo>
#include <QMenuBar>
#include <QProgressBar>
#include <QTableWidget>
#include <QTemporaryDir>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "app/gui/calibration/ann_tab.h"
#include "app/gui/calibration/calibration_chart.h"
#include "app/gui/calibration/calibration_panel.h"
#include "app/gui/calibration/heat_fit_tab.h"
#include "app/gui/calibration/noise_tab.h"
#include "app/gui/calibration/params_picker.h"
#include "app/gui/calibration/q_sweep_tab.h"
#include "app/gui/calibration/status_message.h"
#include "app/gui/calibration/stiffness_tab.h"
#include "app/gui/calibration/temperatures_tab.h"
#include "app/gui/calibration/wire_fit_tab.h"
#include "app/gui/filter_panel.h"
#include "app/gui/main_window.h"
#include "json/json_value.h"
#include "model/material_params.h"
#include "session_test_support.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform.h"

using sma::gui::CalibrationPanel;

namespace {

std::string readText(const QString& path) {
    std::ifstream f(path.toStdString());
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// A short simulated spring recording (12 s, 100 Hz) whose plant has h x 0.9 of the nominal set.
QString writeSimulatedRecording(const QString& path, bool withDisplacement = true) {
    sma::MaterialParams plant = sma::loadParams("thesis-table-3.1");
    plant.convection.scale = 0.9;
    FILE* f = std::fopen(path.toLocal8Bit().constData(), "w");
    std::fprintf(f, withDisplacement ? "t_s,V_sma_V,R_meas_ohm,delta_meas_mm\n" : "t_s,V_sma_V,R_meas_ohm\n");
    sma::SimulatedExperimentOptions opt;
    opt.seed = 7;
    sma::runSimulatedExperiment(sma::SmaModel(plant, sma::SystemKind::Spring),
                                sma::Waveform::pwl({{0, 0}, {6, 7}, {10, 0}}, 12), opt, [&](const sma::ExperimentRow& r) {
                                    if (withDisplacement)
                                        std::fprintf(f, "%.9g,%.9g,%.9g,%.9g\n", r.t_s, r.V_sma_V, r.R_meas_ohm, r.delta_meas_mm);
                                    else
                                        std::fprintf(f, "%.9g,%.9g,%.9g\n", r.t_s, r.V_sma_V, r.R_meas_ohm);
                                });
    std::fclose(f);
    return path;
}

bool waitForFinish(QObject* tab, bool& cancelled, QString& error, int ms = 60000) {
    bool done = false;
    QMetaObject::Connection conn;
    if (auto* h = qobject_cast<sma::gui::HeatFitTab*>(tab))
        conn = QObject::connect(h, &sma::gui::HeatFitTab::finished, [&](bool c, const QString& e) {
            done = true;
            cancelled = c;
            error = e;
        });
    else if (auto* w = qobject_cast<sma::gui::WireFitTab*>(tab))
        conn = QObject::connect(w, &sma::gui::WireFitTab::finished, [&](bool c, const QString& e) {
            done = true;
            cancelled = c;
            error = e;
        });
    else if (auto* q = qobject_cast<sma::gui::QSweepTab*>(tab))
        conn = QObject::connect(q, &sma::gui::QSweepTab::finished, [&](bool c, const QString& e) {
            done = true;
            cancelled = c;
            error = e;
        });
    else if (auto* a = qobject_cast<sma::gui::AnnTab*>(tab))
        conn = QObject::connect(a, &sma::gui::AnnTab::finished, [&](bool c, const QString& e) {
            done = true;
            cancelled = c;
            error = e;
        });
    const bool ok = sma::test::waitFor([&] { return done; }, ms);
    QObject::disconnect(conn);
    return ok;
}

} // namespace

TEST(CalibrationPanel, StiffnessTabFitsTypedPairsAndShowsKs) {
    CalibrationPanel panel;
    auto* tab = panel.stiffness();
    // Ks 0.24 N/mm exactly: delta = m g / Ks + 1 mm, with a few um of laser noise.
    std::vector<std::pair<double, double>> pairs;
    const double noise[] = {0.004, -0.003, 0.002, -0.004, 0.001, 0.003, -0.002, 0.0};
    for (int i = 0; i < 8; ++i) {
        const double m = 50.0 * (i + 1);
        pairs.emplace_back(m, m * 1e-3 * 9.80665 / 0.24 + 1.0 + noise[i]);
    }
    tab->setPairs(pairs, true);
    ASSERT_TRUE(tab->fit()) << tab->message()->text().toStdString();
    ASSERT_TRUE(tab->result().has_value());
    EXPECT_NEAR(tab->result()->Ks_N_per_mm, 0.24, 5e-5);  // measured error 2.1e-5
    EXPECT_LE(tab->result()->Ks_ci95_low, 0.24);
    EXPECT_GE(tab->result()->Ks_ci95_high, 0.24);
    EXPECT_NE(tab->resultText().indexOf("Ks = 0.24"), -1) << tab->resultText().toStdString();
    EXPECT_FALSE(tab->message()->isError());
    EXPECT_EQ(tab->fitChart()->seriesCount(), 2);         // the pairs and the fitted line
    EXPECT_EQ(tab->residualChart()->pointCount(), 8 + 2);  // residuals and the zero line

    // Too few pairs: the core's message, shown in the tab.
    tab->setPairs({{100, 4}, {200, 8}}, true);
    EXPECT_FALSE(tab->fit());
    EXPECT_TRUE(tab->message()->isError());
    EXPECT_NE(tab->message()->text().indexOf("at least 3"), -1) << tab->message()->text().toStdString();
    // A cell that is not a number names the row and the column.
    tab->table()->item(1, 1)->setText("eight");
    EXPECT_FALSE(tab->fit());
    EXPECT_NE(tab->message()->text().indexOf("row 2, delta_mm"), -1) << tab->message()->text().toStdString();
}

namespace {
// A fixed resistor recorded at 100 Hz: n readings of R ~ N(mean, 0.05 ohm); `head` goes before
// the column line, `tail` after the last row.
void writeResistorRecording(const QString& path, unsigned seed, double mean, int n, const char* head = "",
                            const char* tail = "") {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(mean, 0.05);
    std::ofstream f(path.toStdString());
    f << head << "t_s,R_meas_ohm\n";
    for (int i = 0; i < n; ++i) f << i * 0.01 << "," << noise(rng) << "\n";
    f << tail;
}
} // namespace

TEST(CalibrationPanel, NoiseTabReportsTheVarianceAndOffersItAsFilterR) {
    QTemporaryDir dir;
    const QString path = dir.filePath("resistor.csv");
    writeResistorRecording(path, 3, 20.01, 6000);
    CalibrationPanel panel;
    auto* tab = panel.noise();
    tab->setNominal(20.0);
    double chosen = NAN;
    QObject::connect(&panel, &CalibrationPanel::measurementVarianceChosen, [&](double r) { chosen = r; });
    ASSERT_TRUE(tab->openRecording(path)) << tab->message()->text().toStdString();
    ASSERT_TRUE(tab->result().has_value());
    EXPECT_EQ(tab->result()->n, 6000u);
    EXPECT_NEAR(tab->result()->variance_ohm2 / 0.0025, 1.0, 0.02);  // measured 0.990
    EXPECT_NEAR(tab->result()->bias_ohm, 0.01, 0.003);
    EXPECT_NE(tab->resultText().indexOf("variance = 0.002"), -1) << tab->resultText().toStdString();
    EXPECT_GT(tab->histogram()->pointCount(), 20);
    tab->useAsFilterR();
    EXPECT_EQ(chosen, tab->result()->r_ohm2);
}

TEST(CalibrationPanel, RecordingWithoutMeasuredDisplacementIsAnErrorNamingTheFile) {
    QTemporaryDir dir;
    const QString path = writeSimulatedRecording(dir.filePath("no-laser.csv"), false);
    CalibrationPanel panel;
    EXPECT_FALSE(panel.heat()->openRecording(path));
    const QString heatMsg = panel.heat()->message()->text();
    EXPECT_TRUE(panel.heat()->message()->isError());
    EXPECT_NE(heatMsg.indexOf("no-laser.csv"), -1) << heatMsg.toStdString();
    EXPECT_NE(heatMsg.indexOf("delta_meas_mm"), -1) << heatMsg.toStdString();
    EXPECT_FALSE(panel.heat()->run()) << "nothing to fit";

    EXPECT_FALSE(panel.qSweep()->openRecording(path));
    const QString sweepMsg = panel.qSweep()->message()->text();
    EXPECT_NE(sweepMsg.indexOf("no-laser.csv"), -1) << sweepMsg.toStdString();
    EXPECT_NE(sweepMsg.indexOf("delta_meas_mm"), -1) << sweepMsg.toStdString();

    // An unparsable file: the reader's message names the file and the line.
    const QString bad = dir.filePath("garbled.csv");
    std::ofstream(bad.toStdString()) << "t_s,V_sma_V,delta_meas_mm\n0,1,abc\n0.01,1,0\n";
    EXPECT_FALSE(panel.heat()->openRecording(bad));
    EXPECT_NE(panel.heat()->message()->text().indexOf("garbled.csv:2"), -1) << panel.heat()->message()->text().toStdString();
}

TEST(CalibrationPanel, HeatTabFitsReportsProgressAppliesToANewFileAndCancels) {
    QTemporaryDir dir;
    const QString rec = writeSimulatedRecording(dir.filePath("heat.csv"));
    // The set the fit starts from, as a file, so "never over the input" can be checked.
    const QString input = dir.filePath("nominal.json");
    sma::json::writeFile(input.toStdString(), sma::loadParams("thesis-table-3.1").toJson());
    const std::string inputBefore = readText(input);

    CalibrationPanel panel;
    auto* tab = panel.heat();
    tab->paramsPicker()->setSpec(input);
    QString written;
    QObject::connect(&panel, &CalibrationPanel::parameterFileWritten, [&](const QString& p) { written = p; });
    ASSERT_TRUE(tab->openRecording(rec)) << tab->message()->text().toStdString();
    EXPECT_EQ(tab->overlayChart()->seriesCount(), 1);  // the measured displacement, before any fit
    ASSERT_TRUE(tab->run()) << tab->message()->text().toStdString();
    EXPECT_TRUE(tab->isRunning());
    EXPECT_TRUE(panel.isBusy());
    bool cancelled = true;
    QString error;
    ASSERT_TRUE(waitForFinish(tab, cancelled, error));
    EXPECT_FALSE(cancelled);
    ASSERT_TRUE(error.isEmpty()) << error.toStdString();
    ASSERT_TRUE(tab->result().has_value());
    const auto& r = *tab->result();
    EXPECT_GT(tab->progressReports(), 5);
    EXPECT_EQ(tab->progressBar()->value(), 1000);
    EXPECT_GE(r.max_err_before_mm, 12.0 * r.max_err_after_mm);  // measured 25.6x
    EXPECT_EQ(tab->coefficientTable()->rowCount(), 2);  // h0, h1 of the spring rig
    EXPECT_EQ(tab->overlayChart()->seriesCount(), 3);   // measured, before, after
    EXPECT_EQ(tab->objectiveChart()->pointCount(), qsizetype(r.objectiveHistory.size()));

    // Apply: the input file and any existing file are refused, a new name is written.
    EXPECT_NE(tab->applyTo(input).indexOf("input parameter file"), -1);
    EXPECT_EQ(readText(input), inputBefore);
    const QString existing = dir.filePath("existing.json");
    std::ofstream(existing.toStdString()) << "{}";
    EXPECT_NE(tab->applyTo(existing).indexOf("exists"), -1);
    EXPECT_EQ(readText(existing), "{}");
    EXPECT_TRUE(tab->message()->isError());
    EXPECT_TRUE(written.isEmpty());
    const QString out = dir.filePath("fitted.json");
    ASSERT_EQ(tab->applyTo(out), QString());
    EXPECT_EQ(written, out);
    const sma::MaterialParams fitted = sma::loadParams(out.toStdString());
    EXPECT_EQ(fitted.name, "fitted");
    EXPECT_DOUBLE_EQ(fitted.convection.h0, r.fitted.h0);
    const sma::json::Value* cal = fitted.extra.find("calibration");
    ASSERT_TRUE(cal && cal->isArray());
    EXPECT_EQ(cal->asArray().back().find("what")->asString(), "heat");
    EXPECT_NE(cal->asArray().back().find("from")->asString().find("heat.csv"), std::string::npos);
    EXPECT_EQ(readText(input), inputBefore) << "the input set is never touched";
    EXPECT_NE(tab->applyTo(out).indexOf("exists"), -1) << "a second Apply does not overwrite the first";

    // Cancel: the fit stops and leaves no result.
    ASSERT_TRUE(tab->run());
    tab->cancel();
    ASSERT_TRUE(waitForFinish(tab, cancelled, error));
    EXPECT_TRUE(cancelled);
    EXPECT_TRUE(error.isEmpty()) << error.toStdString();
    EXPECT_FALSE(tab->result().has_value());
    EXPECT_FALSE(tab->isRunning());
}

TEST(CalibrationPanel, QSweepTabMarksTheBestQAndOffersItToTheFilter) {
    QTemporaryDir dir;
    const QString rec = writeSimulatedRecording(dir.filePath("sweep.csv"));
    CalibrationPanel panel;
    auto* tab = panel.qSweep();
    ASSERT_TRUE(tab->openRecording(rec)) << tab->message()->text().toStdString();
    tab->setFilter("ekf-implicit");
    tab->setGrid(1e-6, 1e-2, 1);
    ASSERT_TRUE(tab->run()) << tab->message()->text().toStdString();
    bool cancelled = true;
    QString error;
    ASSERT_TRUE(waitForFinish(tab, cancelled, error));
    ASSERT_TRUE(error.isEmpty()) << error.toStdString();
    ASSERT_TRUE(tab->result().has_value());
    EXPECT_EQ(tab->result()->grid.size(), 5u);
    EXPECT_EQ(tab->progressBar()->value(), 1000);
    double chosen = NAN;
    QObject::connect(&panel, &CalibrationPanel::processNoiseChosen, [&](double q) { chosen = q; });
    tab->useBestQ();
    EXPECT_EQ(chosen, tab->result()->best_q);
    EXPECT_NE(tab->resultText().indexOf("best q"), -1);
}

TEST(CalibrationPanel, TemperaturesTabPreviewsTheOverlapAndWritesANewSet) {
    QTemporaryDir dir;
    CalibrationPanel panel;
    auto* tab = panel.temperatures();
    ASSERT_TRUE(tab->result().has_value()) << "filled from the set at start";
    tab->setValues({40, 60, 50, 30, std::nullopt, std::nullopt});  // Ms 50 > As 40: the DSC case of 6.2
    ASSERT_TRUE(tab->result().has_value()) << tab->message()->text().toStdString();
    EXPECT_TRUE(tab->result()->overlapsAtZeroStress);
    EXPECT_EQ(tab->result()->algorithm, sma::ZoneAlgorithm::Overlapped);
    EXPECT_NE(tab->resultText().indexOf("overlapped"), -1);
    tab->setValues({40, 60, 30, 50, std::nullopt, std::nullopt});  // Mf above Ms
    EXPECT_FALSE(tab->result().has_value());
    EXPECT_TRUE(tab->message()->isError());
    EXPECT_NE(tab->message()->text().indexOf("Mf"), -1) << tab->message()->text().toStdString();
    tab->setValues({40, 60, 50, 30, 12.0, 10.0});
    const QString out = dir.filePath("dsc.json");
    ASSERT_EQ(tab->applyTo(out), QString());
    const sma::MaterialParams p = sma::loadParams(out.toStdString());
    EXPECT_EQ(p.material.Ms, 50);
    EXPECT_TRUE(p.extra.find("calibration") != nullptr);
}

TEST(CalibrationPanel, MainWindowOpensItFromTheCalibrateMenu) {
    QTemporaryDir dir;
    sma::gui::MainWindow w(dir.filePath("prefs.ini"));
    QAction *heat = nullptr, *wire = nullptr;
    for (QAction* m : w.menuBar()->actions())
        if (m->menu() && m->text().remove('&') == "Calibrate")
            for (QAction* a : m->menu()->actions()) {
                if (a->text().startsWith("Heat")) heat = a;
                if (a->text().startsWith("Wire")) wire = a;
            }
    ASSERT_NE(heat, nullptr);
    heat->trigger();
    ASSERT_NE(w.calibrationPanel(), nullptr);
    EXPECT_TRUE(w.calibrationPanel()->isVisible());
    EXPECT_EQ(w.calibrationPanel()->currentIndex(), int(CalibrationPanel::Heat));
    ASSERT_NE(wire, nullptr);
    wire->trigger();
    EXPECT_EQ(w.calibrationPanel()->currentIndex(), int(CalibrationPanel::Wire));
}

TEST(CalibrationPanel, ChosenNoiseAndQGoToTheFilterAndAWrittenSetCanBeTakenIntoUse) {
    QTemporaryDir dir;
    sma::gui::MainWindow w(dir.filePath("prefs.ini"));
    CalibrationPanel* c = w.calibrationPanel();
    emit c->measurementVarianceChosen(0.0123);
    emit c->processNoiseChosen(3e-5);
    EXPECT_DOUBLE_EQ(w.filterPanel()->choice().settings.r, 0.0123);
    EXPECT_DOUBLE_EQ(w.filterPanel()->choice().settings.q, 3e-5);

    sma::MaterialParams p = sma::loadParams("thesis-table-3.1");
    p.name = "calibrated";
    p.convection.scale = 0.9;
    const QString path = dir.filePath("calibrated.json");
    sma::json::writeFile(path.toStdString(), p.toJson());
    w.setAutoAcceptCalibratedParams(true);
    emit c->parameterFileWritten(path);
    EXPECT_EQ(w.paramsSpec(), path);
    QStringList errs;
    const auto s = w.collectSettings(&errs);
    ASSERT_TRUE(s) << errs.join("; ").toStdString();
    EXPECT_DOUBLE_EQ(s->params.convection.scale, 0.9);
}

TEST(CalibrationPanel, ARecordingCutOffMidLineIsUsedAndTheDroppedLineIsNamed) {
    QTemporaryDir dir;
    const QString path = dir.filePath("resistor-crashed.csv");
    // Written by the app (which ends every row), and the machine died before the end of the
    // last line (its number may be cut).
    writeResistorRecording(path, 5, 20.0, 3000, "# format_version: 1\n", "30.0,20.0");
    CalibrationPanel panel;
    auto* tab = panel.noise();
    tab->setNominal(20.0);
    ASSERT_TRUE(tab->openRecording(path)) << tab->message()->text().toStdString();
    EXPECT_EQ(tab->result()->n, 3000u);
    bool named = false;
    for (const auto* l : tab->findChildren<QLabel*>())
        named = named || (l->text().contains("cut off") && l->text().contains("resistor-crashed.csv"));
    EXPECT_TRUE(named);
}

TEST(CalibrationPanel, WireTabFitsRecordingsShowsIntervalsAndTheOverlayAndWritesANewSet) {
    QTemporaryDir dir;
    const QString rec = writeSimulatedRecording(dir.filePath("cycle.csv"));  // the plant's h is x 0.9
    const QString noLaser = writeSimulatedRecording(dir.filePath("no-laser.csv"), false);
    CalibrationPanel panel;
    panel.showTab(CalibrationPanel::Wire);
    auto* tab = panel.wire();
    EXPECT_FALSE(tab->openRecordings({rec, noLaser}));
    EXPECT_TRUE(tab->message()->isError());
    EXPECT_NE(tab->message()->text().indexOf("no-laser.csv"), -1) << tab->message()->text().toStdString();
    EXPECT_FALSE(tab->run()) << "nothing to fit";
    ASSERT_TRUE(tab->openRecordings({rec})) << tab->message()->text().toStdString();
    EXPECT_EQ(tab->displacementChart()->seriesCount(), 1);
    QString written;
    QObject::connect(&panel, &CalibrationPanel::parameterFileWritten, [&](const QString& p) { written = p; });
    ASSERT_TRUE(tab->run()) << tab->message()->text().toStdString();
    EXPECT_TRUE(panel.isBusy());
    bool cancelled = true;
    QString error;
    ASSERT_TRUE(waitForFinish(tab, cancelled, error, 180000));
    EXPECT_FALSE(cancelled);
    ASSERT_TRUE(error.isEmpty()) << error.toStdString();
    ASSERT_TRUE(tab->result().has_value());
    const auto& r = *tab->result();
    EXPECT_GT(tab->progressReports(), 2);
    EXPECT_EQ(tab->parameterTable()->rowCount(), int(sma::cal::kWireParams));
    EXPECT_EQ(tab->resistanceChart()->seriesCount(), 3);   // measured, before, after
    EXPECT_EQ(tab->displacementChart()->seriesCount(), 3);
    EXPECT_LT(r.chosen.rmseDelta_after_mm, r.chosen.rmseDelta_before_mm / 20);  // measured 41x
    const auto& h = r.chosen.params[sma::cal::kHScale];
    EXPECT_NEAR(h.fitted, 0.9, 3e-4);  // the plant's h x 0.9 (measured: 0.9001)
    const QString out = dir.filePath("wire.json");
    ASSERT_EQ(tab->applyTo(out), QString());
    EXPECT_EQ(written, out);
    const sma::MaterialParams fitted = sma::loadParams(out.toStdString());
    const sma::json::Value* cal = fitted.extra.find("calibration");
    ASSERT_TRUE(cal && cal->isArray());
    EXPECT_EQ(cal->asArray().back().find("what")->asString(), "wire");
    EXPECT_NE(tab->applyTo(out).indexOf("exists"), -1);

    ASSERT_TRUE(tab->run());
    tab->cancel();
    ASSERT_TRUE(waitForFinish(tab, cancelled, error, 60000));
    EXPECT_TRUE(cancelled);
    EXPECT_FALSE(tab->result().has_value());
}

// The ANN tab (thesis 6.3): trains ANN-I on a recording with the laser, draws the validation
// curve and the net against the laser, and "Save and use as filter" offers ann:<file> to the
// main window's filter panel.
TEST(CalibrationPanel, AnnTabTrainsDrawsTheValidationCurveAndOffersTheNetAsAFilter) {
    QTemporaryDir dir;
    const QString rec = writeSimulatedRecording(dir.filePath("cycle.csv"));  // the plant's h is x 0.9
    const QString noLaser = writeSimulatedRecording(dir.filePath("no-laser.csv"), false);
    sma::gui::MainWindow w;
    CalibrationPanel* panel = w.calibrationPanel();
    panel->showTab(CalibrationPanel::Ann);
    auto* tab = panel->ann();
    EXPECT_FALSE(tab->openRecordings({noLaser}));
    EXPECT_NE(tab->message()->text().indexOf("delta_meas_mm"), -1) << tab->message()->text().toStdString();
    ASSERT_TRUE(tab->openRecordings({rec})) << tab->message()->text().toStdString();
    ASSERT_TRUE(tab->run()) << tab->message()->text().toStdString();
    bool cancelled = true;
    QString error;
    ASSERT_TRUE(waitForFinish(tab, cancelled, error, 120000));
    ASSERT_TRUE(error.isEmpty()) << error.toStdString();
    ASSERT_TRUE(tab->result().has_value());
    EXPECT_EQ(tab->curveChart()->seriesCount(), 2);    // training and validation RMSE
    EXPECT_EQ(tab->overlayChart()->seriesCount(), 3);  // laser, base filter, network
    EXPECT_LT(tab->result()->validationRmse_mm, 0.1);
    QString chosen;
    QObject::connect(panel, &CalibrationPanel::annFilterChosen, [&](const QString& n) { chosen = n; });
    const QString net = dir.filePath("net.json");
    ASSERT_EQ(tab->saveTo(net), QString());
    EXPECT_EQ(chosen, "ann:" + net);
    EXPECT_EQ(QString::fromStdString(w.findChild<sma::gui::FilterPanel*>()->choice().name), "ann:" + net);
    if (const QByteArray shots = qgetenv("SMA_SCREENSHOT_DIR"); !shots.isEmpty()) {
        panel->resize(1300, 800);
        panel->show();
        for (int i = 0; i < 20; ++i) QCoreApplication::processEvents();
        panel->grab().save(QString::fromLocal8Bit(shots) + "/calibration-ann.png");
    }
    EXPECT_NE(tab->useSaved(dir.filePath("missing.json")), QString());
}
