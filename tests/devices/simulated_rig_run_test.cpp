// The simulated rig as `evaluate --chain rig` runs it: the product's SimulatedDaq and
// RigProcessor in lock step, with the plant's truth on every sample; a waveform across the
// wire means the same stroke as in `simulate`; the interlock works from the wire's own set.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "devices/rig/safety_limiter.h"
#include "devices/simulated/simulated_rig_run.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

using namespace sma;
using namespace sma::dev;

namespace {

double initialR(const MaterialParams& p, SystemKind s) {
    const SmaModel m(p, s);
    return m.measuredResistance(m.initialState());
}

RigConfig simulatedRig(const MaterialParams& p, SystemKind system) {
    RigConfig c = defaultSimulatedRig();
    c.simulation.paramsSet = p;
    c.simulation.system = toString(system);
    c.limits.thermal.wire = wireThermalModel(p, system);
    return c;
}

double stroke(const std::vector<double>& d) {
    const auto [lo, hi] = std::minmax_element(d.begin(), d.end());
    return *hi - *lo;
}

} // namespace

TEST(SimulatedRigRun, EverySampleCarriesThePlantTruthAndTheProgramRunsToItsEnd) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    const Waveform w = loadWaveform("thesis-full");
    const SimulatedRigRun run = runSimulatedRig(simulatedRig(p, SystemKind::Spring), w, initialR(p, SystemKind::Spring));
    ASSERT_TRUE(run.faults.empty()) << run.faults.front();
    ASSERT_GT(run.samples.size(), 2900u);
    EXPECT_GE(run.samples.back().program_t_s, w.duration_s());
    EXPECT_LT(run.samples.back().t_s, w.duration_s() + 0.2);
    std::size_t measured = 0;
    for (const RigSample& s : run.samples) {
        ASSERT_TRUE(s.truth.known()) << "t " << s.t_s;
        // The laser sees the true displacement within one 10-bit step (0.12 mm at 25 mm/V), the
        // zero's own rounding and its noise (0.5 mV = 0.0125 mm sd).
        ASSERT_NEAR(s.delta_meas_mm, s.truth.delta_mm, 0.2) << "t " << s.t_s;
        if (std::isfinite(s.R_meas_ohm)) {
            ++measured;
            EXPECT_NEAR(s.R_meas_ohm, s.truth.R_ohm, 6.0 * std::sqrt(s.R_var_ohm2) + 0.05) << "t " << s.t_s;
        }
    }
    EXPECT_GT(measured, run.samples.size() / 3);
}

TEST(SimulatedRigRun, AWaveformAcrossTheWireGivesTheStrokeOfSimulate) {
    // thesis-decaying states its volts across the wire (the thesis's chapter-3 convention): the
    // rig sets the supply to V (R + R0) / R, so the wire moves as in `simulate` (within 3 %).
    const MaterialParams p = loadParams("thesis-table-3.1");
    const Waveform w = loadWaveform("thesis-decaying");
    ASSERT_EQ(w.across(), Waveform::Across::Wire);
    std::vector<double> sim;
    runSimulatedExperiment(SmaModel(p, SystemKind::Spring), w, {}, [&](const ExperimentRow& r) { sim.push_back(r.delta_true_mm); });
    const SimulatedRigRun run = runSimulatedRig(simulatedRig(p, SystemKind::Spring), w, initialR(p, SystemKind::Spring));
    std::vector<double> rig;
    for (const RigSample& s : run.samples) rig.push_back(s.truth.delta_mm);
    EXPECT_GT(stroke(sim), 3.0);
    EXPECT_NEAR(stroke(rig) / stroke(sim), 1.0, 0.03) << "rig " << stroke(rig) << " mm, simulate " << stroke(sim) << " mm";

    // The same volts across wire + R0 (the supply's set-point as it is) deliver much less.
    Waveform supply = w;
    supply.setAcross(Waveform::Across::WireR0);
    const SimulatedRigRun low = runSimulatedRig(simulatedRig(p, SystemKind::Spring), supply, initialR(p, SystemKind::Spring));
    std::vector<double> rigLow;
    for (const RigSample& s : low.samples) rigLow.push_back(s.truth.delta_mm);
    EXPECT_LT(stroke(rigLow), 0.7 * stroke(sim));
}

TEST(SimulatedRigRun, TheBeamsInterlockKeepsItsWireWithinTheLimitAndTheHysteresis) {
    // thesis-full unscaled on the beam's 90 mm wire would heat it far past 150 °C: the interlock,
    // on the beam wire's own heat balance, cuts the heating; the true temperature may pass the
    // limit by no more than the documented hysteresis (5 °C).
    const MaterialParams p = loadParams("thesis-table-6.1");
    const Waveform w = loadWaveform("thesis-full");
    RigConfig c = simulatedRig(p, SystemKind::Beam);
    const SimulatedRigRun run = runSimulatedRig(c, w, initialR(p, SystemKind::Beam));
    double hottest = -1e9;
    for (const RigSample& s : run.samples) hottest = std::max(hottest, s.truth.T_C);
    EXPECT_LE(hottest, c.limits.maxWireTemperature_C + c.limits.thermal.hysteresis_C);
    EXPECT_GT(hottest, c.limits.maxWireTemperature_C - 20.0);  // it did get hot: the cut was needed
    const bool cut = std::any_of(run.limits.begin(), run.limits.end(),
                                 [](const std::string& l) { return l.find("temperature") != std::string::npos; });
    EXPECT_TRUE(cut) << "no over-temperature cut was reported";
}

TEST(SimulatedRigRun, RefusesARigThatIsNotSimulated) {
    RigConfig c = defaultSimulatedRig();
    c.daqKind = RigConfig::DaqKind::Arduino;
    EXPECT_THROW(runSimulatedRig(c, loadWaveform("thesis-full"), 20.0), std::invalid_argument);
}
