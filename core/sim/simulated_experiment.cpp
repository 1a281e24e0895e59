#include "sim/simulated_experiment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <locale>
#include <sstream>
#include <stdexcept>

#include "sim/gaussian_noise.h"

namespace sma {

const std::vector<std::string>& experimentColumns() {
    static const std::vector<std::string> c{"t_s",        "V_cmd_V",       "V_T_V",          "V_sma_V",
                                            "R_meas_ohm", "delta_meas_mm", "T_true_C",       "sigma_true_MPa",
                                            "xi_true",    "xiS_true",      "R_true_ohm",     "delta_true_mm",
                                            "zone_true"};
    return c;
}

SimulationSummary runSimulatedExperiment(const SmaModel& model, const Waveform& wave,
                                         const SimulatedExperimentOptions& opt,
                                         const std::function<void(const ExperimentRow&)>& onRow) {
    const auto t0 = std::chrono::steady_clock::now();
    PlantSimulator sim(model, opt.substep_s);
    GaussianNoise noise(opt.seed);
    SimulationSummary s;
    s.sigma_min_MPa = 1e300;
    s.sigma_max_MPa = -1e300;
    s.T_max_C = -1e300;
    s.delta_min_mm = 1e300;
    s.delta_max_mm = -1e300;
    s.R_min_ohm = 1e300;
    s.R_max_ohm = -1e300;
    double C0 = 0;
    const long long n = static_cast<long long>(std::floor(wave.duration_s() / opt.dt_s + 1e-9));
    // A waveform across wire + R0 reaches the wire through the divider (4.2), with the wire's R
    // of the previous sample (a zero-order hold of the divider ratio over one sample).
    const bool acrossWire = wave.across() == Waveform::Across::Wire;
    double Rprev = 0.0;
    auto wireVolts = [&](double vCmd) { return acrossWire || !(Rprev > 0) ? vCmd : vCmd * Rprev / (Rprev + opt.R0_ohm); };
    sim.advance(0.0, 0.0);
    Rprev = sim.sample().R_ohm;
    double vPrev = wireVolts(wave.voltage(0.0));
    for (long long k = 0; k <= n; ++k) {
        const double t = k * opt.dt_s;
        const double vCmd = wave.voltage(t);
        const double v = wireVolts(vCmd);
        if (k > 0) sim.advance(t - sim.time(), vPrev, v);
        else sim.advance(0.0, v);
        vPrev = v;
        const PlantSample p = sim.sample();
        // A summary over NaN rows would look plausible: stop at the first one, saying where.
        if (!(std::isfinite(p.T) && std::isfinite(p.sigma) && std::isfinite(p.xi) && std::isfinite(p.xiS) &&
              std::isfinite(p.R_ohm) && std::isfinite(p.delta_mm))) {
            std::ostringstream os;
            os.imbue(std::locale::classic());
            os << "the simulation became non-finite at t = " << t << " s (T = " << p.T << " °C, sigma = " << p.sigma
               << " MPa, xi = " << p.xi << ", xiS = " << p.xiS << ", R = " << p.R_ohm << " ohm, delta = " << p.delta_mm
               << " mm): the parameter set or the waveform is outside what the model can integrate";
            throw std::runtime_error(os.str());
        }
        Rprev = p.R_ohm;
        if (k == 0) C0 = p.C_MPa;
        ExperimentRow r{};
        r.t_s = t;
        r.V_cmd_V = vCmd;  // as the waveform states it (across the wire unless it says wire+R0)
        r.V_sma_V = v + noise(opt.noiseV_V);
        // The divider: the supply drives wire + R0; V_T is across both (4.2).
        r.V_T_V = v * (p.R_ohm + opt.R0_ohm) / p.R_ohm + noise(opt.noiseV_V);
        r.R_meas_ohm = p.R_ohm + noise(opt.noiseR_ohm);
        r.delta_meas_mm = p.delta_mm + noise(opt.noiseLaser_mm);
        r.T_true_C = p.T;
        r.sigma_true_MPa = p.sigma;
        r.xi_true = p.xi;
        r.xiS_true = p.xiS;
        r.R_true_ohm = p.R_ohm;
        r.delta_true_mm = p.delta_mm;
        r.zone_true = static_cast<int>(p.status);
        if (onRow) onRow(r);
        s.sigma_max_MPa = std::max(s.sigma_max_MPa, p.sigma);
        s.sigma_min_MPa = std::min(s.sigma_min_MPa, p.sigma);
        s.T_max_C = std::max(s.T_max_C, p.T);
        s.delta_min_mm = std::min(s.delta_min_mm, p.delta_mm);
        s.delta_max_mm = std::max(s.delta_max_mm, p.delta_mm);
        s.R_min_ohm = std::min(s.R_min_ohm, p.R_ohm);
        s.R_max_ohm = std::max(s.R_max_ohm, p.R_ohm);
        s.C_drift_MPa = std::max(s.C_drift_MPa, std::abs(p.C_MPa - C0));
        s.sigma_final_MPa = p.sigma;
        s.T_final_C = p.T;
        s.samples = k + 1;
        s.duration_s = t;
    }
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return s;
}

} // namespace sma
