// A recorded CSV played back as a live rig: every row in order, at ×N speed or
// stepwise, and unreadable files reported with their name.
#include <gtest/gtest.h>

#include <QElapsedTimer>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "devices/replay/replay_rig.h"
#include "support/qt_wait.h"

using namespace sma::dev;
using sma::dev::test::spin;
using sma::dev::test::waitUntil;

namespace {

std::string writeRecording(const std::string& name, int rows, bool withR = true) {
    const auto path = std::filesystem::temp_directory_path() / name;
    std::ofstream f(path);
    f << "# format_version: 1\n";
    f << "t_s,V_cmd_V,V_T_V,V_sma_V" << (withR ? ",R_meas_ohm" : "") << ",delta_meas_mm\n";
    for (int i = 0; i < rows; ++i) {
        const double t = i * 0.01, V = 5.0, Vs = 4.0;
        f << t << "," << V << "," << V << "," << Vs;
        if (withR) f << "," << 20.0 + i * 0.001;
        f << "," << -0.01 * i << "\n";
    }
    return path.string();
}

struct Collect {
    QObject context;
    std::vector<RigSample> samples;
    std::vector<DeviceFault> faults;
    bool started = false, finished = false;
    explicit Collect(ReplayRig* r) {
        QObject::connect(r, &LiveRig::started, &context, [this] { started = true; });
        QObject::connect(r, &ReplayRig::finished, &context, [this] { finished = true; });
        QObject::connect(r, &LiveRig::fault, &context, [this](const DeviceFault& f) { faults.push_back(f); });
        QObject::connect(r, &LiveRig::samples, &context, [this](const RigBlockPtr& b) {
            samples.insert(samples.end(), b->samples.begin(), b->samples.end());
        });
    }
};

} // namespace

TEST(ReplayRig, PlaysEveryRowInOrderAtTheChosenSpeed) {
    const auto path = writeRecording("sma_replay_speed.csv", 301); // 3 s of data
    ReplayRig rig(path, 20.0);
    Collect c(&rig);
    QElapsedTimer t;
    t.start();
    rig.start();
    ASSERT_TRUE(waitUntil([&] { return c.finished; }, 3000));
    EXPECT_NEAR(t.elapsed() / 1000.0, 3.0 / 20.0, 0.12);
    ASSERT_EQ(c.samples.size(), 301u);
    for (std::size_t i = 0; i < c.samples.size(); ++i) ASSERT_EQ(c.samples[i].seq, i);
    EXPECT_DOUBLE_EQ(c.samples[100].R_meas_ohm, 20.1);
    EXPECT_DOUBLE_EQ(c.samples[100].delta_meas_mm, -1.0);
    EXPECT_EQ(rig.state(), RigState::Idle);
    std::filesystem::remove(path);
}

TEST(ReplayRig, StepsRowByRowWhenStepping) {
    const auto path = writeRecording("sma_replay_step.csv", 50);
    ReplayRig rig(path, 1.0);
    Collect c(&rig);
    rig.setStepping(true);
    rig.start();
    ASSERT_TRUE(waitUntil([&] { return c.started; }, 2000));
    spin(100);
    EXPECT_TRUE(c.samples.empty());
    rig.step(3);
    ASSERT_EQ(c.samples.size(), 3u);
    rig.step();
    ASSERT_EQ(c.samples.size(), 4u);
    EXPECT_DOUBLE_EQ(c.samples.back().t_s, 0.03);
    rig.step(1000);
    EXPECT_EQ(c.samples.size(), 50u);
    EXPECT_TRUE(c.finished);
    std::filesystem::remove(path);
}

TEST(ReplayRig, ComputesResistanceWhenTheRecordingHasNone) {
    const auto path = writeRecording("sma_replay_noR.csv", 5, false);
    ReplayRig rig(path, 100.0);
    Collect c(&rig);
    rig.start();
    ASSERT_TRUE(waitUntil([&] { return c.finished; }, 2000));
    ASSERT_EQ(c.samples.size(), 5u);
    EXPECT_NEAR(c.samples[0].R_meas_ohm, 20.0, 1e-12); // (4.2): 4 / (5 − 4) · 5 Ω
    std::filesystem::remove(path);
}

TEST(ReplayRig, SpeedIsLimitedToATenthToAHundred) {
    ReplayRig rig("unused.csv", 1000.0);
    EXPECT_DOUBLE_EQ(rig.speed(), 100.0);
    rig.setSpeed(0.1);
    EXPECT_DOUBLE_EQ(rig.speed(), 0.1);
    rig.setSpeed(0.01);
    EXPECT_DOUBLE_EQ(rig.speed(), 0.1);
}

TEST(ReplayRig, ReportsAMissingColumnNamingTheFile) {
    const auto path = std::filesystem::temp_directory_path() / "sma_replay_bad.csv";
    std::ofstream(path) << "t_s,V_T_V\n0,1\n";
    ReplayRig rig(path.string(), 1.0);
    Collect c(&rig);
    rig.start();
    ASSERT_TRUE(waitUntil([&] { return !c.faults.empty(); }, 2000));
    EXPECT_TRUE(c.faults[0].describe().contains("sma_replay_bad.csv"));
    EXPECT_TRUE(c.faults[0].message.contains("V_sma_V"));
    EXPECT_EQ(rig.state(), RigState::Faulted);
    std::filesystem::remove(path);
}

TEST(ReplayRig, RefusesSetPoints) {
    ReplayRig rig("unused.csv", 1.0);
    double applied = 0;
    QObject ctx;
    QObject::connect(&rig, &LiveRig::limitApplied, &ctx, [&](double, double a, const QString&) { applied = a; });
    rig.setDriveVoltage(5.0);
    EXPECT_TRUE(std::isnan(applied));
}

TEST(ReplayRig, SaysThatTheCutOffLastLineOfACrashedRecordingWasDropped) {
    // A session that died mid-line leaves a last line without its end of line; the reader
    // drops it, and the replay says so (the session logs the notice as an event and shows it).
    const auto path = writeRecording("sma_replay_cut.csv", 50);
    {
        std::ofstream f(path, std::ios::app);
        f << "0.5,5,5,4,20.05,-0.";  // no end of line
    }
    ReplayRig rig(path, 100.0);
    Collect c(&rig);
    std::vector<QString> notices;
    QObject::connect(&rig, &LiveRig::notice, &c.context, [&](const QString& t) { notices.push_back(t); });
    rig.start();
    ASSERT_TRUE(waitUntil([&] { return c.finished; }, 3000));
    ASSERT_EQ(notices.size(), 1u);
    EXPECT_TRUE(notices[0].contains("cut off")) << notices[0].toStdString();
    EXPECT_TRUE(c.faults.empty());
    EXPECT_EQ(c.samples.size(), 50u);
    std::filesystem::remove(path);
}
