// The memory-parameter update (2.7.2, 6.2.1) on a heating -> cooling reversal inside a zone.
#include <gtest/gtest.h>

#include "model/material_params.h"
#include "sim/plant_simulator.h"
#include "test_profiles.h"

using namespace sma;

TEST(ModelMemory, ReversalInsideTheReverseZoneFreezesThenResumesFromTheNewBasePoint) {
    PlantSimulator sim(SmaModel(loadParams("thesis-table-3.1"), SystemKind::Spring), 1e-3);
    // Heat along the thesis-full ramp until the reverse transformation is half way.
    while (sim.state().xi > 0.5) sim.advance(0.01, profiles::thesisFull(sim.time() + 0.01));
    ASSERT_EQ(sim.state().status, Transformation::Reverse);
    const double xiHalf = sim.state().xi;
    // Cut the voltage: the wire cools inside the reverse strip -> passive, fractions frozen,
    // memory following the current point at every passive step.
    sim.advance(0.05, 0.0);
    ASSERT_EQ(sim.state().status, Transformation::Passive);
    EXPECT_NEAR(sim.state().xi, xiHalf, 0.01);
    // (reset at the start of the last 1 ms sub-step, so one sub-step behind)
    EXPECT_NEAR(sim.state().mem.T_j, sim.state().T, 0.1);
    EXPECT_DOUBLE_EQ(sim.state().mem.xi_j, sim.state().xi);
    // Re-heat: a new reverse segment starts at the current point with Z = 0, so xi is
    // continuous and the transformation resumes from the partial state (minor loop).
    const double xiBefore = sim.state().xi;
    int guard = 0;
    while (sim.state().status != Transformation::Reverse && guard++ < 2000) sim.advance(0.001, 7.0);
    ASSERT_EQ(sim.state().status, Transformation::Reverse);
    EXPECT_NEAR(sim.state().mem.xi_j, xiBefore, 1e-3);
    EXPECT_NEAR(sim.state().xi, xiBefore, 2e-3);
    sim.advance(5.0, 7.0);
    EXPECT_LT(sim.state().xi, 1e-6);  // and completes at the Af line
}

TEST(ModelMemory, BeginStepResetsMemoryOnStatusChangeAndKeepsItWhileActive) {
    SmaModel m(loadParams("thesis-table-3.1"), SystemKind::Spring);
    WireState s = m.initialState();
    // Put the wire inside the reverse strip, heating.
    s.T = 75.0;
    s.sigma = 100.0;
    m.beginStep(s, 7.0);
    ASSERT_EQ(s.status, Transformation::Reverse);
    const PhaseMemory first = s.mem;
    EXPECT_DOUBLE_EQ(first.T_j, 75.0);
    s.T = 76.0;
    s.sigma = 103.0;
    m.commitFractions(s);
    m.beginStep(s, 7.0);
    EXPECT_EQ(s.status, Transformation::Reverse);
    EXPECT_DOUBLE_EQ(s.mem.T_j, first.T_j);  // unchanged within the active segment
    m.beginStep(s, 0.0);                       // cooling
    EXPECT_EQ(s.status, Transformation::Passive);
    EXPECT_DOUBLE_EQ(s.mem.T_j, 76.0);
}
