#include <gtest/gtest.h>

#include <fstream>

#include <QFileInfo>
#include <QTemporaryDir>
#include <QThread>

#include <cmath>

#include "app/session/recording_columns.h"
#include "app/session/session_controller.h"
#include "io/recording_reader.h"
#include "json/json_value.h"
#include "session_test_support.h"
#include "../core/small_tmpfs.h"

using sma::app::SessionController;
using sma::app::SessionState;

namespace {
struct RunLog {
    bool finished = false, ok = false;
    QString reason;
    std::size_t measured = 0, estimated = 0;
    double maxCommand = 0;
};
void watch(SessionController& c, RunLog& log) {
    QObject::connect(&c, &SessionController::finished, [&log](bool ok, const QString& r) {
        log.finished = true;
        log.ok = ok;
        log.reason = r;
    });
    QObject::connect(&c, &SessionController::measured, [&log](const sma::dev::RigBlockPtr& b) {
        log.measured += b->samples.size();
        for (const auto& s : b->samples) log.maxCommand = std::max(log.maxCommand, s.V_cmd_V);
    });
    QObject::connect(&c, &SessionController::estimated,
                     [&log](const sma::app::EstimateBlockPtr& b) { log.estimated += b->estimates.size(); });
}
} // namespace

TEST(SessionController, ASimulatedRunRecordsEverySampleWithItsEstimateAndEndsAtZeroVolts) {
    QTemporaryDir dir;
    SessionController c;
    RunLog log;
    watch(c, log);
    ASSERT_TRUE(c.configure(sma::test::fastSimulatedRun(dir.path())).isEmpty());
    c.start();
    ASSERT_TRUE(sma::test::waitFor([&] { return log.finished; }, 90000));
    EXPECT_TRUE(log.ok) << log.reason.toStdString();
    EXPECT_EQ(c.state(), SessionState::Finished);
    EXPECT_GT(log.maxCommand, 5.0);
    EXPECT_EQ(log.measured, log.estimated); // nothing lost between device and filter
    EXPECT_EQ(c.stats().seqGaps, 0u);

    const auto rec = sma::readRecording(c.recordingPath().toStdString());
    EXPECT_EQ(rec.columns, sma::app::sessionColumns());
    EXPECT_EQ(rec.rows(), log.measured);
    EXPECT_GE(rec.rows(), 1150u); // 12 s at 100 Hz
    const auto& vcmd = *rec.column("V_cmd_V");
    EXPECT_EQ(vcmd.back(), 0.0);
    const auto& T = *rec.column("T_est_C");
    EXPECT_GT(*std::max_element(T.begin(), T.end()), 60.0); // the pulse heated the wire
    ASSERT_TRUE(rec.meta("params_json"));
    EXPECT_EQ(*rec.meta("filter"), "selfsense (q 1e-06, r 0.0025)");
    // The simulated rig sends var(R) with each sample (its sd grows as 1/V_T), so the filter's
    // innovations are consistent with it: mean NIS near 1 (with a constant r of 0.0025 it was ~5e4).
    const auto& nis = *rec.column("nis_1");
    const auto& Rvar = *rec.column("R_var_ohm2");
    const auto& R = *rec.column("R_meas_ohm");
    double sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < nis.size(); ++i)
        if (std::isfinite(R[i]) && std::isfinite(nis[i])) {
            EXPECT_TRUE(std::isfinite(Rvar[i])) << "row " << i;
            sum += nis[i];
            ++n;
        }
    ASSERT_GT(n, 500);
    EXPECT_GT(sum / n, 0.5);
    EXPECT_LT(sum / n, 2.0);

    const auto j = sma::json::parseFile(c.sessionJsonPath().toStdString(), sma::InputKind::SessionFile);
    EXPECT_EQ(j.find("status")->asString(), "finished");
    EXPECT_EQ(j.find("recording")->asString(), "run.csv");
    const auto back = sma::app::SessionSettings::fromJson(*j.find("settings"));
    EXPECT_EQ(sma::json::dump(back.toJson()), sma::json::dump(c.settings().toJson()));
    EXPECT_EQ(QFileInfo(c.recordingPath()).dir(), QFileInfo(c.sessionJsonPath()).dir());
}

