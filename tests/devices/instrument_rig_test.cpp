// The rig as the app sees it: the simulated rig end to end, and every safety
// path (limits, over-temperature, stop, e-stop, device loss) with real driver
// code against fake boards and the SCPI emulator.
#include <gtest/gtest.h>

#include <cmath>

#include <QThread>

#include "devices/common/host_heartbeat.h"
#include "devices/daq/serial_daq.h"
#include "devices/psu/analog_programmed_supply.h"
#include "devices/psu/scpi_power_supply.h"
#include "devices/rig/instrument_rig.h"
#include "devices/factory/rig_factory.h"
#include "devices/simulated/simulated_daq.h"
#include "support/fake_daq_board.h"
#include "support/qt_wait.h"
#include "support/scpi_emulator_process.h"

using namespace sma::dev;
using sma::dev::test::FakeDaqBoard;
using sma::dev::test::ScpiEmulatorProcess;
using sma::dev::test::spin;
using sma::dev::test::waitUntil;

namespace {

struct RigWatch {
    QObject context;
    std::vector<RigSample> samples;
    std::vector<DeviceFault> faults;
    std::vector<std::tuple<double, double, QString>> limits;
    bool started = false, stopped = false;
    explicit RigWatch(LiveRig* r) {
        QObject::connect(r, &LiveRig::started, &context, [this] { started = true; });
        QObject::connect(r, &LiveRig::stopped, &context, [this] { stopped = true; });
        QObject::connect(r, &LiveRig::samples, &context, [this](const RigBlockPtr& b) {
            samples.insert(samples.end(), b->samples.begin(), b->samples.end());
        });
        QObject::connect(r, &LiveRig::fault, &context, [this](const DeviceFault& f) { faults.push_back(f); });
        QObject::connect(r, &LiveRig::limitApplied, &context,
                         [this](double a, double b, const QString& why) { limits.emplace_back(a, b, why); });
    }
    double lastSampleT() const { return samples.empty() ? -1 : samples.back().t_s; }
};

RigConfig fastSimulated() {
    RigConfig c = defaultSimulatedRig();
    c.simulation.realTime = false;
    c.simulation.noiseVT_V = c.simulation.noiseVsma_V = 0.0;
    c.simulation.noiseLaser_V = 0.0;
    return c;
}

// These tests check the commanded volts themselves: a program across wire + R0 is commanded as is.
sma::Waveform acrossSupply(sma::Waveform w) {
    w.setAcross(sma::Waveform::Across::WireR0);
    return w;
}

RigConfig arduinoRig(const FakeDaqBoard& b) {
    RigConfig c = defaultSimulatedRig();
    c.daqKind = RigConfig::DaqKind::Arduino;
    c.daq.port = QString::fromStdString(b.path());
    return c;
}

} // namespace

TEST(AnalogProgrammedSupply, MapsVoltsToTheDaqOutputThroughGain4) {
    FakeDaqBoard board;
    SerialDaqConfig cfg;
    cfg.port = QString::fromStdString(board.path());
    SerialDaq daq(cfg);
    AnalogProgrammedSupply psu(&daq, AnalogDriveConfig{});
    EXPECT_DOUBLE_EQ(psu.fractionFor(10.0), 0.5); // 10 V / (4 × 5 V)
    EXPECT_DOUBLE_EQ(psu.fractionFor(7.0), 0.35);
    EXPECT_DOUBLE_EQ(psu.fractionFor(-3.0), 0.0);
    EXPECT_DOUBLE_EQ(psu.fractionFor(100.0), 1.0);
}

