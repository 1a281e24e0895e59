#include <gtest/gtest.h>

#include "model/material_params.h"
#include "model/phase_diagram.h"

using namespace sma;

TEST(PhaseDiagram, StripBoundariesFollowTheLinesOfEq237And238) {
    PhaseDiagram d(loadParams("thesis-table-3.1").material);
    // Forward strip at sigma = 100: T in [45 + 10, 58 + 10].
    EXPECT_TRUE(d.inForwardStrip(55.0, 100.0));
    EXPECT_TRUE(d.inForwardStrip(68.0, 100.0));
    EXPECT_TRUE(d.inForwardStrip(60.0, 100.0));
    EXPECT_FALSE(d.inForwardStrip(54.9, 100.0));
    EXPECT_FALSE(d.inForwardStrip(68.1, 100.0));
    // Reverse strip at sigma = 120: T in [60 + 10, 75 + 10].
    EXPECT_TRUE(d.inReverseStrip(70.0, 120.0));
    EXPECT_TRUE(d.inReverseStrip(85.0, 120.0));
    EXPECT_FALSE(d.inReverseStrip(69.9, 120.0));
    EXPECT_FALSE(d.inReverseStrip(85.1, 120.0));
    EXPECT_DOUBLE_EQ(d.thetaM(68.0, 100.0), 58.0);
    EXPECT_DOUBLE_EQ(d.thetaA(85.0, 120.0), 75.0);
}

TEST(PhaseDiagram, DscTemperaturesOverlapAtZeroStress) {
    PhaseDiagram d(loadParams("thesis-table-6.1").material);
    EXPECT_TRUE(d.overlapsAtZeroStress());
    EXPECT_EQ(d.algorithm(), ZoneAlgorithm::Overlapped);
    // 50 °C at zero stress lies in both strips (As 46.75..Af 61.75, Mf 47.24..Ms 57.58).
    EXPECT_TRUE(d.inForwardStrip(50.0, 0.0));
    EXPECT_TRUE(d.inReverseStrip(50.0, 0.0));
    EXPECT_EQ(d.classify(50.0, 0.0, +1.0), Transformation::Reverse);
    EXPECT_EQ(d.classify(50.0, 0.0, -1.0), Transformation::Forward);
}

TEST(PhaseDiagram, LiteratureSetIsSeparatedBelowTheCrossingStress) {
    // Ms and As lines cross where 58 + s/10 = 60 + s/12, i.e. s = 120 MPa.
    PhaseDiagram d(loadParams("thesis-table-3.1").material);
    EXPECT_FALSE(d.overlapsAtZeroStress());
    auto r = d.overlapStressRange(1000.0);
    ASSERT_TRUE(r.has_value());
    EXPECT_NEAR(r->first, 120.0, 0.3);
    // The full cycle reaches 155 MPa, inside the overlap, so the direction-aware rule is used.
    EXPECT_EQ(d.algorithm(), ZoneAlgorithm::Overlapped);
    // In the common area at 155 MPa the position-first rule of 2.7.1 misses forward.
    const double T = 73.2, s = 155.0;
    ASSERT_TRUE(d.inForwardStrip(T, s));
    ASSERT_TRUE(d.inReverseStrip(T, s));
    EXPECT_EQ(d.classifySeparated(T, s, -1.0), Transformation::Passive);
    EXPECT_EQ(d.classifyOverlapped(T, s, -1.0), Transformation::Forward);
}

TEST(PhaseDiagram, EqualSlopesNeverOverlapAndUseTheSeparatedRule) {
    SmaMaterial m = loadParams("thesis-table-3.1").material;
    m.CA = m.CM = 10;
    PhaseDiagram d(m);
    EXPECT_FALSE(d.overlapStressRange(1000.0).has_value());
    EXPECT_EQ(d.algorithm(), ZoneAlgorithm::Separated);
    // Heating in the reverse strip activates it; cooling there is passive (2.7.2 a/c).
    EXPECT_EQ(d.classify(70.0, 50.0, +0.5), Transformation::Reverse);
    EXPECT_EQ(d.classify(70.0, 50.0, -0.5), Transformation::Passive);
    EXPECT_EQ(d.classify(55.0, 50.0, -0.5), Transformation::Forward);
    EXPECT_EQ(d.classify(55.0, 50.0, +0.5), Transformation::Passive);
    EXPECT_EQ(d.classify(30.0, 50.0, +0.5), Transformation::Passive);
    // Both rules agree wherever the strips are disjoint.
    for (double T = 20; T < 120; T += 0.7)
        for (double s = 0; s < 300; s += 7)
            for (double P : {-1.0, 1.0})
                EXPECT_EQ(d.classifySeparated(T, s, P), d.classifyOverlapped(T, s, P)) << T << " " << s;
}