TEST(SessionController, EmergencyStopSetsTheOutputToZeroAndTheRecordingSaysSo) {
    QTemporaryDir dir;
    SessionController c;
    RunLog log;
    watch(c, log);
    ASSERT_TRUE(c.configure(sma::test::fastSimulatedRun(dir.path(), 5.0, 30.0)).isEmpty());
    c.start();
    ASSERT_TRUE(sma::test::waitFor([&] { return c.stats().applied_V > 3.0; }));
    c.emergencyStop();
    EXPECT_EQ(c.state(), SessionState::Stopping);
    EXPECT_NE(c.rig()->state(), sma::dev::RigState::Running); // the rig stopped at once
    ASSERT_TRUE(sma::test::waitFor([&] { return log.finished; }));
    EXPECT_FALSE(log.ok);
    EXPECT_EQ(log.reason, "emergency stop");
    const auto rec = sma::readRecording(c.recordingPath().toStdString());
    EXPECT_EQ(rec.column("V_cmd_V")->back(), 0.0);
    bool sawEstop = false;
    for (const auto& e : rec.events) sawEstop |= e.text == "E-STOP";
    EXPECT_TRUE(sawEstop);
    const auto j = sma::json::parseFile(c.sessionJsonPath().toStdString(), sma::InputKind::SessionFile);
    EXPECT_EQ(j.find("status")->asString(), "emergency-stop");
    // Nothing more arrives from the rig afterwards.
    const std::size_t n = log.measured;
    sma::test::waitFor([] { return false; }, 300);
    EXPECT_EQ(log.measured, n);
}

TEST(SessionController, PauseCommandsZeroVoltsAndHoldsTheWaveformClock) {
    QTemporaryDir dir;
    SessionController c;
    RunLog log;
    watch(c, log);
    ASSERT_TRUE(c.configure(sma::test::fastSimulatedRun(dir.path(), 5.0, 30.0)).isEmpty());
    c.start();
    ASSERT_TRUE(sma::test::waitFor([&] { return c.waveformTime_s() > 4.0; }));
    c.pause();
    EXPECT_EQ(c.state(), SessionState::Paused);
    const double held = c.waveformTime_s();
    ASSERT_TRUE(sma::test::waitFor([&] { return c.stats().applied_V == 0.0; }, 5000)); // the rig confirms 0 V
    sma::test::waitFor([] { return false; }, 400);
    EXPECT_NEAR(c.waveformTime_s(), held, 1e-9);
    c.resume();
    ASSERT_TRUE(sma::test::waitFor([&] { return c.stats().applied_V > 1.0; }, 5000));
    c.stop();
    ASSERT_TRUE(sma::test::waitFor([&] { return log.finished; }));
    EXPECT_TRUE(log.ok);
    const auto rec = sma::readRecording(c.recordingPath().toStdString());
    EXPECT_EQ(rec.column("V_cmd_V")->back(), 0.0);
    bool pause = false, resume = false;
    for (const auto& e : rec.events) {
        pause |= e.text.rfind("pause", 0) == 0;
        resume |= e.text == "resume";
    }
    EXPECT_TRUE(pause && resume);
}

