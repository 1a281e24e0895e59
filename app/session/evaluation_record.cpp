#include "app/session/evaluation_record.h"

#include <algorithm>
#include <cmath>

#include "devices/rig/safety_limiter.h"
#include "devices/simulated/simulated_rig_run.h"
#include "model/wire_deviation.h"
#include "sim/simulated_experiment.h"

namespace sma::app {

est::EstimationInput EvaluationRecord::input() const {
    est::EstimationInput in;
    in.t = t;
    in.V = V;
    in.R = R;
    in.deltaMeas = &deltaMeas;
    in.deltaTrue = &deltaTrue;
    if (!Rvar.empty()) in.Rvar = &Rvar;
    return in;
}

namespace {

EvaluationRecord constantChain(const EvaluationSetup& s, const analysis::PlantCase& plant, const Waveform& wave,
                               std::uint64_t seed) {
    const MaterialParams truth = deviated(s.filterSet, s.system, plant.adjust);
    SimulatedExperimentOptions opt;
    opt.noiseR_ohm = s.constantNoise_ohm;
    opt.seed = seed;
    EvaluationRecord r;
    runSimulatedExperiment(SmaModel(truth, s.system), wave, opt, [&](const ExperimentRow& row) {
        r.t.push_back(row.t_s);
        r.V.push_back(row.V_sma_V);
        r.R.push_back(row.R_meas_ohm);
        r.deltaMeas.push_back(row.delta_meas_mm);
        r.deltaTrue.push_back(row.delta_true_mm);
        r.Ttrue.push_back(row.T_true_C);
    });
    return r;
}

EvaluationRecord rigChain(const EvaluationSetup& s, const analysis::PlantCase& plant, const Waveform& wave,
                          std::uint64_t seed) {
    dev::RigConfig cfg = s.rig;
    cfg.daqKind = dev::RigConfig::DaqKind::Simulated;
    // A hardware rig file's DAQ is simulated here: the conditioning then knows the channel noise
    // (as it does for a simulated rig file), so every sample carries its var(R).
    if (!std::isfinite(cfg.conditioning.channelNoise_V))
        cfg.conditioning.channelNoise_V = std::max(cfg.simulation.noiseVT_V, cfg.simulation.noiseVsma_V);
    cfg.simulation.paramsSet = s.filterSet;
    cfg.simulation.system = toString(s.system);
    cfg.simulation.deviation = plant.adjust;
    cfg.simulation.seed = seed;
    // The interlock and the first delivered voltage know the wire as the session does: its set.
    cfg.limits.thermal.wire = dev::wireThermalModel(s.filterSet, s.system);
    const SmaModel model(s.filterSet, s.system);
    const dev::SimulatedRigRun run = dev::runSimulatedRig(cfg, wave, model.measuredResistance(model.initialState()));
    EvaluationRecord r;
    const std::size_t n = run.samples.size();
    for (auto* v : {&r.t, &r.V, &r.R, &r.Rvar, &r.deltaMeas, &r.deltaTrue, &r.Ttrue}) v->reserve(n);
    for (const dev::RigSample& x : run.samples) {
        r.t.push_back(x.t_s);
        r.V.push_back(x.V_sma_V);
        r.R.push_back(x.R_meas_ohm);
        r.Rvar.push_back(x.R_var_ohm2);
        r.deltaMeas.push_back(x.delta_meas_mm);
        r.deltaTrue.push_back(x.truth.delta_mm);
        r.Ttrue.push_back(x.truth.T_C);
    }
    r.limits = run.limits;
    return r;
}

} // namespace

EvaluationRecord makeEvaluationRecord(const EvaluationSetup& setup, const analysis::PlantCase& plant,
                                      const Waveform& wave, std::uint64_t seed) {
    analysis::PlantCase wire = plant;
    if (plant.fromPrior) wire.adjust = analysis::priorDraw(setup.filterSet.uncertainty, seed);
    EvaluationRecord r = setup.chain == EvaluationChain::Constant ? constantChain(setup, wire, wave, seed)
                                                                  : rigChain(setup, wire, wave, seed);
    r.wire = wire.adjust;
    return r;
}

} // namespace sma::app
