#include <gtest/gtest.h>

#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QTemporaryDir>

#include <cmath>
#include <csignal>

#include "app/session/offline_analysis.h"
#include "cli_process.h"
#include "io/recording_reader.h"
#include "json/json_value.h"
#include "session_test_support.h"

namespace {
using Cli = sma::test::CliResult;
using sma::test::runCli;
} // namespace

TEST(CliRun, RecordsASimulatedExperimentAndLeavesTheOutputAtZero) {
    QTemporaryDir dir;
    const QString out = dir.filePath("rec.csv");
    const Cli r = runCli({"run", "--rig", "simulated", "--waveform", "square-2s", "--filter", "selfsense", "--speed",
                          "30", "--quiet", "--out", out});
    ASSERT_EQ(r.code, 0) << r.err.toStdString();
    const auto rec = sma::readRecording(out.toStdString());
    for (const char* c : {"T_est_C", "sigma_est_MPa", "xi_est", "xiS_est", "delta_est_mm", "delta_sd_mm", "R_pred_ohm",
                          "innov_ohm", "nis_1", "P_T_C2", "P_sigma_MPa2"})
        EXPECT_TRUE(rec.column(c)) << c;
    EXPECT_GE(rec.rows(), 2900u);
    EXPECT_EQ(rec.column("V_cmd_V")->back(), 0.0);
    EXPECT_TRUE(QFileInfo::exists(dir.filePath("rec.session.json")));
}

TEST(CliRun, TheSimulatedWireCanDifferFromTheFiltersSetAndTheRecordingSaysHow) {
    // The wire that is not its model: with h 10 % low the open-loop model misses the laser by
    // far more than selfsense, which learns h from the resistance.
    QTemporaryDir dir;
    const QString out = dir.filePath("rec.csv");
    const Cli r = runCli({"run", "--rig", "simulated", "--waveform", "thesis-partial", "--filter", "selfsense",
                          "--wire-h-scale", "0.9", "--as-fast-as-possible", "--quiet", "--out", out});
    ASSERT_EQ(r.code, 0) << r.err.toStdString();
    const auto rec = sma::readRecording(out.toStdString());
    const auto wire = rec.meta("simulated_wire");
    ASSERT_TRUE(wire.has_value());
    EXPECT_EQ(*wire, "h x0.9, Cv x1, +0 °C, +0 ohm, stiffness x1");
    const Cli e = runCli({"estimate", "--in", out, "--filter", "all", "--json"});
    ASSERT_EQ(e.code, 0) << e.err.toStdString();
    auto j = sma::json::parse(e.out.toStdString());
    const double self = j["filters"]["selfsense"]["rmse_mm"].asNumber();
    const double open = j["filters"]["openloop"]["rmse_mm"].asNumber();
    EXPECT_GT(open, 0.2);           // the model alone misses the laser
    EXPECT_LT(self, 0.25 * open);   // selfsense follows it
    // Only the simulated rig has a wire to set off; impossible values are refused by name.
    const Cli bad = runCli({"run", "--rig", "simulated", "--wire-stiffness-scale", "0", "--out", dir.filePath("x.csv")});
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.indexOf("stiffness_scale (0)"), -1) << bad.err.toStdString();
}

TEST(CliRun, SigtermStopsAtZeroVoltsAndExitsNonZero) {
    QTemporaryDir dir;
    const QString out = dir.filePath("rec.csv");
    QProcess p;
    p.start(QStringLiteral(SMA_CLI_PATH), {"run", "--rig", "simulated", "--waveform", "thesis-full", "--speed", "1",
                                           "--quiet", "--out", out});
    ASSERT_TRUE(p.waitForStarted());
    // Wait until the heating is on (the recording is at least a second behind).
    sma::test::waitFor([&] { return QFileInfo(out).size() > 40000; }, 20000);
    ::kill(pid_t(p.processId()), SIGTERM);
    ASSERT_TRUE(p.waitForFinished(20000));
    EXPECT_EQ(p.exitCode(), 128 + SIGTERM) << p.readAllStandardError().toStdString();
    const auto rec = sma::readRecording(out.toStdString());
    EXPECT_EQ(rec.column("V_cmd_V")->back(), 0.0);
    double vmax = 0;
    for (double v : *rec.column("V_cmd_V")) vmax = std::max(vmax, v);
    EXPECT_GT(vmax, 1.0);
}

