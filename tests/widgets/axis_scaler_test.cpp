#include <gtest/gtest.h>

#include "widgets/plot/axis_scaler.h"

using sma::ui::AxisMode;
using sma::ui::AxisScaler;

TEST(AxisScaler, AutoFollowsTheVisibleDataWithPadding) {
    AxisScaler s;
    s.update(0, 10);
    EXPECT_DOUBLE_EQ(s.lo(), -0.5);
    EXPECT_DOUBLE_EQ(s.hi(), 10.5);
    s.update(4, 5);
    EXPECT_DOUBLE_EQ(s.lo(), 3.95);
}

TEST(AxisScaler, ExpandOnlyNeverShrinksUntilReset) {
    AxisScaler s;
    s.setMode(AxisMode::ExpandOnly);
    s.update(0, 10);
    s.update(4, 5);
    EXPECT_DOUBLE_EQ(s.lo(), -0.5);
    EXPECT_DOUBLE_EQ(s.hi(), 10.5);
    s.update(-10, 0);
    EXPECT_DOUBLE_EQ(s.lo(), -11.0);
    s.reset();
    s.update(4, 5);
    EXPECT_DOUBLE_EQ(s.hi(), 5.05);
}

TEST(AxisScaler, FixedIgnoresDataAndRoundTripsThroughJson) {
    AxisScaler s;
    s.setFixed(2, 3);
    s.update(-100, 100);
    EXPECT_EQ(s.lo(), 2);
    EXPECT_EQ(s.hi(), 3);
    AxisScaler r;
    r.fromJson(s.toJson());
    EXPECT_EQ(r.mode(), AxisMode::Fixed);
    EXPECT_EQ(r.lo(), 2);
    EXPECT_EQ(r.hi(), 3);
}
