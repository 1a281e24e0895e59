// The heat-transfer fit (4.4.4) against simulated recordings whose plant has a known h.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>

#include "calibration/heat_fit.h"
#include "io/recording_reader.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

namespace sma::cal {
namespace {

// A simulated lab recording: the plant runs with `plant`, the laser has the simulator's noise.
HeatFitInput simulatedRecording(const MaterialParams& plant, SystemKind system, const Waveform& wave,
                                std::uint64_t seed = 7) {
    HeatFitInput in;
    in.source = "simulated";
    SimulatedExperimentOptions opt;
    opt.seed = seed;
    runSimulatedExperiment(SmaModel(plant, system), wave, opt, [&](const ExperimentRow& r) {
        in.t_s.push_back(r.t_s);
        in.V_sma_V.push_back(r.V_sma_V);
        in.delta_meas_mm.push_back(r.delta_meas_mm);
    });
    return in;
}

TEST(CalibrationHeatFit, RecoversTheSpringPlantsHFromTheNominalSetAndCutsTheMaxErrorThreefold) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    MaterialParams plant = nominal;
    plant.convection.scale = 0.9;  // the plant's h is 0.9 x nominal
    const HeatFitInput in = simulatedRecording(plant, SystemKind::Spring, loadWaveform("thesis-full"));

    int reports = 0, stage = 0, stages = 0;
    double lastObjective = INFINITY, lastFraction = 0;
    bool monotone = true, forward = true;
    CalibrationControl control;
    control.onProgress = [&](const CalibrationProgress& p) {
        ++reports;
        if (p.stage != stage) lastObjective = INFINITY;  // a new sub-step: a new objective
        if (p.objective > lastObjective + 1e-12) monotone = false;
        if (p.fraction < lastFraction) forward = false;
        stage = p.stage;
        stages = p.stages;
        lastObjective = p.objective;
        lastFraction = p.fraction;
    };
    const HeatFitResult r = fitHeatTransfer(in, nominal, {}, control);

    EXPECT_GE(r.max_err_before_mm, 12.0 * r.max_err_after_mm)  // measured 28.5x
        << "before " << r.max_err_before_mm << " mm, after " << r.max_err_after_mm << " mm";
    EXPECT_LT(r.rmse_after_mm, r.rmse_before_mm / 30);  // measured 67x
    ASSERT_EQ(r.fitted.model, ConvectionModel::QuadraticT);
    const double h0 = 0.9 * nominal.convection.h0, h1 = 0.9 * nominal.convection.h1;
    EXPECT_NEAR(r.fitted.h0 / h0, 1.0, 0.001)  /* measured 0.9996 */ << "h0 " << r.fitted.h0 << " vs plant " << h0;
    EXPECT_NEAR(r.fitted.h1 / h1, 1.0, 0.004)  /* measured 1.0016 */ << "h1 " << r.fitted.h1 << " vs plant " << h1;
    EXPECT_TRUE(r.converged) << r.stopReason;
    EXPECT_GT(reports, 5);
    EXPECT_TRUE(monotone) << "within a stage the best objective reported per iteration must never rise";
    EXPECT_TRUE(forward) << "the progress fraction must never go back";
    EXPECT_EQ(stage, 3) << "5 ms, 2.5 ms, then the final 1 ms stage";
    EXPECT_EQ(stages, 3);
    EXPECT_EQ(r.stages, 3);
    EXPECT_EQ(r.objectiveHistory.size(), static_cast<size_t>(r.iterations) + 1);
    EXPECT_NEAR(r.objectiveHistory.back(), r.objective_after_mm, 1e-9);
    std::cout << "[ measured ] spring thesis-full: " << r.iterations << " iterations, " << r.evaluations
              << " evaluations, " << r.seconds << " s; max err " << r.max_err_before_mm << " -> "
              << r.max_err_after_mm << " mm; h0 x" << r.fitted.h0 / h0 << ", h1 x" << r.fitted.h1 / h1 << "\n";
}

TEST(CalibrationHeatFit, PathAndResultDoNotDependOnTheNumberOfWorkers) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    MaterialParams plant = nominal;
    plant.convection.scale = 0.9;
    const HeatFitInput in = simulatedRecording(plant, SystemKind::Spring, Waveform::pwl({{0, 0}, {6, 7}, {10, 0}}, 12));
    HeatFitOptions one, two;
    one.workers = 1;
    two.workers = 2;
    one.maxIterations = two.maxIterations = 30;
    const HeatFitResult a = fitHeatTransfer(in, nominal, one);
    const HeatFitResult b = fitHeatTransfer(in, nominal, two);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.fitted.h0, b.fitted.h0);
    EXPECT_EQ(a.fitted.h1, b.fitted.h1);
    EXPECT_EQ(a.objectiveHistory, b.objectiveHistory);
    EXPECT_GE(b.evaluations, a.evaluations) << "speculation may only add evaluations";
}

