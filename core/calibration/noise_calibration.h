#pragma once
// Measurement noise of the resistance channel (thesis 4.3.3a): a known resistor replaces the wire
// in the voltage divider and the computed resistance is recorded at a constant voltage. Its mean
// minus the nominal value is the bias (a systematic error: correct it as an offset, it is not
// noise), its sample variance is the measurement variance the filters use (EstimatorSettings::r).
// The thesis used Mn = 8 (4.3.3, printed without a unit); this reports what the data say, in ohm^2.
//
// The resistance is read from the R_meas_ohm column, or computed from the divider voltages with
// Eq. 4.2, R = V_sma / (V_T - V_sma) R0 (R0 = 5 ohm in the thesis rig).
#include <cstddef>
#include <string>
#include <vector>

#include "io/recording_data.h"
#include "json/json_value.h"

namespace sma::cal {

enum class NoiseChannel {
    Auto,              // R_meas_ohm if the file has it, else the voltages
    ResistanceColumn,  // R_meas_ohm
    Voltages,          // V_T_V and V_sma_V with Eq. 4.2
};

struct NoiseData {
    std::vector<double> R_ohm;
    std::string source;
    std::string channel;        // "R_meas_ohm" or "V_T_V/V_sma_V (Eq. 4.2, R0 = 5 ohm)"
    std::size_t skipped = 0;    // rows without a measurement (empty / NaN cells)
    std::vector<std::string> warnings;  // not a constant-resistance record (constant_resistance_check.h)
};

// Rows with an empty cell are skipped (counted in skipped); a row where V_T <= V_sma is an error
// naming the file and data row (the divider cannot produce it).
NoiseData noiseDataFromRecording(const Recording& rec, NoiseChannel channel = NoiseChannel::Auto,
                                 double R0_ohm = 5.0);

struct NoiseHistogram {
    double low_ohm = 0, binWidth_ohm = 0;  // bin i covers [low + i w, low + (i + 1) w)
    std::vector<std::size_t> counts;
};

struct NoiseCalibration {
    std::size_t n = 0;
    double nominal_ohm = 0;
    double mean_ohm = 0;
    double bias_ohm = 0;          // mean - nominal
    double bias_se_ohm = 0;       // standard error of the mean
    double variance_ohm2 = 0;     // sample variance (n - 1)
    double sd_ohm = 0;
    double variance_rel_se = 0;   // relative standard error of the variance, sqrt(2 / (n - 1))
    double min_ohm = 0, max_ohm = 0;
    double r_ohm2 = 0;            // the measurement variance to use (= variance_ohm2)
    std::string channel;
    std::size_t skipped = 0;
    NoiseHistogram histogram;
    std::vector<std::string> warnings;  // the data's (NoiseData::warnings)
};

// Throws std::invalid_argument naming the source for fewer than 10 samples, a constant signal
// (no noise to measure: the quantisation step hides it) or a nominal value <= 0.
NoiseCalibration calibrateNoise(const NoiseData& data, double nominal_ohm, int bins = 20);

// Keys bias_ohm, variance_ohm2, n, mean_ohm, sd_ohm, r_ohm2, histogram {low_ohm, bin_width_ohm, counts},
// warnings [...], ...
json::Value toJson(const NoiseCalibration& c);

} // namespace sma::cal
