// smasense's command line: names are checked before anything runs, and --session FILE survives
// Qt's own session-management argument handling.
#include <gtest/gtest.h>

#include "app/gui/command_line.h"

using sma::gui::parseCommandLine;

TEST(CommandLine, AnUnknownFilterIsRefusedInsteadOfRunningTheDefault) {
    EXPECT_FALSE(parseCommandLine(QStringList{"smasense", "--filter", "ekf_implicit"}));
    const auto ok = parseCommandLine(QStringList{"smasense", "--filter", "ekf-implicit"});
    ASSERT_TRUE(ok);
    EXPECT_EQ(ok->filter, "ekf-implicit");
    EXPECT_FALSE(parseCommandLine(QStringList{"smasense", "--filter", "ukf,selfsense"})); // a run takes one
    EXPECT_TRUE(parseCommandLine(QStringList{"smasense", "--analyze", "r.csv", "--filter", "ukf,selfsense"}));
    EXPECT_FALSE(parseCommandLine(QStringList{"smasense", "--analyze", "r.csv", "--filter", "ukf,nosuch"}));
}

TEST(CommandLine, AnUnknownScreenshotViewIsRefused) {
    EXPECT_FALSE(parseCommandLine(QStringList{"smasense", "--screenshot-view", "nope"}));
    EXPECT_TRUE(parseCommandLine(QStringList{"smasense", "--screenshot-view", "hysteresis"}));
}

TEST(CommandLine, SessionFileWithASpaceIsJoinedBeforeQtCanTakeIt) {
    std::string a0 = "smasense", a1 = "--session", a2 = "/tmp/x/session.json", a3 = "--start";
    char* argv[] = {a0.data(), a1.data(), a2.data(), a3.data()};
    const auto joined = sma::gui::joinSessionOption(4, argv);
    ASSERT_EQ(joined.size(), 3u);
    EXPECT_EQ(joined[1], "--session=/tmp/x/session.json");
    QStringList args;
    for (const auto& s : joined) args << QString::fromStdString(s);
    const auto c = parseCommandLine(args);
    ASSERT_TRUE(c);
    EXPECT_EQ(c->sessionFile, "/tmp/x/session.json");
    EXPECT_TRUE(c->start);
}

TEST(CommandLine, TheSimulatedWireOptionsAreNumbers) {
    const auto c = parseCommandLine(QStringList{"smasense", "--wire-h-scale", "0.9", "--wire-T-shift", "5"});
    ASSERT_TRUE(c);
    EXPECT_EQ(c->wireH, 0.9);
    EXPECT_EQ(c->wireDT, 5.0);
    EXPECT_FALSE(c->wireK.has_value());
    EXPECT_FALSE(parseCommandLine(QStringList{"smasense", "--wire-stiffness-scale", "stiff"}));
}
