// The smoother's bank along A's parameter ridge (docs/decisions.md, entry 65), on a record of
// the evaluate matrix's rig chain where the forward pass's one Gaussian over h, Cv and the
// temperature shift ends off the whole record's posterior: T + 5 degC, square-10s (R is blind
// while the wire cools at 0 V), seed 25 (a tuning seed of entry 65). Switched off, the smoother
// smooths A's three terms as the forward pass ran them.
#include <gtest/gtest.h>

#include "analysis/evaluation_targets.h"
#include "app/session/evaluation_record.h"
#include "estimators/smoother_estimator.h"
#include "estimators/time_gap_guard.h"
#include "model/material_params.h"
#include "waveform/waveform_loader.h"

using namespace sma;

namespace {

est::RunMetrics smootherOn(const app::EvaluationRecord& rec, const MaterialParams& set, bool bank) {
    est::SmootherOptions o;
    o.bank = bank;
    est::TimeGapGuard e(std::make_unique<est::SmootherEstimator>(SmaModel(set, SystemKind::Spring),
                                                                 est::EstimatorSettings{},
                                                                 est::SelfsenseOptions(set.uncertainty), o));
    e.setWorkerThreads(1);
    return est::runEstimator(e, rec.input());
}

} // namespace

TEST(SmootherBank, BeatsTheSinglePassOnARigSquareWaveWithShiftedTemperatures) {
    app::EvaluationSetup setup;
    setup.chain = app::EvaluationChain::Rig;
    setup.rig = dev::defaultSimulatedRig();
    setup.filterSet = loadParams("thesis-table-3.1");
    const app::EvaluationRecord rec =
        app::makeEvaluationRecord(setup, analysis::plantCase("T+5"), loadWaveform("square-10s"), 25);
    const est::RunMetrics single = smootherOn(rec, setup.filterSet, false);
    const est::RunMetrics bank = smootherOn(rec, setup.filterSet, true);
    // Measured: single pass 0.0147 mm with the truth inside +-2 sd on 0.58 of the samples;
    // the bank 0.0115 mm and 1.00 (its three members at dTtr 3.0 / 1.4 / -0.2 degC start, weights
    // 0.34 / 0.52 / 0.15 of A's share).
    EXPECT_LT(bank.rmse_true_mm, 0.85 * single.rmse_true_mm);
    EXPECT_LT(single.cover2sigma_true, 0.7);
    EXPECT_GT(bank.cover2sigma_true, 0.9);
}

// Where the record pins the heat balance (the rig's thesis-full: the first pass's sd along the
// ridge 0.22 of A's prior, under SmootherOptions::bankMinRidge) the bank stays off and the
// smoother is the single pass's, to the bit.
TEST(SmootherBank, StaysOffWhereTheRecordPinsTheHeatBalance) {
    app::EvaluationSetup setup;
    setup.chain = app::EvaluationChain::Rig;
    setup.rig = dev::defaultSimulatedRig();
    setup.filterSet = loadParams("thesis-table-3.1");
    const app::EvaluationRecord rec =
        app::makeEvaluationRecord(setup, analysis::plantCase("T+5"), loadWaveform("thesis-full"), 21);
    EXPECT_EQ(smootherOn(rec, setup.filterSet, true).rmse_true_mm, smootherOn(rec, setup.filterSet, false).rmse_true_mm);
}
