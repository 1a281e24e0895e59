// The calibration window's Controller tab (issue 23): `calibrate control` in the GUI, on a
// worker thread, with progress, Cancel and a gains file the Control tab and `run --gains` read.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QProgressBar>
#include <QTemporaryDir>

#include "app/gui/calibration/calibration_chart.h"
#include "app/gui/calibration/calibration_panel.h"
#include "app/gui/calibration/control_tuning_tab.h"
#include "app/gui/calibration/status_message.h"
#include "app/gui/main_window.h"
#include "control/control_gains.h"
#include "session_test_support.h"

using sma::gui::CalibrationPanel;
using sma::gui::ControlTuningTab;

namespace {
bool waitForFinish(ControlTuningTab* tab, bool& cancelled, QString& error, int ms) {
    bool done = false;
    auto conn = QObject::connect(tab, &ControlTuningTab::finished, [&](bool c, const QString& e) {
        done = true;
        cancelled = c;
        error = e;
    });
    const bool ok = sma::test::waitFor([&] { return done; }, ms);
    QObject::disconnect(conn);
    return ok;
}
} // namespace

TEST(ControlTuningTab, TunesTheGainsDrawsEachRunAndWritesAGainsFile) {
    QTemporaryDir dir;
    sma::gui::MainWindow w;
    CalibrationPanel* panel = w.calibrationPanel();
    panel->showTab(CalibrationPanel::Control);
    ControlTuningTab* tab = panel->control();
    ASSERT_EQ(panel->currentWidget(), tab);
    EXPECT_NE(tab->saveTo(dir.filePath("early.json")), QString()) << "nothing to save before a run";
    tab->setEvaluations(6);
    ASSERT_TRUE(tab->run()) << tab->message()->text().toStdString();
    EXPECT_TRUE(panel->isBusy());
    bool cancelled = true;
    QString error;
    ASSERT_TRUE(waitForFinish(tab, cancelled, error, 300000));
    ASSERT_TRUE(error.isEmpty()) << error.toStdString();
    EXPECT_FALSE(cancelled);
    ASSERT_TRUE(tab->result().has_value());
    const auto& r = *tab->result();
    EXPECT_GE(r.evaluations, 4);
    EXPECT_GT(tab->chart()->pointCount(), 2);  // the runs, drawn as they finished
    EXPECT_EQ(r.report.size(), 3u);
    EXPECT_LT(r.tuned.rms_mm, 0.1);  // the matched spring: the built-in gains give ~0.02 mm
    EXPECT_NE(tab->resultText().indexOf("Kp"), -1);
    QString written;
    QObject::connect(tab, &ControlTuningTab::gainsFileWritten, [&](const QString& p) { written = p; });
    const QString out = dir.filePath("gains.json");
    ASSERT_EQ(tab->saveTo(out), QString());
    EXPECT_EQ(written, out);
    const sma::ctrl::ControlGains g = sma::ctrl::loadGains(out.toStdString());
    EXPECT_DOUBLE_EQ(g.Kp_V_per_mm, r.gains.Kp_V_per_mm);
    EXPECT_DOUBLE_EQ(g.Ki_V_per_mm_s, r.gains.Ki_V_per_mm_s);
    if (const QByteArray shots = qgetenv("SMA_SCREENSHOT_DIR"); !shots.isEmpty()) {
        panel->resize(1300, 800);
        panel->show();
        for (int i = 0; i < 20; ++i) QCoreApplication::processEvents();
        panel->grab().save(QString::fromLocal8Bit(shots) + "/calibration-control.png");
    }

    ASSERT_TRUE(tab->run());
    tab->cancel();
    ASSERT_TRUE(waitForFinish(tab, cancelled, error, 120000));
    EXPECT_TRUE(cancelled);
    EXPECT_FALSE(tab->result().has_value());
    EXPECT_FALSE(panel->isBusy());
}

TEST(ControlTuningTab, TheTargetsCostTunesOnSeed21OverEveryTargetWireAndReportsOn22To25) {
    ControlTuningTab tab;
    EXPECT_FALSE(tab.options().targetsCost);  // the default: calibrate control's --cost steps
    EXPECT_EQ(tab.options().tuneSeeds, (std::vector<std::uint64_t>{1, 2}));
    tab.setCost("targets");
    const sma::ctrl::GainTuningOptions o = tab.options();
    EXPECT_TRUE(o.targetsCost);
    EXPECT_EQ(o.tuneSeeds, (std::vector<std::uint64_t>{21}));
    EXPECT_EQ(o.reportSeeds, (std::vector<std::uint64_t>{22, 23, 24, 25}));
}
