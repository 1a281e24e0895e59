// Closed-loop displacement control in the session (issue 23): the loop runs on the rig's I/O
// thread, records its columns, falls back to 0 V on an unhealthy estimate, stops at 0 V on an
// E-STOP and on a fault exactly as a waveform run, and a stalled GUI thread does not hold it.
#include <gtest/gtest.h>

#include <QFile>
#include <QTemporaryDir>
#include <QThread>

#include <cmath>
#include <set>

#include "app/session/session_controller.h"
#include "control/setpoint_profile.h"
#include "io/recording_reader.h"
#include "json/json_value.h"
#include "session_test_support.h"

using sma::app::SessionController;
using sma::app::SessionState;

namespace {
// Half the stroke for `duration_s`, on the simulated spring rig.
sma::app::SessionSettings controlRun(const QString& dir, double speed, double duration_s) {
    sma::app::SessionSettings s = sma::test::fastSimulatedRun(dir, speed, duration_s);
    s.control.enabled = true;
    s.control.setpointSpec = "half";
    s.control.setpoint = sma::ctrl::SetpointProfile::fromJson(sma::json::parse(
        R"({"type":"constant","name":"half","level_stroke":0.5,"duration_s":)" + std::to_string(duration_s) + "}"));
    s.rig.recordTruth = true;
    return s;
}

struct Finish {
    bool done = false, ok = false;
    QString reason;
};
void watch(SessionController& c, Finish& f) {
    QObject::connect(&c, &SessionController::finished, [&f](bool ok, const QString& r) {
        f.done = true;
        f.ok = ok;
        f.reason = r;
    });
}
bool hasEvent(const sma::Recording& rec, const std::string& prefix) {
    for (const auto& e : rec.events)
        if (e.text.rfind(prefix, 0) == 0) return true;
    return false;
}
} // namespace

TEST(SessionControl, AControlRunTracksTheSetPointAndRecordsItsColumns) {
    QTemporaryDir dir;
    SessionController c;
    Finish f;
    watch(c, f);
    auto s = controlRun(dir.path(), 1.0, 25.0);
    s.rig.asFastAsPossible = true;
    ASSERT_TRUE(c.configure(s).isEmpty());
    c.start();
    ASSERT_TRUE(sma::test::waitFor([&] { return f.done; }, 120000));
    EXPECT_TRUE(f.ok) << f.reason.toStdString();
    EXPECT_EQ(f.reason, "set-point complete");
    const auto rec = sma::readRecording(c.recordingPath().toStdString());
    const auto* ref = rec.column("delta_ref_mm");
    const auto* u = rec.column("u_ctrl_V");
    const auto* mode = rec.column("ctrl_mode");
    ASSERT_TRUE(ref && u && mode);
    EXPECT_EQ(rec.columns.back(), "ctrl_mode");
    const auto& t = *rec.column("t_s");
    const auto& truth = *rec.column("delta_true_mm");
    const auto& V = *rec.column("V_cmd_V");
    double err2 = 0;
    int n = 0;
    for (std::size_t i = 0; i + 1 < t.size(); ++i) {
        ASSERT_LE(V[i], 9.0 + 1e-9);  // the rig's voltage limit
        if (t[i] > 15.0 && t[i] < 24.9) {
            ASSERT_EQ((*mode)[i], 1.0);
            err2 += std::pow(truth[i] - (*ref)[i], 2);
            ++n;
        }
    }
    ASSERT_GT(n, 900);
    EXPECT_LT(std::sqrt(err2 / n), 0.05) << "the true displacement holds half the stroke";
    EXPECT_EQ(V.back(), 0.0);
    EXPECT_TRUE(rec.meta("control_json").has_value());
    EXPECT_TRUE(hasEvent(rec, "control: displacement"));
}

TEST(SessionControl, AnUnhealthyEstimateDropsToZeroVoltsWithinTwoPointOneSeconds) {
    QTemporaryDir dir;
    SessionController c;
    Finish f;
    watch(c, f);
    auto s = controlRun(dir.path(), 1.0, 8.0);
    s.rig.asFastAsPossible = true;
    s.control.gains.bandLimit_mm = 1e-3;  // no estimate is that sure: unhealthy from the first sample
    ASSERT_TRUE(c.configure(s).isEmpty());
    c.start();
    ASSERT_TRUE(sma::test::waitFor([&] { return f.done; }, 60000));
    const auto rec = sma::readRecording(c.recordingPath().toStdString());
    const auto& t = *rec.column("t_s");
    const auto& V = *rec.column("V_cmd_V");
    const auto& mode = *rec.column("ctrl_mode");
    const auto& sd = *rec.column("delta_sd_mm");
    double heated = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] < 1.0) heated = std::max(heated, V[i]);
        if (t[i] >= 2.1) {
            ASSERT_EQ(V[i], 0.0) << "at t = " << t[i];
            if (std::isfinite(mode[i])) {
                ASSERT_EQ(mode[i], 3.0) << "at t = " << t[i];
            }
        }
    }
    EXPECT_GT(heated, 1.0) << "it heated before it fell back";
    EXPECT_GT(4 * sd[10], 1e-3);
    EXPECT_TRUE(hasEvent(rec, "notice: control: the estimate is unhealthy (±2σ band"));
}

