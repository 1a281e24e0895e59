#pragma once
// One record of the evaluation matrix (`smasense-cli evaluate`): a simulated wire (a plant case
// of the filter's set) driven by a waveform, measured either the way `simulate` measures
// (constant resistance noise) or through the product's simulated rig (SimulatedDaq: dividers,
// 10-bit ADC and channel noise; RigProcessor: conditioning (4.2), limits, the interlock and the
// waveform delivered across the wire), with the plant's truth alongside.
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/evaluation_targets.h"
#include "devices/rig/rig_config.h"
#include "estimators/offline_run.h"
#include "model/material_params.h"
#include "waveform/waveform.h"

namespace sma::app {

enum class EvaluationChain { Constant, Rig };

struct EvaluationRecord {
    std::vector<double> t, V, R, Rvar, deltaMeas, deltaTrue, Ttrue;
    std::vector<std::string> limits;  // what the rig's limits did (rig chain)
    ModelAdjust wire;                 // how the simulated wire differs from the filters' set
    // The channels as an estimator input (points into this record: keep it alive).
    est::EstimationInput input() const;
};

struct EvaluationSetup {
    EvaluationChain chain = EvaluationChain::Rig;
    dev::RigConfig rig;          // the rig chain's signal chain and limits (a simulated rig)
    MaterialParams filterSet;    // the set the filters use; the plant is a case of it
    SystemKind system = SystemKind::Spring;
    double constantNoise_ohm = 0.05;  // constant chain: sd of R (as `simulate --noise-ohm`)
};

// Throws std::runtime_error / std::invalid_argument naming what is wrong.
EvaluationRecord makeEvaluationRecord(const EvaluationSetup& setup, const analysis::PlantCase& plant,
                                      const Waveform& wave, std::uint64_t seed);

} // namespace sma::app