TEST(CalibrationHeatFit, CancelFlagStopsTheFitWithCalibrationCancelled) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    MaterialParams plant = nominal;
    plant.convection.scale = 0.9;
    const HeatFitInput in = simulatedRecording(plant, SystemKind::Spring, loadWaveform("thesis-full"));
    std::atomic<bool> cancel{false};
    CalibrationControl control;
    control.cancel = &cancel;
    control.onProgress = [&](const CalibrationProgress& p) {
        if (p.step >= 2) cancel = true;
    };
    EXPECT_THROW(fitHeatTransfer(in, nominal, {}, control), CalibrationCancelled);
}

TEST(CalibrationHeatFit, BeamStartsFromTable41InitialValuesAndReducesTheError) {
    const MaterialParams set = loadParams("thesis-table-3.1");  // beam convection = Table 4.1 optimum
    const HeatFitInput in =
        simulatedRecording(set, SystemKind::Beam, Waveform::pwl({{0, 0}, {6, 5}, {8, 5}, {14, 0}, {18, 0}}, 18));
    HeatFitOptions o;
    o.system = SystemKind::Beam;
    o.maxIterations = 40;  // per stage: enough for 3x, keeps the test short
    o.coarseSubsteps_s = {5e-3};
    const HeatFitResult r = fitHeatTransfer(in, set, o);
    ASSERT_EQ(r.coefficients.size(), 6u);
    EXPECT_EQ(r.start.heating.a0, 1.8e-4);
    EXPECT_EQ(r.start.cooling.a0, 2e-4);
    EXPECT_GE(r.max_err_before_mm, 15.0 * r.max_err_after_mm)  // measured 34.5x
        << "before " << r.max_err_before_mm << " mm, after " << r.max_err_after_mm << " mm";
    std::cout << "[ measured ] beam 18 s, 6 coefficients, 2 stages of 40 iterations: " << r.iterations << " iterations, " << r.evaluations
              << " evaluations, " << r.seconds << " s; max err " << r.max_err_before_mm << " -> "
              << r.max_err_after_mm << " mm\n";
}

TEST(CalibrationHeatFit, ApplyWritesTheFittedSpringConvectionAndRecordsTheFit) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    HeatFitResult r;
    r.system = SystemKind::Spring;
    r.start = nominal.convection;
    r.fitted = nominal.convection;
    r.fitted.h0 = 2.0e-4;
    r.fitted.h1 = 7.0e-9;
    const MaterialParams out = applyHeatFit(nominal, r, "rec.csv");
    EXPECT_EQ(out.convection.h0, 2.0e-4);
    EXPECT_EQ(out.convection.h1, 7.0e-9);
    ASSERT_TRUE(out.beam.convection.has_value());
    EXPECT_EQ(out.beam.convection->heating.a0, nominal.beam.convection->heating.a0) << "the beam's h is untouched";
    const json::Value* cal = out.extra.find("calibration");
    ASSERT_TRUE(cal && cal->isArray());
    const json::Value& e = cal->asArray().back();
    EXPECT_EQ(e.find("what")->asString(), "heat");
    EXPECT_EQ(e.find("from")->asString(), "rec.csv");
    EXPECT_EQ(e.find("result")->find("h0_W_per_mm2K")->asNumber(), 2.0e-4);
    // The written set reads back with the fit and its record.
    const MaterialParams back = MaterialParams::fromJson(json::parse(json::dump(out.toJson())));
    EXPECT_EQ(back.convection.h0, 2.0e-4);
    EXPECT_TRUE(back.extra.find("calibration") != nullptr);
}

TEST(CalibrationHeatFit, RecordingWithoutMeasuredDisplacementIsRejectedNamingTheFileAndColumn) {
    const Recording rec = readRecordingFromString("t_s,V_sma_V,R_meas_ohm\n0,0,18\n0.01,0.1,18\n", "run.csv");
    try {
        heatFitInputFromRecording(rec);
        FAIL() << "no error";
    } catch (const RecordingError& e) {
        EXPECT_NE(std::string(e.what()).find("run.csv"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("delta_meas_mm"), std::string::npos) << e.what();
    }
}

TEST(CalibrationHeatFit, ConstantOrTooShortDisplacementIsRejected) {
    const MaterialParams nominal = loadParams("thesis-table-3.1");
    HeatFitInput in;
    in.source = "flat.csv";
    for (int k = 0; k < 50; ++k) {
        in.t_s.push_back(0.01 * k);
        in.V_sma_V.push_back(1.0);
        in.delta_meas_mm.push_back(0.0);
    }
    try {
        fitHeatTransfer(in, nominal);
        FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("flat.csv"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("constant"), std::string::npos) << e.what();
    }
    in.t_s.resize(5);
    in.V_sma_V.resize(5);
    in.delta_meas_mm.resize(5);
    EXPECT_THROW(fitHeatTransfer(in, nominal), std::invalid_argument);
}

} // namespace
} // namespace sma::cal
