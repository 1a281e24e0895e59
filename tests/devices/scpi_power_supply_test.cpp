// The SCPI supply driver against the SCPI emulator on a pty: set-up, pacing,
// deadband and update-rate limits, dropped commands caught by the read-back,
// slow answers, OCP trips, timeouts and a supply that vanishes.
#include <gtest/gtest.h>

#include "devices/psu/scpi_power_supply.h"
#include "support/qt_wait.h"
#include "support/scpi_emulator_process.h"

using namespace sma::dev;
using sma::dev::test::ScpiEmulatorProcess;
using sma::dev::test::spin;
using sma::dev::test::waitUntil;

namespace {

class ScpiSupply : public ::testing::Test {
protected:
    void SetUp() override {
        QString why;
        if (!ScpiEmulatorProcess::available(&why)) GTEST_SKIP() << why.toStdString();
    }
};

struct Watch {
    QObject context;
    std::optional<QString> identity;
    std::vector<DeviceFault> faults;
    std::vector<PsuReading> readings;
    std::vector<double> applied;
    explicit Watch(PowerSupply* p) {
        QObject::connect(p, &PowerSupply::opened, &context, [this](const QString& id) { identity = id; });
        QObject::connect(p, &PowerSupply::fault, &context, [this](const DeviceFault& f) { faults.push_back(f); });
        QObject::connect(p, &PowerSupply::measured, &context, [this](const PsuReading& r) { readings.push_back(r); });
        QObject::connect(p, &PowerSupply::voltageApplied, &context, [this](double v) { applied.push_back(v); });
    }
    bool has(FaultKind k) const {
        return std::any_of(faults.begin(), faults.end(), [&](const DeviceFault& f) { return f.kind == k; });
    }
};

ScpiConfig cfgFor(const ScpiEmulatorProcess& e) {
    ScpiConfig c;
    c.port = e.pty();
    c.minCommandInterval_ms = 20;
    c.maxUpdateRate_Hz = 20;
    c.measureInterval_ms = 100;
    c.timeout_ms = 300;
    return c;
}

} // namespace

TEST_F(ScpiSupply, IdentifiesAndStartsWithTheOutputOffAtZeroVolts) {
    ScpiEmulatorProcess emu({"--idn", "ACME,6642A,42,A.01"});
    ASSERT_TRUE(emu.started());
    auto cfg = cfgFor(emu);
    cfg.currentLimit_A = 0.8;
    ScpiPowerSupply psu(cfg);
    Watch w(&psu);
    psu.open();
    ASSERT_TRUE(waitUntil([&] { return w.identity.has_value(); }, 3000));
    EXPECT_EQ(*w.identity, "ACME,6642A,42,A.01");
    auto s = emu.state();
    ASSERT_TRUE(s);
    EXPECT_FALSE(s->out);
    EXPECT_DOUBLE_EQ(s->volt, 0.0);
    EXPECT_DOUBLE_EQ(s->curr, 0.8);
    EXPECT_TRUE(w.faults.empty());
}

TEST_F(ScpiSupply, AppliesASetPointAndMeasures) {
    ScpiEmulatorProcess emu({"--load", "25"});
    ScpiPowerSupply psu(cfgFor(emu));
    Watch w(&psu);
    psu.open();
    ASSERT_TRUE(waitUntil([&] { return w.identity.has_value(); }, 3000));
    psu.setOutputEnabled(true);
    psu.setVoltage(5.0);
    ASSERT_TRUE(waitUntil([&] { return !w.applied.empty() && w.applied.back() == 5.0; }, 2000));
    ASSERT_TRUE(waitUntil([&] { return !w.readings.empty() && w.readings.back().V_V == 5.0; }, 2000));
    EXPECT_NEAR(w.readings.back().I_A, 0.2, 1e-4);
    EXPECT_TRUE(emu.state()->out);
}

