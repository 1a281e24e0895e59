// Every estimator weights a measurement by the variance the sample carries (a rig that knows
// its noise sends var(R) with each sample) and falls back to EstimatorSettings::r without one.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "estimators/estimator.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

namespace sma::est {
namespace {

std::vector<ExperimentRow> partialCycle() {
    const MaterialParams p = loadParams("thesis-table-3.1");
    const SmaModel plant(p, SystemKind::Spring);
    SimulatedExperimentOptions opt;
    opt.seed = 5;
    std::vector<ExperimentRow> out;
    runSimulatedExperiment(plant, loadWaveform("thesis-partial"), opt, [&](const ExperimentRow& r) { out.push_back(r); });
    return out;
}

// Runs the estimator with R offset by +3 ohm (a gross error) on every sample.
std::vector<double> temperatures(const std::string& name, const std::vector<ExperimentRow>& rows, double sampleVariance,
                                 double offset_ohm = 3.0) {
    auto e = makeEstimator(name, loadParams("thesis-table-3.1"), SystemKind::Spring);
    std::vector<double> T;
    for (const auto& r : rows) {
        Sample s{r.t_s, r.V_sma_V, r.R_meas_ohm + offset_ohm};
        s.R_var_ohm2 = sampleVariance;
        T.push_back(e->step(s).T_C);
    }
    return T;
}

double maxDifference(const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0;
    for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
    return m;
}

} // namespace

TEST(EstimatorMeasurementVariance, AHugeSampleVarianceMakesABadMeasurementHarmless) {
    const auto rows = partialCycle();
    for (const auto& name : estimatorNames()) {
        if (name == "openloop") continue;
        const auto Tskip = temperatures(name, rows, std::nan(""), std::nan(""));  // no measurement at all
        const auto Tdefault = temperatures(name, rows, std::nan(""));            // weighted with r = 0.0025
        const auto Thuge = temperatures(name, rows, 1e8);
        EXPECT_LT(maxDifference(Thuge, Tskip), 0.002) << name;  // measured 0.00088
        // measured 7.1
        EXPECT_GT(maxDifference(Tdefault, Tskip), 3.5) << name << ": the +3 ohm bias should move the r-weighted estimate";
    }
}

TEST(EstimatorMeasurementVariance, NisIsComputedAgainstTheSampleVariance) {
    const auto rows = partialCycle();
    auto a = makeEstimator("ukf", loadParams("thesis-table-3.1"), SystemKind::Spring);
    auto b = makeEstimator("ukf", loadParams("thesis-table-3.1"), SystemKind::Spring);
    double nisA = 0, nisB = 0;
    for (const auto& r : rows) {
        Sample s{r.t_s, r.V_sma_V, r.R_meas_ohm};
        nisA += a->step(s).nis;
        s.R_var_ohm2 = 100 * 0.0025;  // told the noise is 10x larger in sd
        nisB += b->step(s).nis;
    }
    EXPECT_LT(nisB, 0.02 * nisA);  // measured 0.010
}

} // namespace sma::est
