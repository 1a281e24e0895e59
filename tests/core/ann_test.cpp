// The networks of thesis 6.3: the LM training reaches the laser on its own record, is the same
// for the same seed, the JSON round trip keeps the predictions, and "ann:net.json" applies it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "calibration/ann_training.h"
#include "estimators/ann_estimator.h"
#include "estimators/estimator.h"
#include "estimators/offline_run.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

using namespace sma;

namespace {

struct Rec {
    est::EstimationInput in;
    std::vector<double> laser, truth;
};

// A simulated recording of a wire with h and Cv x 0.9 (the filters keep the set's values).
Rec simulate(const std::string& wave, int seed) {
    MaterialParams plant = loadParams("thesis-table-3.1");
    plant.convection.scale = 0.9;
    plant.material.Cva *= 0.9;
    plant.material.Cvm *= 0.9;
    Rec r;
    SimulatedExperimentOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    o.dt_s = 0.02;
    runSimulatedExperiment(SmaModel(plant, SystemKind::Spring), loadWaveform(wave), o, [&](const ExperimentRow& x) {
        r.in.t.push_back(x.t_s);
        r.in.V.push_back(x.V_sma_V);
        r.in.R.push_back(x.R_meas_ohm);
        r.laser.push_back(x.delta_meas_mm);
        r.truth.push_back(x.delta_true_mm);
    });
    return r;
}

cal::AnnTrainingOptions options(est::AnnKind kind) {
    cal::AnnTrainingOptions o;
    o.kind = kind;
    o.params = loadParams("thesis-table-3.1");
    o.maxEpochs = 200;
    return o;
}

std::vector<cal::AnnTrainingInput> inputsOf(const Rec& r) {
    cal::AnnTrainingInput a;
    a.source = "sine.csv";
    a.input = r.in;
    a.laser = r.laser;
    return {a};
}

} // namespace

TEST(CausalDerivative, FollowsARampAfterItsLag) {
    est::CausalDerivative d(0.2);
    double rate = 0;
    for (int k = 0; k <= 300; ++k) rate = d.update(0.01 * k, 3.0 * 0.01 * k);
    EXPECT_NEAR(rate, 3.0, 1e-3);
}

TEST(AnnNetwork, JsonRoundTripKeepsThePrediction) {
    est::AnnNetwork n;
    n.inMin << 20, -5, 0;
    n.inMax << 90, 5, 4;
    n.outMin = -0.1;
    n.outMax = 4.2;
    Eigen::Matrix<double, est::AnnNetwork::kWeights, 1> w;
    for (int i = 0; i < w.size(); ++i) w(i) = std::sin(1.3 * i);
    n.setWeights(w);
    n.trainedOn = {"a.csv", "b.csv"};
    const est::AnnNetwork m = est::AnnNetwork::fromJson(n.toJson(), "mem");
    est::AnnNetwork::Input x;
    x << 55, 1.5, 2.0;
    EXPECT_DOUBLE_EQ(m.predict(x), n.predict(x));
    EXPECT_EQ(m.baseFilter, "ekf-explicit");
    EXPECT_EQ(m.trainedOn.size(), 2u);
}

TEST(AnnNetwork, ABadFileNamesTheField) {
    json::Value j = est::AnnNetwork{}.toJson();
    j.set("W1", json::Array{json::Value(1.0)});
    try {
        est::AnnNetwork::fromJson(j, "net.json");
        FAIL() << "accepted a W1 of one number";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("net.json: W1"), std::string::npos) << e.what();
    }
}

TEST(AnnTraining, NeedsTheLaser) {
    Rec r = simulate("sine-0.1Hz", 1);
    cal::AnnTrainingInput a;
    a.source = "nolaser.csv";
    a.input = r.in;
    std::vector<cal::AnnTrainingInput> in{a};
    EXPECT_THROW(cal::trainAnn(in, options(est::AnnKind::Direct)), std::invalid_argument);
}

// ANN-I on ekf-explicit: the validation error falls far below the base filter's own error on
// the trained record, and the same seed gives the same network.
TEST(AnnTraining, AnnIBeatsItsBaseFilterOnItsRecordAndIsDeterministic) {
    Rec r = simulate("sine-0.1Hz", 3);
    auto in = inputsOf(r);
    const cal::AnnTrainingOptions o = options(est::AnnKind::Ekf);
    const cal::AnnTrainingResult a = cal::trainAnn(in, o);
    const cal::AnnTrainingResult b = cal::trainAnn(in, o);
    EXPECT_EQ(a.net.weights(), b.net.weights());
    auto base = est::makeEstimator("ekf-explicit", o.params, SystemKind::Spring, o.settings);
    r.in.deltaMeas = &r.laser;
    const est::RunMetrics mb = est::runEstimator(*base, r.in);
    EXPECT_LT(a.validationRmse_mm, 0.5 * mb.rmse_mm) << "base " << mb.rmse_mm;
    EXPECT_GE(a.history.size(), 3u);
    EXPECT_LE(a.bestEpoch, int(a.history.size()) - 1);
}

// The file through the factory: "ann:<file>" on a new seed of the same record scores like the
// training's held-out samples, for ANN-II too.
TEST(AnnEstimator, AppliesASavedNetThroughTheFactory) {
    Rec r = simulate("sine-0.1Hz", 4);
    auto in = inputsOf(r);
    const cal::AnnTrainingResult t = cal::trainAnn(in, options(est::AnnKind::Direct));
    const std::string path = (std::filesystem::temp_directory_path() / "sma_ann_test_net.json").string();
    t.net.save(path);
    Rec fresh = simulate("sine-0.1Hz", 5);
    fresh.in.deltaMeas = &fresh.laser;
    auto e = est::makeEstimator("ann:" + path, loadParams("thesis-table-3.1"), SystemKind::Spring);
    EXPECT_EQ(e->name(), "ann:" + path);
    const est::RunMetrics m = est::runEstimator(*e, fresh.in);
    std::remove(path.c_str());
    EXPECT_FALSE(m.diverged);
    EXPECT_LT(m.rmse_mm, 3.0 * t.validationRmse_mm + 0.01);
    EXPECT_THROW(est::makeEstimator("ann:", loadParams("thesis-table-3.1"), SystemKind::Spring), std::invalid_argument);
}