TEST(SessionControl, EmergencyStopDuringControlGivesZeroVoltsAsInWaveformMode) {
    QTemporaryDir dir;
    SessionController c;
    Finish f;
    watch(c, f);
    ASSERT_TRUE(c.configure(controlRun(dir.path(), 5.0, 30.0)).isEmpty());
    c.start();
    ASSERT_TRUE(sma::test::waitFor([&] { return c.stats().applied_V > 2.0; }, 30000));
    c.emergencyStop();
    EXPECT_NE(c.rig()->state(), sma::dev::RigState::Running);
    ASSERT_TRUE(sma::test::waitFor([&] { return f.done; }));
    EXPECT_FALSE(f.ok);
    EXPECT_EQ(f.reason, "emergency stop");
    const auto rec = sma::readRecording(c.recordingPath().toStdString());
    EXPECT_EQ(rec.column("V_cmd_V")->back(), 0.0);
    EXPECT_TRUE(hasEvent(rec, "E-STOP"));
}

TEST(SessionControl, AHostStallFaultDuringControlCutsTheHeating) {
    QTemporaryDir dir;
    SessionController c;
    Finish f;
    watch(c, f);
    ASSERT_TRUE(c.configure(controlRun(dir.path(), 2.0, 30.0)).isEmpty());
    c.start();
    ASSERT_TRUE(sma::test::waitFor([&] { return c.stats().applied_V > 2.0; }, 30000));
    // The GUI thread takes no samples for longer than 4 x the rig's 0.5 s: under control the
    // worker's beat keeps a late GUI from counting as a lost host, not one that hangs.
    QThread::msleep(2500);
    ASSERT_TRUE(sma::test::waitFor([&] { return f.done; }));
    EXPECT_FALSE(f.ok);
    EXPECT_EQ(c.state(), SessionState::Faulted);
    ASSERT_TRUE(c.lastFault().has_value());
    EXPECT_EQ(c.lastFault()->kind, sma::dev::FaultKind::HostStalled);
    const auto rec = sma::readRecording(c.recordingPath().toStdString());
    EXPECT_EQ(rec.column("V_cmd_V")->back(), 0.0);
}

// The built-in rig (host_stall_s 0.5): a 500 ms GUI stall under control is no host loss (the
// worker thread's beat, docs/control.md) and the loop goes on acting meanwhile.
TEST(SessionControl, AGuiStallDoesNotHoldTheCommands) {
    QTemporaryDir dir;
    SessionController c;
    Finish f;
    watch(c, f);
    auto s = controlRun(dir.path(), 1.0, 6.0);
    s.rig.recordTruth = false;
    ASSERT_TRUE(c.configure(s).isEmpty());
    c.start();
    ASSERT_TRUE(sma::test::waitFor([&] { return c.waveformTime_s() > 2.5; }, 20000));
    const double t0 = c.waveformTime_s();
    QThread::msleep(500);  // the GUI thread (this one) stalls for 500 ms
    ASSERT_TRUE(sma::test::waitFor([&] { return f.done; }, 20000));
    EXPECT_TRUE(f.ok) << f.reason.toStdString();
    EXPECT_FALSE(c.lastFault().has_value()) << c.lastFault()->describe().toStdString();
    const auto rec = sma::readRecording(c.recordingPath().toStdString());
    const auto& t = *rec.column("t_s");
    const auto& V = *rec.column("V_cmd_V");
    const auto& u = *rec.column("u_ctrl_V");
    std::set<double> during;
    std::size_t n = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
        if (t[i] > t0 + 0.05 && t[i] < t0 + 0.45) {
            during.insert(V[i]);
            ++n;
            ASSERT_TRUE(std::isfinite(u[i]));
        }
    ASSERT_GT(n, 30u);
    // The loop went on acting at the block rate (8 blocks in 0.4 s) while this thread slept: a
    // loop on the GUI thread would have left one command standing.
    EXPECT_GE(during.size(), 5u);
}
