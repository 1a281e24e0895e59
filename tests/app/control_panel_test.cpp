// The Control tab's gains form (issue 23): every gain a gains file carries that shapes the command
// is on the form, and what the form shows is what the next run uses; smasense --control fills it.
#include <gtest/gtest.h>

#include <QDoubleSpinBox>

#include "app/gui/control_panel.h"
#include "app/gui/command_line.h"
#include "app/gui/main_window.h"
#include "app/gui/scripted_run.h"

using sma::gui::ControlPanel;

TEST(ControlPanel, TheFeedForwardWeightAndBranchBlendOfTheGainsAreOnTheFormAndReachTheRun) {
    ControlPanel panel(nullptr, 0);
    sma::app::ControlChoice c;
    c.enabled = true;
    c.setpointSpec = "setpoint-steps";
    c.gains.feedForward = 0.7;
    c.gains.branchBlend_mm = 0.5;  // the beam's gains file
    c.gains.holdAfter_s = 2.0;     // the spring's gains file
    c.gains.nisLimit = 3.0;        // not on the form: kept as given
    panel.setChoice(c);
    auto* blend = panel.findChild<QDoubleSpinBox*>("branchBlend_mm");
    auto* ff = panel.findChild<QDoubleSpinBox*>("feedForward");
    ASSERT_NE(blend, nullptr);
    ASSERT_NE(ff, nullptr);
    EXPECT_DOUBLE_EQ(blend->value(), 0.5);
    EXPECT_DOUBLE_EQ(ff->value(), 0.7);
    auto* hold = panel.findChild<QDoubleSpinBox*>("holdAfter_s");
    ASSERT_NE(hold, nullptr);
    EXPECT_DOUBLE_EQ(hold->value(), 2.0);
    hold->setValue(3.0);
    blend->setValue(1.25);
    ff->setValue(0.4);
    QString error;
    const auto choice = panel.choice(&error);
    ASSERT_TRUE(choice.has_value()) << error.toStdString();
    EXPECT_DOUBLE_EQ(choice->gains.branchBlend_mm, 1.25);
    EXPECT_DOUBLE_EQ(choice->gains.feedForward, 0.4);
    EXPECT_DOUBLE_EQ(choice->gains.holdAfter_s, 3.0);
    EXPECT_DOUBLE_EQ(choice->gains.holdEnter_mm, sma::ctrl::ControlGains{}.holdEnter_mm);
    EXPECT_DOUBLE_EQ(choice->gains.nisLimit, 3.0);
}

TEST(ControlPanel, TheControlViewBringsTheControlTabToTheFront) {
    sma::gui::MainWindow w;
    w.show();
    w.showView("rig");
    auto* panel = w.findChild<ControlPanel*>();
    ASSERT_NE(panel, nullptr);
    EXPECT_FALSE(panel->isVisible());
    w.showView("control");  // as smasense --screenshot-view control does
    EXPECT_TRUE(panel->isVisible());
}

TEST(ControlPanel, TheCommandLinesControlOptionsFillTheControlTabAsSmasenseCliRunTakesThem) {
    sma::gui::MainWindow w;
    const auto options = sma::gui::parseCommandLine(QStringList{"smasense", "--control", "displacement", "--setpoint",
                                                                "setpoint-sine-0.05Hz", "--feedback", "laser"});
    ASSERT_TRUE(options);
    sma::gui::ScriptedRun script(&w, *options);
    ASSERT_TRUE(script.apply());
    const auto s = w.collectSettings();
    ASSERT_TRUE(s.has_value());
    EXPECT_TRUE(s->control.enabled);
    EXPECT_EQ(s->control.setpointSpec, "setpoint-sine-0.05Hz");
    EXPECT_FALSE(s->control.setpoint.empty());
    EXPECT_EQ(s->control.feedback, "laser");

    // Worded as smasense-cli run's errors: a set-point without --control, another mode, a replay.
    EXPECT_FALSE(sma::gui::parseCommandLine(QStringList{"smasense", "--setpoint", "setpoint-steps"}));
    EXPECT_FALSE(sma::gui::parseCommandLine(QStringList{"smasense", "--control", "position"}));
    EXPECT_FALSE(sma::gui::parseCommandLine(QStringList{"smasense", "--control", "displacement", "--rig", "r.csv"}));
    // A feedback that is no filter is named when the options are applied, and nothing changes.
    const auto bad = sma::gui::parseCommandLine(QStringList{"smasense", "--control", "displacement", "--feedback", "bogus"});
    ASSERT_TRUE(bad);
    sma::gui::ScriptedRun badScript(&w, *bad);
    EXPECT_FALSE(badScript.apply());
}
