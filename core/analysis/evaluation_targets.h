#pragma once
// The evaluation matrix of `smasense-cli evaluate`: the named plant cases (how the simulated
// wire differs from the filter's set) and the accuracy and band targets the recommended
// estimator is held to on the rig's signal chain. Pure functions, so each rule is tested alone.
#include <cstdint>
#include <string>
#include <vector>

#include "model/parameter_uncertainty.h"
#include "model/sma_model.h"

namespace sma::analysis {

struct PlantCase {
    std::string name;         // as given to --plants
    std::string description;  // for --help and the docs
    ModelAdjust adjust;       // the simulated wire = deviated(set, system, adjust)
    bool fromPrior = false;   // "prior": adjust is drawn per seed (priorDraw), not fixed
};

// A wire drawn from the set's own stated uncertainty (the selfsense priors): ln h-scale,
// ln Cv-scale, the temperature shift and ln Ks-scale, each Gaussian with the stated sd, the
// series resistance half-normal (leads only add), from a generator seeded by `seed` alone (the same wire on every machine).
// Over such draws a Bayesian band is calibrated by construction (68 % / 95 %), whereas on a
// fixed wire near the prior's centre it is wider than the error: the "prior" plant case is
// the test of the band itself.
ModelAdjust priorDraw(const ParameterUncertainty& u, std::uint64_t seed);

// matched, h0.9, h1.3, cv0.9, T+5, rs0.2, ks1.05, combined (h x0.9, Cv x0.9, +5 °C), prior
// (a wire drawn from the set's uncertainty per seed).
const std::vector<PlantCase>& plantCases();
// Throws std::invalid_argument naming the case and listing the known ones.
const PlantCase& plantCase(const std::string& name);

// One run's figures, all against the truth.
struct RunFigures {
    double rmse_mm = 0, max_mm = 0;
    double cover2 = 0;  // share of samples whose truth lies inside ±2σ
};

struct Verdict {
    bool applies = false;  // false: no accuracy target for this case (it is still scored)
    bool pass = true;      // accuracy and band targets met (the band applies to every run)
    std::string why;       // the first target missed, with its numbers; empty on a pass
};

// The targets for the recommended estimator on one run, given the open loop's figures on the
// same record (docs/selfsense-estimator.md, "Targets on the rig's signal chain"):
//   spring: matched RMSE <= 0.015 mm and max <= 0.10 mm; h0.9, h1.3, cv0.9, T+5, rs0.2: RMSE
//   <= 0.025, max <= 0.20 and <= 1/5 of the open loop's RMSE wherever that exceeds 0.05 mm;
//   combined: max <= 0.25; ks1.05: RMSE no worse than the open loop's.
//   beam: matched RMSE <= 0.15 and at most 0.02 above the open loop's; h0.9, h1.3, T+5 at least
//   3x better than the open loop.
//   every run: truth within ±2σ on at least 80 % of the samples.
Verdict runVerdict(SystemKind system, const std::string& plant, const RunFigures& filter, const RunFigures& openLoop);

// The pooled band: truth within ±1σ on 60-80 % and within ±2σ on 90-98 % of all samples (a
// calibrated Gaussian gives 68 % and 95 %). Empty when met, else what is off.
std::string pooledBandVerdict(double cover1, double cover2);

} // namespace sma::analysis