TEST(SessionController, TheWaveformRunsOnTheRigClockWhileTheGuiThreadIsBusy) {
    QTemporaryDir dir;
    SessionController c;
    RunLog log;
    watch(c, log);
    // ×2 real time: the 0 -> 6 V ramp (2 V/s) takes 1.5 s of wall time.
    auto settings = sma::test::fastSimulatedRun(dir.path(), 2.0, 12.0);
    settings.waveform.setAcross(sma::Waveform::Across::WireR0);  // compared with the command itself
    ASSERT_TRUE(c.configure(settings).isEmpty());
    c.start();
    ASSERT_TRUE(sma::test::waitFor([&] { return c.waveformTime_s() > 0.6; }, 10000));
    QThread::msleep(300);  // this thread (the GUI's) busy for 0.6 s of the ramp, under the stall limit
    ASSERT_TRUE(sma::test::waitFor([&] { return c.waveformTime_s() > 3.5; }, 10000));
    c.stop();
    ASSERT_TRUE(sma::test::waitFor([&] { return log.finished; }));
    EXPECT_TRUE(log.ok) << log.reason.toStdString();
    const auto rec = sma::readRecording(c.recordingPath().toStdString());
    const auto& t = *rec.column("t_s");
    const auto& V = *rec.column("V_cmd_V");
    int n = 0;
    double worst = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
        if (t[i] > 0.1 && t[i] < 2.9) {
            worst = std::max(worst, std::abs(V[i] - settings.waveform.voltage(t[i])));
            ++n;
        }
    ASSERT_GT(n, 250);
    // One device block (5 ms of wall time, 10 ms here) behind at most; a waveform clock that
    // waited for this thread would have held the voltage flat for 0.6 s (1.2 V).
    EXPECT_LT(worst, 0.15);
}

TEST(SessionController, OperatorEventsAreStoredInTheRecording) {
    QTemporaryDir dir;
    SessionController c;
    RunLog log;
    watch(c, log);
    ASSERT_TRUE(c.configure(sma::test::fastSimulatedRun(dir.path(), 20.0, 6.0)).isEmpty());
    c.start();
    ASSERT_TRUE(sma::test::waitFor([&] { return c.waveformTime_s() > 2.0; }));
    c.addEvent("wire touched the frame");
    ASSERT_TRUE(sma::test::waitFor([&] { return log.finished; }));
    const auto rec = sma::readRecording(c.recordingPath().toStdString());
    bool found = false;
    for (const auto& e : rec.events)
        if (e.text == "wire touched the frame") {
            found = true;
            EXPECT_GT(e.t_s, 2.0);
        }
    EXPECT_TRUE(found);
}

TEST(SessionController, AReplayLogsWhatTheReaderDroppedFromACrashedRecording) {
    QTemporaryDir dir;
    QString crashed;
    {
        SessionController c;
        RunLog log;
        watch(c, log);
        ASSERT_TRUE(c.configure(sma::test::fastSimulatedRun(dir.path(), 20.0, 3.0)).isEmpty());
        c.start();
        ASSERT_TRUE(sma::test::waitFor([&] { return log.finished; }));
        crashed = c.recordingPath();
    }
    {
        std::ofstream f(crashed.toStdString(), std::ios::app);
        f << "3.5,1.0,1.0,0.9";  // the machine died mid-line
    }
    auto s = sma::test::fastSimulatedRun(dir.path());
    s.rig.kind = sma::app::RigChoice::Kind::Replay;
    s.rig.replayFile = crashed.toStdString();
    s.rig.speed = 100.0;
    SessionController c;
    RunLog log;
    watch(c, log);
    ASSERT_TRUE(c.configure(s).isEmpty());
    c.start();
    ASSERT_TRUE(sma::test::waitFor([&] { return log.finished; }));
    const auto rec = sma::readRecording(c.recordingPath().toStdString());
    bool found = false;
    for (const auto& e : rec.events) found = found || (e.text.find("notice: replay:") == 0 && e.text.find("cut off") != std::string::npos);
    EXPECT_TRUE(found);
}

TEST(SessionController, RefusesSettingsThatCannotRunNamingTheField) {
    SessionController c;
    auto s = sma::app::SessionSettings::defaults();
    s.filter.name = "kalman-magic";
    s.filter.settings.r = -1;
    const QStringList p = c.configure(s);
    ASSERT_EQ(p.size(), 2);
    EXPECT_TRUE(p[0].startsWith("filter: 'kalman-magic'"));
    EXPECT_TRUE(p[1].startsWith("filter.r"));
}