TEST(SimulatedRig, StreamsConditionedSamplesThatMatchThePlant) {
    auto rig = makeRig(fastSimulated());
    RigWatch w(rig.get());
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return w.started; }, 3000));
    rig->setDriveVoltage(8.0);
    ASSERT_TRUE(waitUntil([&] { return w.lastSampleT() > 8.0; }, 20000));
    rig->stop();
    ASSERT_GT(w.samples.size(), 500u);
    for (std::size_t i = 1; i < 200; ++i) ASSERT_NEAR(w.samples[i].t_s - w.samples[i - 1].t_s, 0.01, 1e-9);
    const RigSample& s = w.samples.back();
    EXPECT_NEAR(s.V_cmd_V, 8.0, 0.01);
    EXPECT_NEAR(s.V_T_V, 8.0, 0.02);           // 10-bit quantization after the ÷2 divider
    EXPECT_GT(s.R_meas_ohm, 10.0);             // (4.2) on a real wire resistance
    EXPECT_LT(s.R_meas_ohm, 40.0);
    EXPECT_NEAR(s.V_sma_V / s.V_T_V, s.R_meas_ohm / (s.R_meas_ohm + 5.0), 1e-9);
    EXPECT_GT(s.T_est_C, 40.0);                // the interlock's estimate heats up
    // Heated well past As the wire contracts: the laser sees the spring move.
    EXPECT_GT(std::abs(s.delta_meas_mm), 0.5);
    EXPECT_TRUE(w.faults.empty());
}

TEST(SimulatedRig, RunsInRealTimeTimesSpeed) {
    RigConfig c = defaultSimulatedRig();
    c.simulation.speed = 10.0;
    auto rig = makeRig(c);
    RigWatch w(rig.get());
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return w.started; }, 3000));
    QElapsedTimer t;
    t.start();
    spin(500);
    const double wall = t.elapsed() / 1000.0;
    rig->stop();
    EXPECT_NEAR(w.lastSampleT(), wall * 10.0, 1.0);
}

TEST(SimulatedRig, ClampsASetPointAboveTheLimitAndReportsIt) {
    RigConfig c = fastSimulated();
    c.limits.maxVoltage_V = 7.0;
    c.limits.maxCurrent_A = 10.0;
    auto rig = makeRig(c);
    RigWatch w(rig.get());
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return w.started; }, 3000));
    rig->setDriveVoltage(9.0);
    // Limited on the DAQ's thread, reported back.
    ASSERT_TRUE(waitUntil([&] { return !w.limits.empty(); }, 2000));
    ASSERT_EQ(w.limits.size(), 1u) << std::get<2>(w.limits.back()).toStdString();
    EXPECT_DOUBLE_EQ(std::get<1>(w.limits[0]), 7.0);
    EXPECT_TRUE(std::get<2>(w.limits[0]).contains("7.000 V limit"));
    ASSERT_TRUE(waitUntil([&] { return !w.samples.empty() && w.samples.back().V_cmd_V > 6.9; }, 10000));
    EXPECT_NEAR(w.samples.back().V_cmd_V, 7.0, 0.01);
    rig->stop();
}

TEST(SimulatedRig, OverTemperatureHoldsTheHeatingBackAtTheLimit) {
    RigConfig c = fastSimulated();
    c.limits.maxWireTemperature_C = 45.0;
    auto rig = makeRig(c);
    RigWatch w(rig.get());
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return w.started; }, 3000));
    rig->setDriveVoltage(6.0);
    ASSERT_TRUE(waitUntil([&] {
        return std::any_of(w.limits.begin(), w.limits.end(),
                           [](auto& l) { return std::get<2>(l).contains("temperature"); });
    }, 20000));
    // From the report on, the rig's estimate stays at the limit (the heating held back to the
    // power that keeps it there, or cut to 0 V by the latch), far below what 6 V would reach.
    const std::size_t from = w.samples.size();
    ASSERT_TRUE(waitUntil([&] { return w.samples.size() > from + 1000; }, 10000));
    double hottest = 0, meanV = 0;
    for (std::size_t i = from; i < w.samples.size(); ++i) {
        hottest = std::max(hottest, w.samples[i].T_est_C);
        meanV += w.samples[i].V_cmd_V;
    }
    meanV /= double(w.samples.size() - from);
    // Lock step keeps the plant within 0.1 s (simulated) of the rig's decisions.
    EXPECT_LT(hottest, 45.0 + 1.0);
    EXPECT_GT(hottest, 45.0 - 3.0);
    EXPECT_LT(meanV, 4.0);
    rig->stop();
}

