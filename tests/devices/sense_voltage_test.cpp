// drive.sense_voltage_V: a floor under a playing heating program, so R (4.2) stays measurable
// while the wire cools - and never anywhere else. Each safety path is pinned on its own: the
// program's end, a hold, a manual set-point (the session's stop sends 0 V that way), the end of
// the run (stop, E-STOP and fatal faults all end() it), the temperature latch, a host stall;
// and, end to end, stop, E-STOP and a DAQ loss on rigs with the floor configured.
#include <gtest/gtest.h>

#include <cmath>

#include <QCoreApplication>

#include "devices/psu/analog_programmed_supply.h"
#include "devices/factory/rig_factory.h"
#include "devices/rig/rig_processor.h"
#include "devices/simulated/simulated_daq.h"
#include "support/fake_daq_board.h"
#include "support/qt_wait.h"
#include "support/scpi_emulator_process.h"

using namespace sma::dev;
using sma::Waveform;
using sma::dev::test::FakeDaqBoard;
using sma::dev::test::ScpiEmulatorProcess;
using sma::dev::test::spin;
using sma::dev::test::waitUntil;

namespace {

constexpr double kSense_V = 1.0;

RigConfig senseRig(double sense_V = kSense_V) {
    RigConfig c = defaultSimulatedRig();
    c.simulation.realTime = false;
    c.senseVoltage_V = sense_V;
    return c;
}

// The processor on this thread with the lock-step simulated DAQ and the analog drive, as
// InstrumentRig hosts them on the DAQ thread: every block is made and processed synchronously.
struct Bench {
    RigConfig cfg;
    SimulatedDaq daq;
    AnalogProgrammedSupply psu;
    RigProcessor proc;
    QObject ctx;
    std::vector<RigSample> samples;
    std::vector<DeviceFault> faults;
    std::uint64_t lastSeq = 0;

    explicit Bench(const RigConfig& c) : cfg(c), daq(c), psu(&daq, c.analog), proc(c, &daq, &psu, true) {
        QObject::connect(&proc, &RigProcessor::processed, &ctx, [this](const RigBlockPtr& b) {
            samples.insert(samples.end(), b->samples.begin(), b->samples.end());
            lastSeq = b->samples.back().seq;
        });
        QObject::connect(&proc, &RigProcessor::fault, &ctx, [this](const DeviceFault& f) { faults.push_back(f); });
        daq.open();
        psu.open();
        psu.setOutputEnabled(true);
        proc.begin();
        daq.startStreaming(100);
        proc.arm();
    }
    // n more blocks (50 ms each); the host acknowledges them unless it has stalled.
    void run(int blocks, bool hostAlive = true) {
        for (int i = 0; i < blocks; ++i) {
            QCoreApplication::processEvents(); // the analog supply posts its DAQ output
            daq.acknowledge(lastSeq);          // the lock step: makes the next block
            if (hostAlive) proc.acknowledged(lastSeq);
        }
    }
    double lastV() const { return samples.empty() ? -1 : samples.back().V_cmd_V; }
};

} // namespace

TEST(RigSenseVoltage, IsTheFloorOfAPlayingProgramAndGoesAtItsEnd) {
    Bench b(senseRig());
    Waveform w = Waveform::pwl({{0.0, 5.0}, {0.3, 5.0}, {0.3001, 0.0}, {1.0, 0.0}}, 1.0);
    w.setAcross(Waveform::Across::WireR0);  // the commanded volts themselves are checked
    b.proc.play(w);
    b.run(40); // 2 s
    int high = 0, floor = 0, after = 0;
    for (const RigSample& s : b.samples) {
        const double t = s.program_t_s;
        if (!std::isfinite(t)) continue;
        if (t > 0.1 && t < 0.25) {
            EXPECT_DOUBLE_EQ(s.V_cmd_V, 5.0) << "above the floor: as programmed, t " << t;
            ++high;
        }
        if (t > 0.4 && t < 0.95) {
            EXPECT_DOUBLE_EQ(s.V_cmd_V, kSense_V) << "the floor, t " << t;
            ++floor;
        }
        if (t > 1.1) {
            EXPECT_EQ(s.V_cmd_V, 0.0) << "after the program's end, t " << t;
            ++after;
        }
    }
    EXPECT_GT(high, 10);
    EXPECT_GT(floor, 40);
    EXPECT_GT(after, 50);
}

