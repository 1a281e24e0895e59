// smasense-cli run --control displacement (issue 23): the contract's options and columns, the
// set-point checked against the stroke before anything connects, and calibrate control's gains file.
#include <gtest/gtest.h>

#include <QFile>
#include <QProcess>
#include <QTemporaryDir>

#include <cmath>

#include "control/control_gains.h"
#include "control/gain_tuning.h"
#include "cli_process.h"
#include "io/recording_reader.h"

namespace {
using Cli = sma::test::CliResult;
Cli cli(const QStringList& args, int timeout_ms = 240000) { return sma::test::runCli(args, timeout_ms); }
} // namespace

TEST(CliControl, RunsTheStepsOnTheSimulatedRigWithTheControlColumns) {
    QTemporaryDir dir;
    const QString out = dir.filePath("ctrl.csv");
    const Cli r = cli({"run", "--control", "displacement", "--setpoint", "setpoint-steps", "--feedback", "selfsense",
                       "--as-fast-as-possible", "--record-truth", "--quiet", "--out", out});
    ASSERT_EQ(r.code, 0) << r.err.toStdString();
    const auto rec = sma::readRecording(out.toStdString());
    const auto* ref = rec.column("delta_ref_mm");
    ASSERT_TRUE(ref && rec.column("u_ctrl_V") && rec.column("ctrl_mode"));
    const auto& t = *rec.column("t_s");
    const auto& truth = *rec.column("delta_true_mm");
    // The last 10 s of each 20 s step: the true displacement within 0.05 mm RMS of the set-point.
    for (double end : {20.0, 40.0, 60.0}) {
        double s2 = 0;
        int n = 0;
        for (std::size_t i = 0; i < t.size(); ++i)
            if (t[i] >= end - 10.0 && t[i] < end - 0.05) s2 += std::pow(truth[i] - (*ref)[i], 2), ++n;
        ASSERT_GT(n, 900);
        EXPECT_LT(std::sqrt(s2 / n), 0.05) << "step ending at " << end << " s";
    }
    EXPECT_EQ(rec.column("V_cmd_V")->back(), 0.0);
}

TEST(CliControl, RefusesASetPointBeyondTheStrokeAndOptionsWithoutControl) {
    QTemporaryDir dir;
    const QString far = dir.filePath("far.json");
    QFile f(far);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(R"({"type":"constant","name":"far","level_mm":5,"duration_s":5})");
    f.close();
    const Cli r = cli({"run", "--control", "displacement", "--setpoint", far, "--out", dir.filePath("x.csv")});
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(r.err.contains("beyond the reachable stroke")) << r.err.toStdString();
    const Cli u = cli({"run", "--setpoint", "setpoint-steps", "--out", dir.filePath("x.csv")});
    EXPECT_EQ(u.code, 2);
    EXPECT_TRUE(u.err.contains("--setpoint needs --control displacement")) << u.err.toStdString();
    EXPECT_FALSE(QFile::exists(dir.filePath("x.csv")));
}

TEST(CliControl, CalibrateControlWritesAGainsFileTheRunReads) {
    QTemporaryDir dir;
    const QString gains = dir.filePath("gains.json");
    const Cli c = cli({"calibrate", "control", "--evaluations", "6", "--out", gains});
    ASSERT_EQ(c.code, 0) << c.err.toStdString();
    const sma::ctrl::ControlGains g = sma::ctrl::loadGains(gains.toStdString());
    EXPECT_GT(g.Kp_V_per_mm, 0.0);
    EXPECT_TRUE(c.out.contains("report seed 11")) << c.out.toStdString();
}

TEST(CliControl, CalibrateControlTakesTheTargetsCostTunedOnSeed21AndNamesABadCost) {
    // Decision 54: --cost targets scores every control-targets wire on steps and the sine, tunes on
    // seed 21 and reports on seeds 22-25; the gains file keeps the start's other fields.
    const sma::ctrl::GainTuningOptions t = sma::ctrl::GainTuningOptions::targets();
    EXPECT_TRUE(t.targetsCost);
    EXPECT_EQ(t.tuneSeeds, (std::vector<std::uint64_t>{21}));
    EXPECT_EQ(t.reportSeeds, (std::vector<std::uint64_t>{22, 23, 24, 25}));
    EXPECT_EQ(sma::ctrl::targetWires().size(), 6u);
    QTemporaryDir dir;
    const Cli bad = cli({"calibrate", "control", "--cost", "sine", "--out", dir.filePath("g.json")});
    EXPECT_EQ(bad.code, 2);
    EXPECT_TRUE(bad.err.contains("--cost must be steps or targets")) << bad.err.toStdString();
    EXPECT_FALSE(QFile::exists(dir.filePath("g.json")));
}

TEST(CliControl, CalibrateControlWithTheTargetsCostPrintsTheSinesFiguresNextToTheSteps) {
    QTemporaryDir dir;
    const Cli c = cli({"calibrate", "control", "--cost", "targets", "--evaluations", "4", "--out", dir.filePath("g.json")});
    ASSERT_EQ(c.code, 0) << c.err.toStdString();
    for (const char* line : {"tuning seed, steps", "tuning seed, sine", "report seed 22, steps", "report seed 25, sine"})
        EXPECT_TRUE(c.out.contains(line)) << line << "\n" << c.out.toStdString();
}
