// The model-adequacy monitor: a warning, naming the parameter and the likely cause, when a learned
// parameter runs beyond the set's stated spread or the innovations stay too large.
#include <gtest/gtest.h>

#include <cmath>

#include "estimators/model_adequacy_monitor.h"
#include "estimators/offline_run.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

namespace sma::est {
namespace {

const std::vector<std::string> kNames{"h_scale", "cv_scale", "dTtr_C", "Rs_ohm", "Ks_scale", "p_Ks_free"};

Estimate quiet() {
    Estimate e;
    e.T_C = 26;
    e.zone = 0;
    e.nis = 1.0;
    e.params = {1.0, 1.0, 0.0, 0.0, 1.0, 0.04};
    return e;
}

TEST(ModelAdequacyMonitor, StaysQuietWhileTheLearnedParametersAreInsideTheStatedSpread) {
    const MaterialParams set = loadParams("thesis-table-3.1");  // h 20 %, 3.5 °C, ...
    ModelAdequacyMonitor m(set, kNames);
    Estimate e = quiet();
    e.params[0] = std::exp(2.9 * 0.2);  // h x 1.79: 2.9 sd
    e.params[2] = -10.0;                // 2.9 sd
    for (int k = 0; k < 1000; ++k) EXPECT_FALSE(m.update(0.01 * k, e, true).has_value());
    EXPECT_TRUE(m.warnings().empty());
}

TEST(ModelAdequacyMonitor, NamesADriftBeyondThreeSdOnceWithTheLikelyCause) {
    const MaterialParams set = loadParams("thesis-table-3.1");
    ModelAdequacyMonitor m(set, kNames);
    Estimate e = quiet();
    e.T_C = 110;  // hot: austenite
    e.params[2] = -12.0;  // 3.4 sd
    const auto w = m.update(8.5, e, true);
    ASSERT_TRUE(w.has_value());
    EXPECT_EQ(w->cause, "drift:dTtr_C");
    EXPECT_NE(w->text.find("dTtr_C"), std::string::npos) << w->text;
    EXPECT_NE(w->text.find("rhoA"), std::string::npos) << w->text;   // hot: the austenite resistivity
    EXPECT_NE(w->text.find("8.5 s"), std::string::npos) << w->text;
    EXPECT_FALSE(m.update(8.51, e, true).has_value()) << "once per cause";
    EXPECT_EQ(m.warnings().size(), 1u);
}

TEST(ModelAdequacyMonitor, SustainedLargeInnovationsWarnButASingleSpikeDoesNot) {
    const MaterialParams set = loadParams("thesis-table-3.1");
    ModelAdequacyMonitor m(set, kNames);
    Estimate e = quiet();
    e.nis = 100.0;  // one outlier: the window mean reaches 1.99 (100 samples), 1.198 at the levels (500)
    EXPECT_FALSE(m.update(0.0, e, true).has_value());
    e.nis = 1.0;
    for (int k = 1; k < 300; ++k) EXPECT_FALSE(m.update(0.01 * k, e, true).has_value());
    e.nis = 3.5;
    e.zone = 2;  // forward transformation
    std::optional<AdequacyWarning> w;
    for (int k = 300; k < 500 && !w; ++k) w = m.update(0.01 * k, e, true);
    ASSERT_TRUE(w.has_value());
    EXPECT_EQ(w->cause, "nis");
    EXPECT_NE(w->text.find("resistance model"), std::string::npos) << w->text;
}

// selfsense with the builtin set on a simulated recording of wire (0.05 ohm); the monitor's warnings.
std::vector<AdequacyWarning> warningsOn(const MaterialParams& wire, const char* waveform, unsigned seed) {
    const MaterialParams set = loadParams("thesis-table-3.1");
    std::vector<double> t, V, R;
    SimulatedExperimentOptions opt;
    opt.seed = seed;
    runSimulatedExperiment(SmaModel(wire, SystemKind::Spring), loadWaveform(waveform), opt,
                           [&](const ExperimentRow& r) {
                               t.push_back(r.t_s);
                               V.push_back(r.V_sma_V);
                               R.push_back(r.R_meas_ohm);
                           });
    EstimationInput in;
    in.t = t, in.V = V, in.R = R;
    EstimatorSettings s;
    s.r = 0.05 * 0.05;
    auto f = makeEstimator("selfsense", set, SystemKind::Spring, s);
    ModelAdequacyMonitor m(set, f->parameterNames());
    runEstimator(*f, in, [&](std::size_t k, const Estimate& x) { m.update(in.t[k], x, std::isfinite(in.R[k])); });
    return m.warnings();
}

TEST(ModelAdequacyMonitor, WarnsWithinTenSecondsOnAWireWhoseAusteniteResistivityIsOnePercentOff) {
    MaterialParams wire = loadParams("thesis-table-3.1");
    wire.material.rhoA *= 1.01;
    const auto w = warningsOn(wire, "thesis-full", 9);
    ASSERT_FALSE(w.empty());
    EXPECT_LT(w.front().t_s, 10.0);  // measured: 7.7 s, at the first hot phase
}

TEST(ModelAdequacyMonitor, ALongRunOfSlightlyLargeInnovationsAtTheLevelsNamesTheResistivities) {
    const MaterialParams set = loadParams("thesis-table-3.1");
    ModelAdequacyMonitor m(set, kNames);
    Estimate e = quiet();
    e.nis = 1.2;  // below the level rule's limit (1.24): noise
    for (int k = 0; k < 2000; ++k) EXPECT_FALSE(m.update(0.01 * k, e, true).has_value());
    e.nis = 1.3;
    e.zone = 1;  // a transformation: the level rule does not count it
    for (int k = 2000; k < 3000; ++k) EXPECT_FALSE(m.update(0.01 * k, e, true).has_value());
    e.zone = 0;
    std::optional<AdequacyWarning> w;
    int k = 3000;
    for (; k < 4000 && !w; ++k) w = m.update(0.01 * k, e, true);
    ASSERT_TRUE(w.has_value());
    EXPECT_EQ(w->cause, "nis:levels");
    EXPECT_GT(k, 3000 + 150) << "the window is 500 passive samples: 200 of them at 1.3 to pass 1.24";
    EXPECT_NE(w->text.find("rhoA"), std::string::npos) << w->text;
    EXPECT_NE(w->text.find("rhoM"), std::string::npos) << w->text;
}

TEST(ModelAdequacyMonitor, WarnsOnAWireWhoseResistivitiesAreBothTwoPercentLow) {
    // Both levels 2 % low look like a series resistance of -0.4 ohm (1.3 of its stated sd) but for
    // the 0.05 ohm between them; measured (scripts/wire_uncalibrated_targets.py): selfsense's error
    // leaves the band and the target at 0.8 s, the level rule fires at 8.5 s.
    MaterialParams wire = loadParams("thesis-table-3.1");
    wire.material.rhoA *= 0.98;
    wire.material.rhoM *= 0.98;
    const auto w = warningsOn(wire, "square-10s", 1);
    ASSERT_FALSE(w.empty());
    EXPECT_LT(w.front().t_s, 10.8);
}

TEST(ModelAdequacyMonitor, StaysQuietOnTheMatchedWire) {
    for (const char* wave : {"thesis-full", "square-10s"})
        EXPECT_TRUE(warningsOn(loadParams("thesis-table-3.1"), wave, 2).empty()) << wave;
}

} // namespace
} // namespace sma::est