TEST_F(ScpiSupply, SendsSetPointsOnlyBeyondTheResolutionAndAtTheMaximumRate) {
    ScpiEmulatorProcess emu;
    auto cfg = cfgFor(emu);
    cfg.voltageResolution_V = 0.05;
    cfg.maxUpdateRate_Hz = 5; // one VOLT per 200 ms at most
    cfg.measureInterval_ms = 100000;
    ScpiPowerSupply psu(cfg);
    Watch w(&psu);
    psu.open();
    ASSERT_TRUE(waitUntil([&] { return w.identity.has_value(); }, 3000));
    psu.setVoltage(2.0);
    ASSERT_TRUE(waitUntil([&] { return !w.applied.empty(); }, 1000));
    const int sent = psu.commandsSent();
    psu.setVoltage(2.01); // inside the deadband: nothing is sent
    spin(300);
    EXPECT_EQ(psu.commandsSent(), sent);
    // A fast ramp: 100 requests in 500 ms become a few paced set-points, the last one exact.
    QElapsedTimer t;
    t.start();
    for (int i = 1; i <= 100; ++i) {
        psu.setVoltage(2.0 + 0.03 * i);
        spin(5);
    }
    ASSERT_TRUE(waitUntil([&] { return std::abs(emu.state()->volt - 5.0) < 1e-9; }, 2000));
    const int volts = (psu.commandsSent() - sent) / 2; // each VOLT is followed by its VOLT?
    EXPECT_LE(volts, 1 + int(t.elapsed() / 200) + 1);
    EXPECT_GE(volts, 2);
}

TEST_F(ScpiSupply, PacesCommandsSoAFussySupplyDropsNone) {
    // The emulator drops commands that arrive within 30 ms of the previous one. The same three
    // commands, paced and unpaced.
    const auto run = [](int pacing_ms, auto&& check) {
        ScpiEmulatorProcess emu({"--min-interval", "30"});
        auto cfg = cfgFor(emu);
        cfg.minCommandInterval_ms = pacing_ms;
        ScpiPowerSupply psu(cfg);
        Watch w(&psu);
        psu.open();
        ASSERT_TRUE(waitUntil([&] { return w.identity.has_value(); }, 3000));
        psu.setOutputEnabled(true);
        psu.setCurrentLimit(0.5);
        psu.setVoltage(3.3);
        check(emu, psu, w);
    };
    // Paced well above the emulator's 30 ms: it times commands on arrival, and on a loaded
    // machine (CI runs tests in parallel) commands sent 40 ms apart were read 10 ms late and
    // early and counted as too close.
    run(100, [](ScpiEmulatorProcess& emu, ScpiPowerSupply& psu, Watch& w) {
        ASSERT_TRUE(waitUntil([&] { return !w.applied.empty() && w.applied.back() == 3.3; }, 3000));
        auto s = emu.state();
        EXPECT_TRUE(s->out);
        EXPECT_DOUBLE_EQ(s->curr, 0.5);
        EXPECT_EQ(psu.droppedCommands(), 0);
    });
    // What the pacing is for: without it the supply drops some, and the driver notices.
    run(0, [](ScpiEmulatorProcess&, ScpiPowerSupply& psu, Watch&) {
        EXPECT_TRUE(waitUntil([&] { return psu.droppedCommands() > 0; }, 3000));
    });
}

TEST_F(ScpiSupply, ReadBackCatchesADroppedSetPointAndResendsIt) {
    ScpiEmulatorProcess emu({"--drop-every", "7"});
    auto cfg = cfgFor(emu);
    cfg.measureInterval_ms = 100000;
    ScpiPowerSupply psu(cfg);
    Watch w(&psu);
    psu.open();
    ASSERT_TRUE(waitUntil([&] { return w.identity.has_value(); }, 3000));
    for (int i = 1; i <= 8; ++i) {
        psu.setVoltage(i * 1.0);
        ASSERT_TRUE(waitUntil([&] { return std::abs(emu.state()->volt - i) < 1e-9; }, 3000)) << "set-point " << i;
    }
    EXPECT_GT(psu.droppedCommands() + int(w.faults.size()), 0) << "a drop was seen and repaired";
    EXPECT_FALSE(w.has(FaultKind::Lost));
}

TEST_F(ScpiSupply, ToleratesASlowSupplyWithinTheTimeout) {
    ScpiEmulatorProcess emu({"--slow", "120"});
    auto cfg = cfgFor(emu);
    cfg.timeout_ms = 400;
    ScpiPowerSupply psu(cfg);
    Watch w(&psu);
    psu.open();
    ASSERT_TRUE(waitUntil([&] { return w.identity.has_value(); }, 5000));
    psu.setVoltage(1.5);
    ASSERT_TRUE(waitUntil([&] { return !w.applied.empty() && w.applied.back() == 1.5; }, 3000));
    EXPECT_TRUE(w.faults.empty());
}

TEST_F(ScpiSupply, TimesOutAndReportsASupplyThatStopsAnswering) {
    ScpiEmulatorProcess emu({"--slow", "2000"});
    auto cfg = cfgFor(emu);
    cfg.timeout_ms = 100;
    ScpiPowerSupply psu(cfg);
    Watch w(&psu);
    psu.open();
    ASSERT_TRUE(waitUntil([&] { return w.has(FaultKind::Lost); }, 2000));
    EXPECT_TRUE(w.faults.back().message.contains("*IDN?"));
    EXPECT_TRUE(w.faults.back().describe().contains(emu.pty()));
    EXPECT_EQ(psu.state(), ScpiPowerSupply::State::Closed);
}

