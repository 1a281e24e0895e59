// The wire calibration (calibrate wire) against simulated recordings of wires that differ from
// their set in what the estimators do not learn: the resistivities, the pre-stress, the model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "calibration/wire_fit.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

namespace sma::cal {
namespace {

// A simulated lab recording with the laser (simulate's noise: 0.05 ohm, 3 um). substep: the
// plant's, the same the fit uses, so the test costs seconds.
WireFitInput recording(const MaterialParams& plant, const Waveform& wave, std::uint64_t seed, double substep) {
    WireFitInput in;
    in.source = "simulated";
    SimulatedExperimentOptions opt;
    opt.seed = seed;
    opt.substep_s = substep;
    runSimulatedExperiment(SmaModel(plant, SystemKind::Spring), wave, opt, [&](const ExperimentRow& r) {
        in.t_s.push_back(r.t_s);
        in.V_sma_V.push_back(r.V_sma_V);
        in.R_meas_ohm.push_back(r.R_meas_ohm);
        in.delta_meas_mm.push_back(r.delta_meas_mm);
    });
    return in;
}

const WireParameter& param(const WireFitResult& r, const std::string& key) {
    for (const auto& w : r.chosen.params)
        if (w.key == key) return w;
    throw std::invalid_argument(key);
}

// Only the parameters under test are free, so a fit is a few dozen plant runs.
WireFitOptions fastOptions(std::vector<std::string> freeKeys) {
    WireFitOptions o;
    o.substep_s = 2e-3;
    for (const auto& k : wireParamKeys())
        if (std::find(freeKeys.begin(), freeKeys.end(), k) == freeKeys.end()) o.fixed.push_back(k);
    return o;
}

TEST(CalibrationWireFit, RecoversAResistivityOnePercentOffAndAPreStressEightMPaOffWithIntervalsThatHoldThem) {
    const MaterialParams set = loadParams("thesis-table-3.1");
    MaterialParams plant = set;
    plant.material.rhoA *= 1.01;
    plant.initial.sigma0 += 8.0;
    WireFitOptions o = fastOptions({"rhoA_ohm_mm", "rhoM_ohm_mm", "R_series_ohm", "sigma0_MPa"});
    o.chooseModel = false;
    const WireFitResult r = fitWire({recording(plant, loadWaveform("thesis-full"), 5, o.substep_s)}, set, o);
    const WireParameter& rhoA = param(r, "rhoA_ohm_mm");
    const WireParameter& sigma0 = param(r, "sigma0_MPa");
    // Measured: rhoA within 0.02 % of the truth, sigma0 within 0.05 MPa.
    EXPECT_NEAR(rhoA.fitted / plant.material.rhoA, 1.0, 1e-4);  // measured error 4e-5
    EXPECT_NEAR(sigma0.fitted, 88.0, 2.5e-4);  // measured error 9e-5 MPa
    EXPECT_TRUE(rhoA.identified);
    EXPECT_TRUE(sigma0.identified);
    EXPECT_LT(rhoA.lo95, plant.material.rhoA);
    EXPECT_GT(rhoA.hi95, plant.material.rhoA);
    EXPECT_LT(sigma0.lo95, 88.0);
    EXPECT_GT(sigma0.hi95, 88.0);
    EXPECT_LT(r.chosen.rmseDelta_after_mm, r.chosen.rmseDelta_before_mm / 10);  // measured 19x
    // The noise comes out as simulated (0.05 ohm; the laser 3 um).
    EXPECT_NEAR(r.chosen.sR_ohm, 0.05, 0.0015);  // measured 0.0493
    EXPECT_NEAR(r.chosen.sDelta_mm, 0.003, 2e-5);  // measured 0.002994
    EXPECT_TRUE(param(r, "h_scale").fixed);
}

TEST(CalibrationWireFit, ChoosesTheModifiedResistanceModelWhenTheWireHasIt) {
    const MaterialParams set = loadParams("thesis-table-3.1");  // mixture (3.43)
    MaterialParams plant = set;
    plant.resistivity = ResistivityModel::Modified;
    const WireFitOptions o = fastOptions({"rhoA_ohm_mm", "rhoM_ohm_mm"});
    const WireFitResult r = fitWire({recording(plant, loadWaveform("thesis-full"), 9, o.substep_s)}, set, o);
    ASSERT_EQ(r.candidates.size(), 2u);
    EXPECT_EQ(r.chosen.model, ResistivityModel::Modified);
    EXPECT_TRUE(r.modelDecided);
    EXPECT_GT(r.logEvidenceMargin, 4000.0);  // measured 8970
}

TEST(CalibrationWireFit, SaysWhatARecordWithoutATransformationCannotTell) {
    // A hold well below As: the wire never transforms, so nothing shows the transformation
    // temperatures, while the martensite resistivity is plain to see.
    const MaterialParams set = loadParams("thesis-table-3.1");
    const Waveform cold = Waveform::constant(1.5, 8.0);
    const WireFitOptions o = fastOptions({"rhoM_ohm_mm", "T_shift_C"});
    const WireFitResult r = fitWire({recording(set, cold, 3, o.substep_s)}, set, o);
    EXPECT_FALSE(param(r, "T_shift_C").identified);
    EXPECT_TRUE(param(r, "rhoM_ohm_mm").identified);
    EXPECT_NE(std::find(r.notIdentified.begin(), r.notIdentified.end(), "T_shift_C"), r.notIdentified.end());
    // Unidentified: it keeps (about) the prior's spread.
    EXPECT_GT(param(r, "T_shift_C").posteriorSd, 0.5 * param(r, "T_shift_C").priorSd);
}

TEST(CalibrationWireFit, TheWrittenSetCarriesTheFitAndWhatIsStillUnknown) {
    const MaterialParams set = loadParams("thesis-table-3.1");
    MaterialParams plant = set;
    plant.material.rhoM *= 0.99;
    WireFitOptions o = fastOptions({"rhoA_ohm_mm", "rhoM_ohm_mm", "h_scale"});
    o.chooseModel = false;
    const WireFitResult r = fitWire({recording(plant, loadWaveform("thesis-full"), 4, o.substep_s)}, set, o);
    const MaterialParams out = applyWireFit(set, r, {"a.csv"});
    EXPECT_NEAR(out.material.rhoM / plant.material.rhoM, 1.0, 1e-4);  // measured error 4e-5
    EXPECT_TRUE(out.validate().empty());
    // The written spread never promises more than a later session can hold (the floors).
    EXPECT_GE(out.uncertainty.h_rel_sd, o.floorH_rel);
    EXPECT_GE(out.uncertainty.transformation_T_sd_C, o.floorT_C);
    const json::Value* cal = out.extra.find("calibration");
    ASSERT_NE(cal, nullptr);
    ASSERT_TRUE(cal->isArray());
    EXPECT_EQ(cal->asArray().back().find("what")->asString(), "wire");
}

TEST(CalibrationWireFit, RejectsARecordingWithoutTheLaserNamingTheFile) {
    Recording rec;
    rec.source = "cycle.csv";
    rec.columns = {"t_s", "V_sma_V", "R_meas_ohm"};
    rec.data = {{0, 1}, {0, 1}, {20, 20}};
    try {
        (void)wireFitInputFromRecording(rec);
        FAIL() << "no error";
    } catch (const std::exception& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("cycle.csv"), std::string::npos) << m;
        EXPECT_NE(m.find("delta_meas_mm"), std::string::npos) << m;
    }
}

} // namespace
} // namespace sma::cal
