// The five thesis estimators on simulated recordings with the truth known (issue 3 §3):
// plant and filter share the Table 3.1 set (spring), resistance noise sd 0.05 Ω, seed 42,
// 100 Hz, waveforms thesis-full, thesis-partial, thesis-decaying.
//  * every variant: displacement RMSE <= 0.05 mm and max error <= 0.2 mm against the truth;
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
    EXPECT_LE(m.rmse_true_mm, 0.05);
    EXPECT_LE(m.max_err_true_mm, 0.2);
    if (c.filter == "ekf-explicit" || c.filter == "ukf") {
        EXPECT_GE(m.mean_nis, 0.7);
        EXPECT_LE(m.mean_nis, 1.5);
    }
}

std::vector<Case> allCases() {
    std::vector<Case> out;
    for (const char* w : {"thesis-full", "thesis-partial", "thesis-decaying"}) {
        for (const char* f : {"ekf-implicit", "ekf-explicit", "ukf", "ekf-varq", "ekf-aug"}) out.push_back({f, false, w});
        out.push_back({"ukf", true, w});
    }
    return out;
}

INSTANTIATE_TEST_SUITE_P(TableThreeOneSpring, ThesisEstimatorAccuracy, testing::ValuesIn(allCases()), caseName);

} // namespace
} // namespace sma::est