TEST(SessionSettings, RoundTripsThroughJsonExactly) {
    auto s = sma::app::SessionSettings::defaults();
    s.rig.kind = sma::app::RigChoice::Kind::RigFile;
    s.rig.rigFile = "rigs/x.json";
    s.rig.daqPort = "/dev/pts/7";
    s.rig.speed = 2.5;
    s.filter.name = "ekf-implicit";
    s.filter.settings.q = 3e-7;
    s.params.material.Ms = 59.5;
    s.system = sma::SystemKind::Beam;
    s.rig.plantDeviation = {0.9, 1.0, 5.0, 0.0, 1.05};
    const auto j = s.toJson();
    const auto back = sma::app::SessionSettings::fromJson(j);
    EXPECT_EQ(sma::json::dump(back.toJson()), sma::json::dump(j));
    EXPECT_TRUE(back.paramsEdited());
    auto bad = j;
    bad["filter"].set("q", "lots");
    try {
        sma::app::SessionSettings::fromJson(bad);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()), "session.filter.q: must be a number");
    }
    EXPECT_EQ(back.rig.plantDeviation.stiffScale, 1.05);
    auto badWire = j;
    badWire["rig"]["simulated_wire"].set("h_scale", -1.0);
    try {
        sma::app::SessionSettings::fromJson(badWire);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()), "session.rig.simulated_wire.h_scale (-1) must be in (0, 10]");
    }
}

TEST(SessionController, ASimulatedRunWithRecordTruthCarriesThePlantsTruthColumns) {
    QTemporaryDir dir;
    SessionController c;
    RunLog log;
    watch(c, log);
    auto s = sma::test::fastSimulatedRun(dir.path());
    s.rig.recordTruth = true;
    ASSERT_TRUE(c.configure(s).isEmpty());
    c.start();
    ASSERT_TRUE(sma::test::waitFor([&] { return log.finished; }, 90000));
    ASSERT_TRUE(log.ok) << log.reason.toStdString();
    const auto rec = sma::readRecording(c.recordingPath().toStdString());
    EXPECT_EQ(rec.columns, sma::app::sessionColumns(true));
    const auto* Ttrue = rec.column("T_true_C");
    const auto* dTrue = rec.column("delta_true_mm");
    const auto* dMeas = rec.column("delta_meas_mm");
    ASSERT_TRUE(Ttrue && dTrue && dMeas);
    double hottest = 0, worst = 0;
    for (std::size_t i = 0; i + 1 < rec.rows(); ++i) {  // the last row is the closing 0 V command
        ASSERT_TRUE(std::isfinite((*Ttrue)[i])) << "row " << i;
        hottest = std::max(hottest, (*Ttrue)[i]);
        worst = std::max(worst, std::abs((*dTrue)[i] - (*dMeas)[i]));
    }
    EXPECT_GT(hottest, 60.0);
    // The simulated laser reads the truth within its noise and one 10-bit step (0.12 mm at 25 mm/V).
    EXPECT_LT(worst, 0.15);
}

TEST(SessionController, ADiskThatFillsMidRunStopsItAndTheRecordingStillEndsAtZeroVolts) {
    sma::test::SmallTmpfs fs("160k");
    if (!fs.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
    SessionController c;
    RunLog log;
    watch(c, log);
    ASSERT_TRUE(c.configure(sma::test::fastSimulatedRun(QString::fromStdString(fs.dir), 20.0, 120.0)).isEmpty());
    c.start();
    ASSERT_TRUE(sma::test::waitFor([&] { return log.finished; }, 120000));
    EXPECT_FALSE(log.ok);
    EXPECT_NE(log.reason.indexOf("disk full"), -1) << log.reason.toStdString();
    EXPECT_GT(log.maxCommand, 3.0); // it was heating when the disk filled
    const auto rec = sma::readRecording(c.recordingPath().toStdString());
    ASSERT_GT(rec.rows(), 10u);
    EXPECT_EQ(rec.column("V_cmd_V")->back(), 0.0);
    bool stop = false;
    for (const auto& e : rec.events) stop |= e.text.rfind("stop: recording failed", 0) == 0;
    EXPECT_TRUE(stop);
    EXPECT_LT(rec.column("t_s")->back(), 100.0); // it stopped early, not at the waveform's end
}
