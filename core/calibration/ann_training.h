#pragma once
// Training of the thesis 6.3 networks (estimators/ann_network.h): Levenberg-Marquardt on the
// squared displacement error (the MATLAB toolbox's trainlm, which the thesis used), with the
// toolbox's defaults - samples divided at random 70/15/15 into training, validation and test,
// inputs and output mapped to [-1, 1], Nguyen-Widrow initial weights, mu from 1e-3 (x10 on a
// failed step, x0.1 on a good one), stop after 6 epochs in a row without a better validation
// error, the weights of the best validation epoch kept. Deterministic for a given seed.
#include <string>
#include <vector>

#include "calibration/calibration_control.h"
#include "estimators/ann_network.h"
#include "estimators/estimator.h"
#include "estimators/offline_run.h"
#include "model/material_params.h"

namespace sma::cal {

// One training recording, owning its channels (no pointers into a Recording).
struct AnnTrainingInput {
    std::string source;          // the recording's path (named in the net's "trained_on")
    est::EstimationInput input;  // t, V, R (its optional pointers are not used)
    std::vector<double> laser;   // delta_meas_mm, one per sample
    std::vector<double> Rvar;    // R_var_ohm2 when the recording has it, else empty
};
// The recording's channels; std::invalid_argument naming the file when it has no delta_meas_mm.
AnnTrainingInput annTrainingInput(const Recording& rec);

struct AnnTrainingOptions {
    est::AnnKind kind = est::AnnKind::Ekf;
    std::string baseFilter = "ekf-explicit";  // ANN-I's base filter (est::estimatorNames())
    MaterialParams params;                    // the base filter's set and system
    SystemKind system = SystemKind::Spring;
    est::EstimatorSettings settings;
    long long seed = 1;
    double derivativeTau_s = 0.2;
    double validationShare = 0.15, testShare = 0.15;
    int maxEpochs = 1000;
    int maxFail = 6;                  // validation checks (trainlm's max_fail)
    std::size_t maxSamples = 20000;   // more are thinned evenly (the Jacobian is samples x 51)
};

struct AnnEpoch {
    int epoch = 0;
    double trainRmse_mm = 0, validationRmse_mm = 0;
    double mu = 0;
};

struct AnnTrainingResult {
    est::AnnNetwork net;
    std::vector<AnnEpoch> history;     // epoch 0 is the initial weights
    int bestEpoch = 0;
    std::string stopReason;            // "validation", "max epochs", "mu", "gradient"
    std::size_t samplesTrain = 0, samplesValidation = 0, samplesTest = 0;
    double trainRmse_mm = 0, validationRmse_mm = 0, testRmse_mm = 0;  // at the kept weights
    double seconds = 0;
};

// The network's inputs and targets over the recordings: ANN-I runs the base filter over each
// (est::makeEstimator, so time gaps restart it as everywhere). Samples without a finite laser
// value or input are left out. Throws std::invalid_argument naming the recording without
// delta_meas_mm, or when too few samples remain.
struct AnnDataset {
    std::vector<est::AnnNetwork::Input> x;
    std::vector<double> y;
};
AnnDataset annDataset(const std::vector<AnnTrainingInput>& inputs, const AnnTrainingOptions& o);

AnnTrainingResult trainAnn(const std::vector<AnnTrainingInput>& inputs, const AnnTrainingOptions& o,
                           const CalibrationControl& control = {});

json::Value toJson(const AnnTrainingResult& r);

} // namespace sma::cal