TEST(RigSenseVoltage, IsOffByDefault) {
    Bench b(senseRig(0.0));
    b.proc.play(Waveform::constant(0.0, 10.0));
    b.run(10);
    for (const RigSample& s : b.samples) EXPECT_EQ(s.V_cmd_V, 0.0);
}

TEST(RigSenseVoltage, AHeldProgramIsAtZeroVolts) {
    Bench b(senseRig());
    b.proc.play(Waveform::constant(0.0, 10.0));
    b.run(5);
    ASSERT_DOUBLE_EQ(b.lastV(), kSense_V);
    b.proc.hold(true);
    const std::size_t from = b.samples.size() + 5; // the blocks already made before the hold
    b.run(10);
    for (std::size_t i = from; i < b.samples.size(); ++i) EXPECT_EQ(b.samples[i].V_cmd_V, 0.0) << i;
    b.proc.hold(false);
    b.run(5);
    EXPECT_DOUBLE_EQ(b.lastV(), kSense_V);
}

TEST(RigSenseVoltage, AManualSetPointIsAppliedAsAskedZeroIncluded) {
    // The session stops a run by asking for 0 V first (SessionController::beginStop): 0 V it is.
    Bench b(senseRig());
    b.proc.play(Waveform::constant(0.0, 10.0));
    b.run(5);
    ASSERT_DOUBLE_EQ(b.lastV(), kSense_V);
    b.proc.request(0.0);
    const std::size_t from = b.samples.size() + 5;
    b.run(10);
    for (std::size_t i = from; i < b.samples.size(); ++i) EXPECT_EQ(b.samples[i].V_cmd_V, 0.0) << i;
}

TEST(RigSenseVoltage, NothingAfterTheRunEnds) {
    // stop(), emergencyStop() and every fatal fault go through InstrumentRig::zeroEverything:
    // end(), then the supply and the DAQ output to 0. No later block may bring the floor back,
    // and a program or set-point arriving late is refused.
    Bench b(senseRig());
    b.proc.play(Waveform::constant(0.0, 10.0));
    b.run(5);
    ASSERT_DOUBLE_EQ(b.lastV(), kSense_V);
    b.proc.end();
    b.psu.zeroOutput();
    b.daq.setOutput(0.0);
    const std::size_t from = b.samples.size() + 5;
    b.run(10);
    b.proc.play(Waveform::constant(0.0, 10.0));
    b.proc.request(0.0);
    b.run(10);
    ASSERT_GT(b.samples.size(), from + 50);
    for (std::size_t i = from; i < b.samples.size(); ++i) EXPECT_EQ(b.samples[i].V_cmd_V, 0.0) << i;
}

TEST(RigSenseVoltage, TheTemperatureLimitWinsEvenOverTheFloorsOwnHeat) {
    // 3 V of sensing heats the wire by ~12 °C (0.29 W, G = 0.023 W/K): past a 27 °C limit. The
    // interlock holds the floor back (or cuts it by the latch): the estimate stays at the limit
    // and the command falls below the floor.
    RigConfig c = senseRig(3.0);
    c.limits.maxWireTemperature_C = 27.0;
    Bench b(c);
    b.proc.play(Waveform::constant(0.0, 100.0));
    b.run(100); // 5 s
    ASSERT_GT(b.samples.size(), 400u);
    EXPECT_GT(b.samples[5].V_cmd_V, 2.0);  // the floor (or most of it) was applied while the wire was cool
    double hottest = 0;
    for (const auto& s : b.samples) hottest = std::max(hottest, s.T_est_C);
    EXPECT_LE(hottest, 27.0 + 0.5);
    EXPECT_LT(b.samples.back().V_cmd_V, 2.5);
}

TEST(RigSenseVoltage, AHostStallCutsItAndItStaysCut) {
    RigConfig c = senseRig();
    c.limits.hostStall_s = 0.1;
    Bench b(c);
    b.proc.play(Waveform::constant(0.0, 100.0));
    b.run(5);
    ASSERT_DOUBLE_EQ(b.lastV(), kSense_V);
    // The host stops acknowledging; the DAQ free-runs a block every 20 ms meanwhile.
    const std::size_t before = b.samples.size();
    spin(400);
    ASSERT_EQ(b.faults.size(), 1u);
    EXPECT_EQ(b.faults[0].kind, FaultKind::HostStalled);
    ASSERT_GT(b.samples.size(), before + 20);
    // The host comes back: the program plays on in the processor, the floor does not.
    const std::size_t from = b.samples.size() + 5;
    b.run(20);
    for (std::size_t i = from; i < b.samples.size(); ++i) ASSERT_EQ(b.samples[i].V_cmd_V, 0.0) << i;
}