TEST(SimulatedRig, AnApplicationThatStopsRespondingGetsTheHeatingCutByTheRig) {
    RigConfig c = defaultSimulatedRig();  // real time: the DAQ thread goes on while this one sleeps
    c.limits.hostStall_s = 0.3;
    auto rig = makeRig(c);
    RigWatch w(rig.get());
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return w.started; }, 3000));
    rig->setDriveVoltage(6.0);
    spin(600);  // a host that keeps up never trips it
    ASSERT_TRUE(w.faults.empty()) << w.faults.front().describe().toStdString();
    ASSERT_FALSE(w.samples.empty());
    ASSERT_NEAR(w.samples.back().V_cmd_V, 6.0, 0.01);

    QThread::msleep(1000);  // the "GUI" hangs: no block is taken, nothing acknowledged
    // Still marked running here (the fault waits in this thread's queue), yet a set-point
    // the session sends on waking is not applied.
    rig->setDriveVoltage(6.0);
    ASSERT_TRUE(waitUntil([&] { return !w.faults.empty() && !w.limits.empty(); }, 2000));
    const DeviceFault& f = w.faults.front();
    EXPECT_EQ(f.kind, FaultKind::HostStalled);
    EXPECT_TRUE(f.fatal);
    EXPECT_TRUE(f.message.contains("0 V")) << f.message.toStdString();
    EXPECT_EQ(rig->state(), RigState::Faulted);
    ASSERT_FALSE(w.limits.empty());
    EXPECT_DOUBLE_EQ(std::get<1>(w.limits.back()), 0.0);
    // The DAQ applied 0 V about 0.3 s into the hang: the rest of it was recorded at 0 V, and
    // nothing after the cut is heated again.
    spin(200);
    std::size_t cut = 0;
    for (std::size_t i = 0; i < w.samples.size() && !cut; ++i)
        if (w.samples[i].V_cmd_V == 0.0 && i > 0 && w.samples[i - 1].V_cmd_V > 5.9) cut = i;
    ASSERT_GT(cut, 0u);
    for (std::size_t i = cut; i < w.samples.size(); ++i) ASSERT_EQ(w.samples[i].V_cmd_V, 0.0) << i;
    EXPECT_GT(w.samples.size() - cut, 30u);
    rig->stop();
}

TEST(SimulatedRig, PlaysAProgramOnTheDeviceClockWhileTheGuiThreadIsBusy) {
    RigConfig c = defaultSimulatedRig();  // real time
    auto rig = makeRig(c);
    RigWatch w(rig.get());
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return w.started; }, 3000));
    rig->playProgram(acrossSupply(sma::Waveform::pwl({{0.0, 0.0}, {1.0, 5.0}}, 1.5)));  // 5 V/s ramp, 0 V after 1.5 s
    spin(200);
    QThread::msleep(350);  // busy, but under the 0.5 s stall limit: the ramp must go on meanwhile
    spin(1600);
    ASSERT_TRUE(w.faults.empty()) << w.faults.front().describe().toStdString();
    ASSERT_GT(w.samples.size(), 150u);
    const auto W = sma::Waveform::pwl({{0.0, 0.0}, {1.0, 5.0}}, 1.5);
    int checked = 0;
    double sumDev = 0, vAt25 = NAN, vAt50 = NAN;
    // Blocks the rig sent before it took the program (queued to its thread after start) have no
    // program time; a loaded machine lets more than one through. From the first with one on, every
    // sample has it.
    std::size_t first = 0;
    while (first < w.samples.size() && !std::isfinite(w.samples[first].program_t_s)) ++first;
    ASSERT_LT(first, 10u) << "the program started late";
    ASSERT_GT(w.samples.size(), first + 150u);
    for (std::size_t i = first + 1; i < w.samples.size(); ++i) {
        const RigSample& s = w.samples[i];
        ASSERT_TRUE(std::isfinite(s.program_t_s)) << i;
        ASSERT_GE(s.program_t_s, w.samples[i - 1].program_t_s);
        // One set-point per device block: a sample shows the program's voltage at the end of
        // the block before its own (10 ms normally; up to 0.1 s when a loaded machine makes
        // the simulation catch up in one block).
        const double t = s.program_t_s;
        if (t > 0.15 && t < 0.95) {
            EXPECT_LE(s.V_cmd_V, W.voltage(t) + 0.01) << "t " << t;
            EXPECT_GE(s.V_cmd_V, W.voltage(t - 0.1) - 0.01) << "t " << t;
            sumDev += std::abs(s.V_cmd_V - W.voltage(t));
            ++checked;
        }
        if (std::isnan(vAt25) && t >= 0.25) vAt25 = s.V_cmd_V;
        if (std::isnan(vAt50) && t >= 0.50) vAt50 = s.V_cmd_V;
        if (t > 1.6) {
            EXPECT_EQ(s.V_cmd_V, 0.0) << "after the end, t " << t;
        }
    }
    ASSERT_GT(checked, 60);
    // Typically one block (0.05 V) behind; a loaded machine's catch-up blocks add to it (0.0601 at a
    // load of 10 on the 2 cores), so the mean is held under two blocks: the per-sample bounds above
    // are the contract.
    EXPECT_LT(sumDev / checked, 0.1);
    EXPECT_GT(vAt50 - vAt25, 1.0);      // it rose while this thread slept (0.2-0.55 s)
    // Program time follows the device clock one to one.
    const RigSample& a = w.samples[first + 20];
    const RigSample& b = w.samples[first + 80];
    EXPECT_NEAR(b.program_t_s - a.program_t_s, b.t_s - a.t_s, 1e-9);
    rig->stop();
}

