// The smoother's second pass of A's terms (docs/decisions.md, entry 73), on records of the
// evaluate matrix's rig chain: where the first pass ends in a wrong mode of the h-Cv-dTtr ridge
// the second, started from there, ends near the whole record's posterior and is kept; where it
// explains R worse than the first it is dropped and the smoother is the single pass's, to the bit.
#include <gtest/gtest.h>

#include "analysis/evaluation_targets.h"
#include "app/session/evaluation_record.h"
#include "estimators/smoother_estimator.h"
#include "estimators/time_gap_guard.h"
#include "model/material_params.h"
#include "waveform/waveform_loader.h"

using namespace sma;

namespace {

struct Outcome {
    est::RunMetrics m;
    int kept = 0, rejected = 0;  // A's terms whose second pass was kept / dropped
    std::array<double, 5> params{};  // the smoother's h, Cv, dTtr, R_s, Ks at the first sample
};

app::EvaluationRecord rigRecord(const char* plant, const char* wave, std::uint64_t seed) {
    app::EvaluationSetup setup;
    setup.chain = app::EvaluationChain::Rig;
    setup.rig = dev::defaultSimulatedRig();
    setup.filterSet = loadParams("thesis-table-3.1");
    return app::makeEvaluationRecord(setup, analysis::plantCase(plant), loadWaveform(wave), seed);
}

Outcome smootherOn(const app::EvaluationRecord& rec, bool secondPass) {
    const MaterialParams set = loadParams("thesis-table-3.1");
    est::SmootherOptions o;
    o.secondPass = secondPass;
    auto inner = std::make_unique<est::SmootherEstimator>(SmaModel(set, SystemKind::Spring), est::EstimatorSettings{},
                                                          est::SelfsenseOptions(set.uncertainty), o);
    const est::SmootherEstimator* sm = inner.get();
    est::TimeGapGuard e(std::move(inner));
    e.setWorkerThreads(1);
    Outcome out;
    bool first = true;
    out.m = est::runEstimatorWatched(e, rec.input(), set, [&](std::size_t, const est::Estimate& x) {
        if (first)
            for (std::size_t i = 0; i < 5; ++i) out.params[i] = x.params[i];
        first = false;
    });
    for (int h : est::SelfsenseEstimator::kLearnedTerms) {
        out.kept += sm->secondPassOf(h) == est::SmootherEstimator::SecondPass::Kept;
        out.rejected += sm->secondPassOf(h) == est::SmootherEstimator::SecondPass::Rejected;
    }
    return out;
}

} // namespace

// h x 1.3, thesis-full, seed 35 (a held-out seed of entry 73, the run that motivated it): the
// first pass ends at h x 1.60, Cv x 0.86, dTtr -7.7 degC (the exact posterior: 1.33, 0.985,
// -0.7; decision 65's bayes-oracle run). Measured: single pass 0.0297 mm, with the second pass
// 0.0082 mm, its term at h x 1.36, Cv x 0.96, dTtr -1.8 degC.
TEST(SmootherSecondPass, LeavesAWrongModeOfTheFirstPass) {
    const app::EvaluationRecord rec = rigRecord("h1.3", "thesis-full", 35);
    const Outcome single = smootherOn(rec, false);
    const Outcome twice = smootherOn(rec, true);
    EXPECT_EQ(single.kept + single.rejected, 0);
    EXPECT_GE(twice.kept, 1);
    EXPECT_GT(single.m.rmse_true_mm, 0.02);
    EXPECT_LT(twice.m.rmse_true_mm, 0.4 * single.m.rmse_true_mm);
    EXPECT_GT(single.params[0], 1.5);                                   // h: the wrong mode
    EXPECT_NEAR(twice.params[0], 1.3, 0.1);                             // near the truth's 1.3
    EXPECT_GT(twice.params[2], single.params[2] + 4.0);                  // dTtr back towards 0
}

// T + 5 degC, thesis-partial, seed 23 (a tuning seed): run unguarded the second pass went off
// (0.98 mm); its innovations explain R worse than the first pass's, so it is dropped and the
// smoother's estimate is the single pass's.
TEST(SmootherSecondPass, IsDroppedWhereItExplainsTheRecordWorse) {
    const app::EvaluationRecord rec = rigRecord("T+5", "thesis-partial", 23);
    const Outcome single = smootherOn(rec, false);
    const Outcome twice = smootherOn(rec, true);
    EXPECT_GE(twice.rejected, 1);
    EXPECT_EQ(twice.kept, 0);
    EXPECT_EQ(twice.m.rmse_true_mm, single.m.rmse_true_mm);
    EXPECT_LT(twice.m.rmse_true_mm, 0.01);
}