TEST(CliRun, SighupStopsAtZeroVoltsWithTheStopEventAndExitsNonZero) {
    // A closed terminal (or ssh session) sends SIGHUP: the same stop as SIGTERM.
    QTemporaryDir dir;
    const QString out = dir.filePath("rec.csv");
    QProcess p;
    p.start(QStringLiteral(SMA_CLI_PATH), {"run", "--rig", "simulated", "--waveform", "thesis-full", "--speed", "5",
                                           "--quiet", "--out", out});
    ASSERT_TRUE(p.waitForStarted());
    sma::test::waitFor([&] { return QFileInfo(out).size() > 60000; }, 20000);
    ::kill(pid_t(p.processId()), SIGHUP);
    ASSERT_TRUE(p.waitForFinished(20000));
    EXPECT_EQ(p.exitStatus(), QProcess::NormalExit);
    EXPECT_EQ(p.exitCode(), 128 + SIGHUP) << p.readAllStandardError().toStdString();
    const auto rec = sma::readRecording(out.toStdString());
    EXPECT_EQ(rec.column("V_cmd_V")->back(), 0.0);
    bool requested = false, stop = false;
    for (const auto& e : rec.events) {
        requested |= e.text == "stop requested by SIGHUP";
        stop |= e.text.rfind("stop: ", 0) == 0;
    }
    EXPECT_TRUE(requested);
    EXPECT_TRUE(stop);
}

TEST(CliRun, ADeviceThatCannotBeOpenedFailsNamingTheDeviceAndTheTime) {
    QTemporaryDir dir;
    const Cli r = runCli({"run", "--rig", QStringLiteral(SMA_RESOURCE_DIR "/rigs/thesis-arduino.json"), "--port",
                          "/dev/ttyNOPE", "--quiet", "--out", dir.filePath("rec.csv")});
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.indexOf("error: DAQ"), -1) << r.err.toStdString();
    EXPECT_NE(r.err.indexOf("at t = "), -1) << r.err.toStdString();
    const auto rec = sma::readRecording(dir.filePath("rec.csv").toStdString());
    EXPECT_EQ(rec.column("V_cmd_V")->back(), 0.0);
}

TEST(CliRun, ABadRigFileOrReplayIsAnInputErrorExitOneNamingTheFile) {
    // Input errors exit 1 (the contract), device faults 3: a rig file that cannot be used is the former.
    QTemporaryDir dir;
    auto write = [&](const char* name, const QByteArray& text) {
        QFile f(dir.filePath(name));
        f.open(QIODevice::WriteOnly);
        f.write(text);
        return dir.filePath(name);
    };
    const QString broken = write("broken.json", "{\"name\": 5");
    const QString params = write("params.json", R"({"name": "x", "daq": {"type": "simulated"}, "simulation": {"params": "/dev/zero"}})");
    for (const QString& rig : {broken, QStringLiteral("/dev/zero"), dir.filePath("missing.json"), params,
                               QStringLiteral("/dev/null.csv"), write("bad.csv", "t_s,V_cmd_V\n0,abc\n")}) {
        const Cli r = runCli({"run", "--rig", rig, "--quiet", "--out", dir.filePath("rec.csv")});
        EXPECT_EQ(r.code, 1) << rig.toStdString() << ": " << r.err.toStdString();
        const QString named = rig == params ? QStringLiteral("/dev/zero") : rig;
        EXPECT_NE(r.err.indexOf(named), -1) << r.err.toStdString();
    }
}

TEST(CliExitCodes, EveryReaderRefusesADeviceAsAnInputErrorExitOne) {
    QTemporaryDir dir;
    const QString out = dir.filePath("o.csv");
    const std::vector<QStringList> cases = {
        {"simulate", "--params", "/dev/zero", "--out", out},   {"simulate", "--waveform", "/dev/zero", "--out", out},
        {"estimate", "--in", "/dev/zero"},                      {"params", "check", "/dev/zero"},
        {"run", "--rig", "/dev/zero", "--quiet", "--out", out}, {"run", "--waveform", "/dev/zero", "--quiet", "--out", out},
        {"run", "--params", "/dev/zero", "--quiet", "--out", out}};
    for (const QStringList& args : cases) {
        const Cli r = runCli(args);
        EXPECT_EQ(r.code, 1) << args.join(' ').toStdString() << ": " << r.err.toStdString();
        EXPECT_NE(r.err.indexOf("/dev/zero"), -1) << r.err.toStdString();
    }
    EXPECT_EQ(runCli({"simulate", "--no-such-flag"}).code, 2); // usage
}