namespace {
RigConfig arduinoSenseRig(const FakeDaqBoard& board) {
    RigConfig c = defaultSimulatedRig();
    c.daqKind = RigConfig::DaqKind::Arduino;
    c.daq.port = QString::fromStdString(board.path());
    c.senseVoltage_V = kSense_V;
    return c;
}
constexpr int kSenseDuty = 51; // 1 V / (gain 4 x 5 V) x 1023

// No 'O' with a non-zero duty after the first zero that followed `from` commands.
bool staysZeroAfter(const std::vector<sma::dev::proto::HostCommand>& cmds, std::size_t from) {
    bool zero = false;
    for (std::size_t i = from; i < cmds.size(); ++i) {
        if (cmds[i].cmd != 'O') continue;
        if (cmds[i].arg == 0u) zero = true;
        else if (zero) return false;
    }
    return zero;
}
} // namespace

TEST(RigSenseVoltage, ArduinoRigStopLeavesZeroNotTheFloor) {
    FakeDaqBoard board;
    auto rig = makeRig(arduinoSenseRig(board));
    bool started = false;
    QObject ctx;
    QObject::connect(rig.get(), &LiveRig::started, &ctx, [&] { started = true; });
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return started; }, 3000));
    rig->playProgram(Waveform::constant(0.0, 100.0));
    ASSERT_TRUE(waitUntil([&] { return board.duty() == kSenseDuty; }, 2000));
    const std::size_t from = board.commands().size();
    rig->stop();
    ASSERT_TRUE(waitUntil([&] { return board.duty() == 0 && !board.streaming(); }, 2000));
    spin(300);
    EXPECT_EQ(board.duty(), 0);
    EXPECT_TRUE(staysZeroAfter(board.commands(), from));
}

TEST(RigSenseVoltage, ArduinoRigEmergencyStopLeavesZeroNotTheFloor) {
    FakeDaqBoard board;
    auto rig = makeRig(arduinoSenseRig(board));
    bool started = false;
    QObject ctx;
    QObject::connect(rig.get(), &LiveRig::started, &ctx, [&] { started = true; });
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return started; }, 3000));
    rig->playProgram(Waveform::constant(0.0, 100.0));
    ASSERT_TRUE(waitUntil([&] { return board.duty() == kSenseDuty; }, 2000));
    const std::size_t from = board.commands().size();
    rig->emergencyStop();
    ASSERT_TRUE(waitUntil([&] { return board.duty() == 0; }, 1000));
    spin(300);
    EXPECT_EQ(board.duty(), 0);
    EXPECT_TRUE(staysZeroAfter(board.commands(), from));
}

TEST(RigSenseVoltage, ADaqLossFaultPutsTheSupplyToZeroNotTheFloor) {
    QString why;
    if (!ScpiEmulatorProcess::available(&why)) GTEST_SKIP() << why.toStdString();
    FakeDaqBoard board;
    ScpiEmulatorProcess emu({"--load", "25"});
    RigConfig cfg = arduinoSenseRig(board);
    cfg.drive = DriveMode::Scpi;
    cfg.scpi.port = emu.pty();
    cfg.scpi.minCommandInterval_ms = 20;
    cfg.scpi.maxUpdateRate_Hz = 20;
    auto rig = makeRig(cfg);
    bool started = false;
    QObject ctx;
    QObject::connect(rig.get(), &LiveRig::started, &ctx, [&] { started = true; });
    rig->start();
    ASSERT_TRUE(waitUntil([&] { return started; }, 5000));
    rig->playProgram(Waveform::constant(0.0, 100.0));
    ASSERT_TRUE(waitUntil([&] { return emu.state()->volt == kSense_V && emu.state()->out; }, 3000));
    board.die();
    ASSERT_TRUE(waitUntil([&] { return emu.state()->volt == 0.0 && !emu.state()->out; }, 2000));
    spin(400);
    EXPECT_EQ(emu.state()->volt, 0.0);
    EXPECT_EQ(rig->state(), RigState::Faulted);
}