TEST(SimulatedRig, AHeldProgramIsAtZeroVoltsAndItsTimeStands) {
    // Real time: the rig's program time keeps pace with what this thread sees. As fast as
    // possible, one 5 ms pass of waitUntil's event processing holds many lock-step rounds, so
    // its checks would come seconds of simulated time late.
    auto rig = makeRig(defaultSimulatedRig());
    RigWatch w(rig.get());
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return w.started; }, 3000));
    rig->playProgram(acrossSupply(sma::Waveform::constant(4.0, 100.0)));
    const auto lastV = [&] { return w.samples.empty() ? -1.0 : w.samples.back().V_cmd_V; };
    ASSERT_TRUE(waitUntil([&] { return std::abs(lastV() - 4.0) < 0.01 && w.lastSampleT() > 0.3; }, 5000));
    rig->holdProgram(true);
    ASSERT_TRUE(waitUntil([&] { return lastV() == 0.0; }, 2000));
    const double heldAt = w.samples.back().program_t_s;
    const double lagAt = w.samples.back().t_s - heldAt;
    spin(400);
    const RigSample held = w.samples.back();
    EXPECT_EQ(held.V_cmd_V, 0.0);
    EXPECT_GT(held.t_s - held.program_t_s, lagAt + 0.3);  // the samples went on meanwhile
    EXPECT_NEAR(held.program_t_s, heldAt, 1e-9);  // the time stands while held
    rig->holdProgram(false);
    ASSERT_TRUE(waitUntil([&] { return std::abs(lastV() - 4.0) < 0.01; }, 2000));
    ASSERT_TRUE(waitUntil([&] { return w.samples.back().program_t_s > heldAt + 0.3; }, 2000));
    // A set-point ends the program.
    rig->setDriveVoltage(1.0);
    ASSERT_TRUE(waitUntil([&] { return std::abs(lastV() - 1.0) < 0.01 && std::isnan(w.samples.back().program_t_s); },
                          2000));
    EXPECT_TRUE(w.faults.empty());
    rig->stop();
}

TEST(SimulatedRig, SetPointsAreRefusedWhenNotRunning) {
    auto rig = makeRig(fastSimulated());
    RigWatch w(rig.get());
    rig->setDriveVoltage(3.0);
    ASSERT_EQ(w.limits.size(), 1u);
    EXPECT_DOUBLE_EQ(std::get<1>(w.limits[0]), 0.0);
}

