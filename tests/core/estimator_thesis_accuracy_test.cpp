// The five thesis estimators on simulated recordings with the truth known (issue 3 §3):
// plant and filter share the Table 3.1 set (spring), resistance noise sd 0.05 Ω, seed 42,
// 100 Hz, waveforms thesis-full, thesis-partial, thesis-decaying.
//  * every variant: displacement RMSE and max error against the truth within 2x of what the
//    variant reaches on that recording (measured values in allCases(), so a regression of
//    more than 2x fails);
//  * ekf-explicit and ukf (both sigma-point modes): mean NIS in [0.7, 1.5] on every run;
//  * no estimate field is ever non-finite and no run diverges.
// The figures are printed (and recorded as test properties) for the README/report.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "estimators/estimator.h"
#include "estimators/offline_run.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

namespace sma::est {
namespace {

constexpr std::uint64_t kSeed = 42;

struct SimRecording {
    std::vector<double> t, V, R, deltaTrue;
    EstimationInput input() const {
        EstimationInput in;
        in.t = t;
        in.V = V;
        in.R = R;
        in.deltaTrue = &deltaTrue;
        return in;
    }
};

const SimRecording& recording(const std::string& waveform) {
    static std::map<std::string, SimRecording> cache;
    auto it = cache.find(waveform);
    if (it != cache.end()) return it->second;
    const SmaModel plant(loadParams("thesis-table-3.1"), SystemKind::Spring);
    SimulatedExperimentOptions opt;
    opt.dt_s = 0.01;
    opt.noiseR_ohm = 0.05;
    opt.seed = kSeed;
    SimRecording rec;
    runSimulatedExperiment(plant, loadWaveform(waveform), opt, [&](const ExperimentRow& r) {
        rec.t.push_back(r.t_s);
        rec.V.push_back(r.V_sma_V);
        rec.R.push_back(r.R_meas_ohm);
        rec.deltaTrue.push_back(r.delta_true_mm);
    });
    return cache.emplace(waveform, std::move(rec)).first->second;
}

struct Case {
    std::string filter;
    bool regenerate = false;
    std::string waveform;
    double rmse_mm = 0, max_mm = 0;  // as measured (the test prints them); bounds are 2x these
};

std::string caseName(const testing::TestParamInfo<Case>& info) {
    std::string s = info.param.filter + (info.param.regenerate ? "_regenerate" : "") + "_" + info.param.waveform;
    for (char& c : s)
        if (c == '-') c = '_';
    return s;
}

class ThesisEstimatorAccuracy : public testing::TestWithParam<Case> {};

TEST_P(ThesisEstimatorAccuracy, TracksTheTrueDisplacementWithConsistentInnovations) {
    const Case& c = GetParam();
    ASSERT_LE(recording(c.waveform).t.size(), 8001u);
    EstimatorSettings settings;
    settings.regenerateSigmaPoints = c.regenerate;
    auto e = makeEstimator(c.filter, loadParams("thesis-table-3.1"), SystemKind::Spring, settings);
    ASSERT_EQ(e->name(), c.filter);
    bool finite = true;
    const RunMetrics m = runEstimator(*e, recording(c.waveform).input(), [&](size_t, const Estimate& est) {
        for (double v : {est.T_C, est.sigma_MPa, est.xi, est.xiS, est.delta_mm, est.delta_sd_mm, est.R_pred_ohm,
                         est.innov_ohm, est.nis, est.P_T, est.P_sigma})
            finite = finite && std::isfinite(v);
    });
    std::printf("  %-13s%-11s %-16s rmse %.4f mm  max %.4f mm  mean NIS %.3f\n", c.filter.c_str(),
                c.regenerate ? " (regen)" : "", c.waveform.c_str(), m.rmse_true_mm, m.max_err_true_mm, m.mean_nis);
    RecordProperty("rmse_mm", std::to_string(m.rmse_true_mm));
    RecordProperty("max_err_mm", std::to_string(m.max_err_true_mm));
    RecordProperty("mean_nis", std::to_string(m.mean_nis));
    EXPECT_TRUE(finite);
    EXPECT_FALSE(m.diverged);
    EXPECT_LE(m.rmse_true_mm, 2.0 * c.rmse_mm);
    EXPECT_LE(m.max_err_true_mm, 2.0 * c.max_mm);
    if (c.filter == "ekf-explicit" || c.filter == "ukf") {
        EXPECT_GE(m.mean_nis, 0.7);
        EXPECT_LE(m.mean_nis, 1.5);
    }
}

// RMSE / max error as measured, mm (seed 42, 0.05 ohm, 100 Hz; printed by the test).
std::vector<Case> allCases() {
    return {
        {"ekf-implicit", false, "thesis-full", 0.0117, 0.0237},
        {"ekf-explicit", false, "thesis-full", 0.0013, 0.0025},
        {"ukf", false, "thesis-full", 0.0151, 0.0428},
        {"ekf-varq", false, "thesis-full", 0.0044, 0.0150},
        {"ekf-aug", false, "thesis-full", 0.0038, 0.0273},
        {"ukf", true, "thesis-full", 0.0151, 0.0428},
        {"ekf-implicit", false, "thesis-partial", 0.0150, 0.0382},
        {"ekf-explicit", false, "thesis-partial", 0.0058, 0.0157},
        {"ukf", false, "thesis-partial", 0.0142, 0.0448},
        {"ekf-varq", false, "thesis-partial", 0.0064, 0.0249},
        {"ekf-aug", false, "thesis-partial", 0.0062, 0.0406},
        {"ukf", true, "thesis-partial", 0.0142, 0.0449},
        {"ekf-implicit", false, "thesis-decaying", 0.0100, 0.0366},
        {"ekf-explicit", false, "thesis-decaying", 0.0029, 0.0161},
        {"ukf", false, "thesis-decaying", 0.0114, 0.0531},
        {"ekf-varq", false, "thesis-decaying", 0.0062, 0.0288},
        {"ekf-aug", false, "thesis-decaying", 0.0088, 0.0377},
        {"ukf", true, "thesis-decaying", 0.0114, 0.0531},
    };
}

INSTANTIATE_TEST_SUITE_P(TableThreeOneSpring, ThesisEstimatorAccuracy, testing::ValuesIn(allCases()), caseName);

} // namespace
} // namespace sma::est
