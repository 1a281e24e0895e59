// How a simulated wire is set off its parameter set (model/wire_deviation.h).
#include <gtest/gtest.h>

#include "model/wire_deviation.h"

using namespace sma;

TEST(WireDeviation, MovesTheSystemsOwnHeatTransferAndStiffness) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    const ModelAdjust d{0.9, 1.1, 5.0, 0.2, 1.05};
    const MaterialParams spring = deviated(p, SystemKind::Spring, d);
    EXPECT_DOUBLE_EQ(spring.convection.scale, 0.9 * p.convection.scale);
    EXPECT_DOUBLE_EQ(spring.beam.convection->scale, p.beam.convection->scale);  // not the beam's
    EXPECT_DOUBLE_EQ(spring.spring.Ks_N_per_mm, 1.05 * p.spring.Ks_N_per_mm);
    EXPECT_DOUBLE_EQ(spring.beam.geometry.EI_Nmm2, p.beam.geometry.EI_Nmm2);
    EXPECT_DOUBLE_EQ(spring.cvScale, 1.1 * p.cvScale);
    EXPECT_DOUBLE_EQ(spring.material.As, p.material.As + 5.0);
    EXPECT_DOUBLE_EQ(spring.material.Mf, p.material.Mf + 5.0);
    EXPECT_DOUBLE_EQ(spring.R_series_ohm, p.R_series_ohm + 0.2);
    // The beam rig has its own convection (Table 4.1) and its stiffness is EI.
    const MaterialParams beam = deviated(p, SystemKind::Beam, d);
    EXPECT_DOUBLE_EQ(beam.beam.convection->scale, 0.9 * p.beam.convection->scale);
    EXPECT_DOUBLE_EQ(beam.convection.scale, p.convection.scale);
    EXPECT_DOUBLE_EQ(beam.beam.geometry.EI_Nmm2, 1.05 * p.beam.geometry.EI_Nmm2);
    EXPECT_DOUBLE_EQ(beam.spring.Ks_N_per_mm, p.spring.Ks_N_per_mm);
    EXPECT_TRUE(beam.validate().empty());
}

TEST(WireDeviation, NoneIsTheSetItselfAndImpossibleValuesAreNamed) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    const ModelAdjust none;
    EXPECT_TRUE(isNoDeviation(none));
    EXPECT_EQ(json::dump(deviated(p, SystemKind::Spring, none).toJson()), json::dump(p.toJson()));
    EXPECT_EQ(describeDeviation({0.9, 1, 5, 0.2, 1.05}), "h x0.9, Cv x1, +5 °C, +0.2 ohm, stiffness x1.05");
    const auto e = validateDeviation({0.0, 1, 60, -1, 1});
    ASSERT_EQ(e.size(), 3u);
    EXPECT_EQ(e[0], "h_scale (0) must be in (0, 10]");
    EXPECT_EQ(e[1], "T_shift_C (60) must be within ±50 °C");
    EXPECT_EQ(e[2], "R_series_ohm (-1) must be in [0, 100] ohm");
}