TEST(ArduinoRig, StopSetsTheOutputToZeroBeforeTheStreamStops) {
    FakeDaqBoard board;
    auto rig = makeRig(arduinoRig(board));
    RigWatch w(rig.get());
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return w.started; }, 3000));
    rig->setDriveVoltage(6.0); // 6 V / 20 V full scale = 0.3 → duty 307
    ASSERT_TRUE(waitUntil([&] { return board.duty() == 307; }, 2000));
    ASSERT_TRUE(waitUntil([&] { return !w.samples.empty() && w.samples.back().V_cmd_V > 5.9; }, 2000));
    rig->stop();
    ASSERT_TRUE(waitUntil([&] { return board.duty() == 0 && !board.streaming(); }, 2000));
    auto cmds = board.commands();
    std::size_t firstStop = cmds.size(), lastNonZero = 0;
    for (std::size_t i = 0; i < cmds.size(); ++i) {
        if (cmds[i].cmd == 'X' && firstStop == cmds.size()) firstStop = i;
        if (cmds[i].cmd == 'O' && cmds[i].arg != 0u) lastNonZero = i;
    }
    ASSERT_LT(firstStop, cmds.size());
    bool zeroBeforeStop = false;
    for (std::size_t i = lastNonZero; i < firstStop; ++i)
        zeroBeforeStop |= cmds[i].cmd == 'O' && cmds[i].arg == 0u;
    EXPECT_TRUE(zeroBeforeStop);
    EXPECT_TRUE(w.stopped);
}

// The board's standalone-program frames reach the rig's notices (the session's log and recording).
TEST(ArduinoRig, PassesTheBoardsStandaloneProgramFramesOnAsNotices) {
    FakeDaqBoard board;
    auto rig = makeRig(arduinoRig(board));
    RigWatch w(rig.get());
    std::vector<QString> notices;
    QObject::connect(rig.get(), &LiveRig::notice, &w.context, [&](const QString& t) { notices.push_back(t); });
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return w.started; }, 3000));
    board.sendRaw(sma::dev::proto::encodeDeviceMessage(9, sma::dev::proto::StandaloneMsg{true, "TIME", 30000}));
    ASSERT_TRUE(waitUntil([&] { return !notices.empty(); }, 2000));
    EXPECT_TRUE(notices[0].contains("standalone program ended after 30 s")) << notices[0].toStdString();
    EXPECT_TRUE(w.faults.empty());
    rig->stop();
}

TEST(ArduinoRig, EmergencyStopZeroesTheOutputAndIsReported) {
    FakeDaqBoard board;
    auto rig = makeRig(arduinoRig(board));
    RigWatch w(rig.get());
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return w.started; }, 3000));
    rig->setDriveVoltage(5.0);
    ASSERT_TRUE(waitUntil([&] { return board.duty() > 0; }, 2000));
    rig->emergencyStop();
    ASSERT_TRUE(waitUntil([&] { return board.duty() == 0; }, 1000));
    ASSERT_FALSE(w.faults.empty());
    EXPECT_TRUE(w.faults[0].message.contains("emergency stop"));
    EXPECT_EQ(rig->state(), RigState::Idle);
}

TEST(ArduinoRig, LosingTheDaqKeepsTheSamplesReportsAndAllowsARestart) {
    auto board = std::make_unique<FakeDaqBoard>();
    RigConfig cfg = arduinoRig(*board);
    auto rig = makeRig(cfg);
    RigWatch w(rig.get());
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return w.started; }, 3000));
    ASSERT_TRUE(waitUntil([&] { return w.samples.size() > 20; }, 2000));
    board->die();
    ASSERT_TRUE(waitUntil([&] { return rig->state() == RigState::Faulted; }, 1000));
    const std::size_t kept = w.samples.size();
    EXPECT_GT(kept, 20u);
    ASSERT_FALSE(w.faults.empty());
    EXPECT_EQ(w.faults.back().kind, FaultKind::Lost);
    EXPECT_TRUE(w.faults.back().describe().contains(QString::fromStdString(board->path())));
    spin(100);
    EXPECT_EQ(w.samples.size(), kept) << "nothing after the loss, nothing lost before it";
}