TEST(CliExitCodes, AnImpossibleParameterSetFileIsNamedByItsPathNotTheNameItWasCopiedWith) {
    QTemporaryDir dir;
    QFile in(QStringLiteral(SMA_RESOURCE_DIR "/params/thesis-table-3.1.json"));
    ASSERT_TRUE(in.open(QIODevice::ReadOnly));
    QByteArray text = in.readAll();
    text.replace("\"d_mm\": 0.125", "\"d_mm\": 1e308");
    const QString set = dir.filePath("copy.json");
    QFile out(set);
    ASSERT_TRUE(out.open(QIODevice::WriteOnly));
    out.write(text);
    out.close();
    const QString rec = dir.filePath("o.csv");
    for (const QStringList& args : {QStringList{"simulate", "--params", set, "--out", rec},
                                    QStringList{"run", "--params", set, "--quiet", "--out", rec}}) {
        const Cli r = runCli(args);
        EXPECT_EQ(r.code, 1) << r.err.toStdString();
        EXPECT_NE(r.err.indexOf(set), -1) << r.err.toStdString();
        EXPECT_NE(r.err.indexOf("wire.d_mm (1e+308) must be in [0.01, 5] mm"), -1) << r.err.toStdString();
    }
}

TEST(OfflineAnalysis, ReproducesTheMetricsOfSmasenseCliEstimate) {
    QTemporaryDir dir;
    const QString rec = dir.filePath("sim.csv");
    ASSERT_EQ(runCli({"simulate", "--waveform", "thesis-full", "--out", rec}).code, 0);
    const Cli cli = runCli({"estimate", "--in", rec, "--filter", "all", "--json"});
    ASSERT_EQ(cli.code, 0) << cli.err.toStdString();
    const auto j = sma::json::parse(cli.out.trimmed().toStdString());

    sma::app::OfflineAnalysis a;
    std::vector<sma::app::AnalysisResultPtr> results;
    bool done = false;
    QObject::connect(&a, &sma::app::OfflineAnalysis::resultReady,
                     [&](const sma::app::AnalysisResultPtr& r) { results.push_back(r); });
    QObject::connect(&a, &sma::app::OfflineAnalysis::finished, [&](bool, const QString& e) {
        EXPECT_TRUE(e.isEmpty()) << e.toStdString();
        done = true;
    });
    a.run(rec, {"selfsense", "ekf-implicit", "openloop"});
    ASSERT_TRUE(sma::test::waitFor([&] { return done; }, 120000));
    ASSERT_EQ(results.size(), 3u);
    for (const auto& r : results) {
        const auto* m = j.find("filters")->find(r->filter);
        ASSERT_TRUE(m) << r->filter;
        EXPECT_DOUBLE_EQ(r->metrics.rmse_mm, m->find("rmse_mm")->asNumber()) << r->filter;
        EXPECT_DOUBLE_EQ(r->metrics.max_err_mm, m->find("max_err_mm")->asNumber()) << r->filter;
        EXPECT_DOUBLE_EQ(r->metrics.rmse_true_mm, m->find("rmse_true_mm")->asNumber()) << r->filter;
        if (r->filter != "openloop") {
            EXPECT_DOUBLE_EQ(r->metrics.mean_nis, m->find("mean_nis")->asNumber()) << r->filter;
        }
        EXPECT_EQ(double(r->metrics.steps), m->find("steps")->asNumber());
        EXPECT_EQ(r->t.size(), std::size_t(r->metrics.steps));
    }
}

TEST(OfflineAnalysis, CanBeCancelled) {
    QTemporaryDir dir;
    const QString rec = dir.filePath("sim.csv");
    ASSERT_EQ(runCli({"simulate", "--waveform", "thesis-partial", "--dt", "0.002", "--out", rec}).code, 0);
    sma::app::OfflineAnalysis a;
    bool done = false, cancelled = false;
    int results = 0;
    QObject::connect(&a, &sma::app::OfflineAnalysis::resultReady, [&](const auto&) { ++results; });
    QObject::connect(&a, &sma::app::OfflineAnalysis::progress, [&](int, int, double) { a.cancel(); });
    QObject::connect(&a, &sma::app::OfflineAnalysis::finished, [&](bool c, const QString&) {
        done = true;
        cancelled = c;
    });
    a.run(rec, {"ukf", "ukf", "ukf", "ukf"});
    ASSERT_TRUE(sma::test::waitFor([&] { return done; }, 120000));
    EXPECT_TRUE(cancelled);
    EXPECT_LT(results, 4);
}