TEST_F(ScpiSupply, ReportsAnOcpTripAsAFatalFaultAndQueuesZeroVolts) {
    ScpiEmulatorProcess emu({"--load", "5"}); // 5 V into 5 Ω = 1 A
    auto cfg = cfgFor(emu);
    cfg.currentLimit_A = 0.5;
    cfg.ocp = true;
    ScpiPowerSupply psu(cfg);
    Watch w(&psu);
    psu.open();
    ASSERT_TRUE(waitUntil([&] { return w.identity.has_value(); }, 3000));
    psu.setOutputEnabled(true);
    psu.setVoltage(5.0);
    ASSERT_TRUE(waitUntil([&] { return std::any_of(w.faults.begin(), w.faults.end(), [](auto& f) { return f.fatal; }); }, 3000));
    ASSERT_TRUE(waitUntil([&] {
        return std::any_of(w.faults.begin(), w.faults.end(), [](auto& f) { return f.message.contains("OCP"); });
    }, 2000)) << "SYST:ERR? text is reported";
    ASSERT_TRUE(waitUntil([&] { return emu.state()->volt == 0.0; }, 2000));
    EXPECT_FALSE(emu.state()->out);
}

TEST_F(ScpiSupply, ReportsMissingOvpSupportWithoutFailing) {
    ScpiEmulatorProcess emu({"--no-ovp"});
    auto cfg = cfgFor(emu);
    cfg.ovp_V = 12.0;
    ScpiPowerSupply psu(cfg);
    Watch w(&psu);
    psu.open();
    ASSERT_TRUE(waitUntil([&] { return w.identity.has_value(); }, 3000));
    ASSERT_EQ(w.faults.size(), 1u);
    EXPECT_FALSE(w.faults[0].fatal);
    EXPECT_TRUE(w.faults[0].message.contains("-113"));
}

TEST_F(ScpiSupply, ZeroOutputGoesAheadOfQueuedWork) {
    ScpiEmulatorProcess emu;
    ScpiPowerSupply psu(cfgFor(emu));
    Watch w(&psu);
    psu.open();
    ASSERT_TRUE(waitUntil([&] { return w.identity.has_value(); }, 3000));
    psu.setOutputEnabled(true);
    psu.setVoltage(6.0);
    ASSERT_TRUE(waitUntil([&] { return emu.state()->volt == 6.0; }, 2000));
    QElapsedTimer t;
    t.start();
    psu.zeroOutput();
    ASSERT_TRUE(waitUntil([&] { return emu.state()->volt == 0.0 && !emu.state()->out; }, 2000));
    EXPECT_LT(t.elapsed(), 400);
}

TEST_F(ScpiSupply, CloseLeavesTheSupplyAtZeroAndOff) {
    ScpiEmulatorProcess emu;
    ScpiPowerSupply psu(cfgFor(emu));
    Watch w(&psu);
    psu.open();
    ASSERT_TRUE(waitUntil([&] { return w.identity.has_value(); }, 3000));
    psu.setOutputEnabled(true);
    psu.setVoltage(4.0);
    ASSERT_TRUE(waitUntil([&] { return emu.state()->volt == 4.0; }, 2000));
    psu.close();
    ASSERT_TRUE(waitUntil([&] { return emu.state()->volt == 0.0; }, 1000));
    EXPECT_FALSE(emu.state()->out);
}

TEST_F(ScpiSupply, DetectsASupplyThatVanishes) {
    ScpiEmulatorProcess emu;
    ScpiPowerSupply psu(cfgFor(emu));
    Watch w(&psu);
    psu.open();
    ASSERT_TRUE(waitUntil([&] { return w.identity.has_value(); }, 3000));
    emu.kill();
    ASSERT_TRUE(waitUntil([&] { return w.has(FaultKind::Lost); }, 1000));
    EXPECT_EQ(psu.state(), ScpiPowerSupply::State::Closed);
}

TEST_F(ScpiSupply, OpenErrorsNameThePort) {
    ScpiConfig cfg;
    cfg.port = "/dev/no-such-psu";
    ScpiPowerSupply psu(cfg);
    Watch w(&psu);
    psu.open();
    ASSERT_EQ(w.faults.size(), 1u);
    EXPECT_TRUE(w.faults[0].describe().contains("/dev/no-such-psu"));
}
