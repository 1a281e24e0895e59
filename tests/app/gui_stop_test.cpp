// How `smasense` (the GUI, offscreen) ends when it is not the operator who closes it: a stop
// signal or an exception in the event loop must still leave the recording showing the stop
// event and a final row at 0 V, and the program must exit non-zero.
#include <gtest/gtest.h>

#include <QDir>
#include <QDirIterator>
#include <QFileInfo>
#include <QProcess>
#include <QProcessEnvironment>
#include <QTemporaryDir>

#include <algorithm>
#include <csignal>

#include "io/recording_reader.h"
#include "session_test_support.h"

namespace {

QString findRecording(const QString& dir) {
    QDirIterator it(dir, {QStringLiteral("run.csv")}, QDir::Files, QDirIterator::Subdirectories);
    return it.hasNext() ? it.next() : QString();
}

struct Gui {
    QTemporaryDir dir;
    QProcess p;
    QString csv;
    explicit Gui(const QStringList& extra = {}) {
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
        env.insert(QStringLiteral("XDG_CONFIG_HOME"), dir.filePath(QStringLiteral("config"))); // own preferences
        p.setProcessEnvironment(env);
        p.start(QStringLiteral(SMA_GUI_PATH), QStringList{"--rig", "simulated", "--waveform", "thesis-full", "--start",
                                                          "--speed", "5", "--session-dir", dir.filePath("sessions")} +
                                                  extra);
    }
    // Until the recording shows the heating on (rows reach the file at least once a second).
    bool waitForHeating() {
        return sma::test::waitFor(
            [&] {
                if (csv.isEmpty()) csv = findRecording(dir.filePath("sessions"));
                return !csv.isEmpty() && QFileInfo(csv).size() > 60000;
            },
            60000);
    }
};

// The recording ends at 0 V, says why it stopped, and was heating before.
void expectStoppedAtZero(const QString& csv, const std::string& because) {
    const auto rec = sma::readRecording(csv.toStdString());
    ASSERT_GT(rec.rows(), 0u);
    EXPECT_EQ(rec.column("V_cmd_V")->back(), 0.0);
    const auto& v = *rec.column("V_cmd_V");
    EXPECT_GT(*std::max_element(v.begin(), v.end()), 1.0);
    bool stop = false, cause = false;
    for (const auto& e : rec.events) {
        stop |= e.text.rfind("stop", 0) == 0;
        cause |= e.text.find(because) != std::string::npos;
    }
    EXPECT_TRUE(stop) << "no stop event in " << csv.toStdString();
    EXPECT_TRUE(cause) << "no event mentioning '" << because << "' in " << csv.toStdString();
}

void stopsAtZeroOn(int sig, const char* name) {
    Gui g;
    ASSERT_TRUE(g.p.waitForStarted());
    ASSERT_TRUE(g.waitForHeating()) << g.p.readAllStandardError().toStdString();
    ::kill(pid_t(g.p.processId()), sig);
    ASSERT_TRUE(g.p.waitForFinished(30000));
    const std::string err = g.p.readAllStandardError().toStdString();
    EXPECT_EQ(g.p.exitStatus(), QProcess::NormalExit) << err;
    EXPECT_EQ(g.p.exitCode(), 128 + sig) << err;
    expectStoppedAtZero(g.csv, std::string("stop requested by ") + name);
}

} // namespace

TEST(GuiStop, SigtermStopsTheRunAtZeroVoltsWithTheStopEvent) { stopsAtZeroOn(SIGTERM, "SIGTERM"); }
TEST(GuiStop, SighupStopsTheRunAtZeroVoltsWithTheStopEvent) { stopsAtZeroOn(SIGHUP, "SIGHUP"); }
TEST(GuiStop, SigintStopsTheRunAtZeroVoltsWithTheStopEvent) { stopsAtZeroOn(SIGINT, "SIGINT"); }

TEST(GuiStop, SigintStopsTheRunEvenWhenStartedWithSigintIgnoredAsABackgroundJob) {
    // `smasense ... &` from a script starts it with SIGINT ignored; it must still stop at 0 V.
    struct sigaction ign {}, old{};
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    ::sigaction(SIGINT, &ign, &old);
    Gui g;
    const bool started = g.p.waitForStarted();
    ::sigaction(SIGINT, &old, nullptr);
    ASSERT_TRUE(started);
    ASSERT_TRUE(g.waitForHeating()) << g.p.readAllStandardError().toStdString();
    ::kill(pid_t(g.p.processId()), SIGINT);
    ASSERT_TRUE(g.p.waitForFinished(30000)) << "SIGINT was ignored";
    EXPECT_EQ(g.p.exitCode(), 128 + SIGINT);
    expectStoppedAtZero(g.csv, "stop requested by SIGINT");
}

TEST(GuiStop, AnExceptionInTheEventLoopIsAnEmergencyStopAtZeroVoltsAndExitsThree) {
    Gui g({"--test-throw-at", "4"});
    ASSERT_TRUE(g.p.waitForStarted());
    ASSERT_TRUE(g.p.waitForFinished(60000));
    const std::string err = g.p.readAllStandardError().toStdString();
    EXPECT_EQ(g.p.exitStatus(), QProcess::NormalExit) << err;
    EXPECT_EQ(g.p.exitCode(), 3) << err;
    EXPECT_NE(err.find("internal error"), std::string::npos) << err;
    g.csv = findRecording(g.dir.filePath("sessions"));
    ASSERT_FALSE(g.csv.isEmpty());
    expectStoppedAtZero(g.csv, "internal error: --test-throw-at");
}
