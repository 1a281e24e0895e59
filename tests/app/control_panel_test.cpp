// The Control tab's gains form (issue 23): every gain a gains file carries that shapes the command
// is on the form, and what the form shows is what the next run uses.
#include <gtest/gtest.h>

#include <QDoubleSpinBox>

#include "app/gui/control_panel.h"
#include "app/gui/main_window.h"

using sma::gui::ControlPanel;

TEST(ControlPanel, TheFeedForwardWeightAndBranchBlendOfTheGainsAreOnTheFormAndReachTheRun) {
    ControlPanel panel(nullptr, 0);
    sma::app::ControlChoice c;
    c.enabled = true;
    c.setpointSpec = "setpoint-steps";
    c.gains.feedForward = 0.7;
    c.gains.branchBlend_mm = 0.5;  // the beam's gains file
    c.gains.nisLimit = 3.0;        // not on the form: kept as given
    panel.setChoice(c);
    auto* blend = panel.findChild<QDoubleSpinBox*>("branchBlend_mm");
    auto* ff = panel.findChild<QDoubleSpinBox*>("feedForward");
    ASSERT_NE(blend, nullptr);
    ASSERT_NE(ff, nullptr);
    EXPECT_DOUBLE_EQ(blend->value(), 0.5);
    EXPECT_DOUBLE_EQ(ff->value(), 0.7);
    blend->setValue(1.25);
    ff->setValue(0.4);
    QString error;
    const auto choice = panel.choice(&error);
    ASSERT_TRUE(choice.has_value()) << error.toStdString();
    EXPECT_DOUBLE_EQ(choice->gains.branchBlend_mm, 1.25);
    EXPECT_DOUBLE_EQ(choice->gains.feedForward, 0.4);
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
