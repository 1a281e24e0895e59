#pragma once
// Spring stiffness from force-displacement pairs (thesis 4.3.2: a linear fit gave 0.24 N/mm).
//
// The operator hangs known masses (or reads a force sensor) and the laser reads the stretch.
// The known quantity is the force, the noisy one the displacement, so the fit regresses
// displacement on force, delta = F / Ks + delta0 (regressing F on a noisy delta would bias Ks
// low: errors in the regressor). Ks is 1 / slope; its 95 % interval is the Student-t interval
// of the compliance (n - 2 dof) mapped through 1/x, which is exact because 1/x is monotone.
// r2 is the same whichever way the line is fitted.
#include <cstddef>
#include <string>
#include <vector>

#include "io/recording_data.h"
#include "json/json_value.h"
#include "model/material_params.h"

namespace sma::cal {

inline constexpr double kStandardGravity_m_per_s2 = 9.80665;

struct StiffnessData {
    std::vector<double> force_N;
    std::vector<double> delta_mm;
    std::string source;      // file name, for messages
    std::string forceColumn; // "mass_g" or "force_N": what the file had
};

// Columns mass_g,delta_mm (F = m g) or force_N,delta_mm; errors name the file, column and row.
StiffnessData stiffnessDataFromRecording(const Recording& rec);

struct StiffnessFit {
    double Ks_N_per_mm = 0;
    double Ks_ci95_low = 0, Ks_ci95_high = 0;  // +inf high when the compliance interval reaches 0
    double delta0_mm = 0;                      // displacement at zero force (intercept of the fit)
    double intercept_N = 0;                    // force at zero displacement, -Ks delta0 (F = Ks delta + F0)
    double compliance_mm_per_N = 0, compliance_se = 0;
    double r2 = 0;
    double residualSd_mm = 0;
    std::size_t n = 0;
    std::vector<double> force_N;               // the data, for a residual plot
    std::vector<double> residuals_mm;          // measured - fitted displacement, per pair
};

// Throws std::invalid_argument (naming data.source) for fewer than 3 pairs, a constant column,
// non-finite values or a slope that is not positive (force and displacement of opposite sign).
StiffnessFit fitStiffness(const StiffnessData& data);

// Keys Ks_N_per_mm, Ks_ci95_N_per_mm [low, high], r2, intercept_N, delta0_mm, n, residuals_mm, ...
json::Value toJson(const StiffnessFit& f);

// spring.Ks_N_per_mm replaced, the fit recorded under "calibration" (what "stiffness").
MaterialParams applyStiffness(const MaterialParams& p, const StiffnessFit& f, const std::string& from);

} // namespace sma::cal