TEST(ScpiRig, DaqLossPutsTheStillReachableSupplyToZero) {
    QString why;
    if (!ScpiEmulatorProcess::available(&why)) GTEST_SKIP() << why.toStdString();
    FakeDaqBoard board;
    ScpiEmulatorProcess emu({"--load", "25"});
    RigConfig cfg = arduinoRig(board);
    cfg.drive = DriveMode::Scpi;
    cfg.scpi.port = emu.pty();
    cfg.scpi.minCommandInterval_ms = 20;
    cfg.scpi.maxUpdateRate_Hz = 20;
    auto rig = makeRig(cfg);
    RigWatch w(rig.get());
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return w.started; }, 5000));
    rig->setDriveVoltage(5.0);
    ASSERT_TRUE(waitUntil([&] { return emu.state()->volt == 5.0 && emu.state()->out; }, 3000));
    ASSERT_TRUE(waitUntil([&] { return !w.samples.empty() && w.samples.back().V_cmd_V == 5.0; }, 2000));
    board.die();
    QElapsedTimer t;
    t.start();
    ASSERT_TRUE(waitUntil([&] { return emu.state()->volt == 0.0 && !emu.state()->out; }, 2000));
    EXPECT_LT(t.elapsed(), 600);
    EXPECT_EQ(rig->state(), RigState::Faulted);
}

TEST(ScpiRig, SupplyLossZeroesTheDaqOutputAndFaultsTheRig) {
    QString why;
    if (!ScpiEmulatorProcess::available(&why)) GTEST_SKIP() << why.toStdString();
    FakeDaqBoard board;
    auto emu = std::make_unique<ScpiEmulatorProcess>();
    RigConfig cfg = arduinoRig(board);
    cfg.drive = DriveMode::Scpi;
    cfg.scpi.port = emu->pty();
    auto rig = makeRig(cfg);
    RigWatch w(rig.get());
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return w.started; }, 5000));
    emu->kill();
    ASSERT_TRUE(waitUntil([&] { return rig->state() == RigState::Faulted; }, 2000));
    EXPECT_EQ(w.faults.back().device, "PSU");
    EXPECT_EQ(board.duty(), 0);
}

// Under control the session's worker thread beats (host_heartbeat.h): a GUI thread that takes no
// block for longer than host_stall_s is late, not lost, while the beat goes on; once the beat
// stops as well (the host is gone), the heating is cut as before.
TEST(SimulatedRig, ALateGuiIsNoHostLossWhileTheWorkerBeatsAndALostHostIsCut) {
    RigConfig c = defaultSimulatedRig();  // real time
    c.limits.hostStall_s = 0.3;
    auto rig = makeRig(c);
    RigWatch w(rig.get());
    QThread worker;
    worker.start();
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return w.started; }, 3000));
    auto heartbeat = std::make_unique<sma::dev::HostHeartbeat>(&worker);
    rig->watchHostBeat(heartbeat->beat());
    rig->setDriveVoltage(6.0);
    spin(300);
    QThread::msleep(700);  // the GUI is late by more than 0.3 s, less than 4 x 0.3 s
    spin(300);
    ASSERT_TRUE(w.faults.empty()) << w.faults.front().describe().toStdString();
    ASSERT_NEAR(w.samples.back().V_cmd_V, 6.0, 0.01);

    heartbeat.reset();  // the worker stops beating: with the GUI away too, the host is lost
    spin(100);
    QThread::msleep(700);
    ASSERT_TRUE(waitUntil([&] { return !w.faults.empty(); }, 2000));
    EXPECT_EQ(w.faults.front().kind, FaultKind::HostStalled);
    EXPECT_EQ(rig->state(), RigState::Faulted);
    spin(200);
    EXPECT_EQ(w.samples.back().V_cmd_V, 0.0);
    rig->stop();
    worker.quit();
    worker.wait();
}

// The beat does not hide a GUI that hangs for good: past 4 x host_stall_s the heating is cut.
TEST(SimulatedRig, AGuiThatHangsIsCutEvenWhileTheWorkerBeats) {
    RigConfig c = defaultSimulatedRig();
    c.limits.hostStall_s = 0.2;
    auto rig = makeRig(c);
    RigWatch w(rig.get());
    QThread worker;
    worker.start();
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return w.started; }, 3000));
    sma::dev::HostHeartbeat heartbeat(&worker);
    rig->watchHostBeat(heartbeat.beat());
    rig->setDriveVoltage(6.0);
    spin(300);
    QThread::msleep(1300);  // more than 4 x 0.2 s
    ASSERT_TRUE(waitUntil([&] { return !w.faults.empty(); }, 2000));
    EXPECT_EQ(w.faults.front().kind, FaultKind::HostStalled);
    rig->stop();
    worker.quit();
    worker.wait();
}
