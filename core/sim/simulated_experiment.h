#pragma once
// A simulated lab run: the plant driven by a waveform, sampled like the thesis rig
// (voltage divider with R0 in series, 4.2; laser zeroed at the start, 4.1) with noise
// on the measured channels. Produces the rows of a recording (core/io) and a summary.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/plant_simulator.h"
#include "waveform/waveform.h"

namespace sma {

struct SimulatedExperimentOptions {
    double dt_s = 0.01;            // sampling interval (100 Hz, thesis 3.6.1.3)
    double substep_s = 1e-3;       // plant integration sub-step
    double noiseR_ohm = 0.05;      // sd of the measured resistance
    double noiseLaser_mm = 0.003;  // sd of the laser (≈ 10 µm resolution quantisation)
    double noiseV_V = 0.0;         // sd on the measured voltages
    double R0_ohm = 5.0;           // divider reference resistor (4.2)
    std::uint64_t seed = 1;
};

// One recorded sample: measured channels and the truth behind them.
struct ExperimentRow {
    double t_s, V_cmd_V, V_T_V, V_sma_V, R_meas_ohm, delta_meas_mm;
    double T_true_C, sigma_true_MPa, xi_true, xiS_true, R_true_ohm, delta_true_mm;
    int zone_true;  // 0 passive, 1 reverse, 2 forward
};

// Column names, in ExperimentRow order (the recording format's contract).
const std::vector<std::string>& experimentColumns();
inline void rowValues(const ExperimentRow& r, double* out) {
    const double v[] = {r.t_s, r.V_cmd_V, r.V_T_V, r.V_sma_V, r.R_meas_ohm, r.delta_meas_mm, r.T_true_C,
                        r.sigma_true_MPa, r.xi_true, r.xiS_true, r.R_true_ohm, r.delta_true_mm,
                        static_cast<double>(r.zone_true)};
    for (int i = 0; i < 13; ++i) out[i] = v[i];
}

struct SimulationSummary {
    double duration_s = 0;
    long long samples = 0;
    double sigma_max_MPa = 0, sigma_min_MPa = 0, sigma_final_MPa = 0;
    double T_max_C = 0, T_final_C = 0;
    double delta_min_mm = 0, delta_max_mm = 0;
    double R_min_ohm = 0, R_max_ohm = 0;
    double C_drift_MPa = 0;        // max |C - C(0)|: integration quality
    double seconds = 0;            // wall time of the integration
};

// Runs the whole waveform; onRow (may be empty) receives every sample in time order.
SimulationSummary runSimulatedExperiment(const SmaModel& model, const Waveform& wave,
                                         const SimulatedExperimentOptions& opt,
                                         const std::function<void(const ExperimentRow&)>& onRow);

} // namespace sma
