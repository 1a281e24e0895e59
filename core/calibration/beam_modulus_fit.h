#pragma once
// Young's modulus of the beam sheet from a tensile test (thesis 4.4.2: "the average slope of the
// initial part of the stress-strain response", 1.2e3 N/mm^2), and the flexural rigidity the beam
// model uses, EI = E b h^3 / 12 (rectangular section, b the width, h the thickness).
//
// Columns: `strain` (mm/mm) or `strain_pct` (percent), and `stress_MPa` (N/mm^2), in test order.
// The linear range is found like this, unless given:
//  1. only the points up to the peak stress count (necking and fracture come after);
//  2. the steepest window of max(5, m/10) consecutive points (m up to the peak) is the seed:
//     the toe (slack, seating) before it and the yielding after it are both flatter;
//  3. the range grows point by point to both sides while the points stay on the line fitted to
//     the range: within noiseSigmas x the prediction sd of that fit (noise taken from the seed's
//     residuals) plus relTolerance of the stress. It stops at the first run of runLength points
//     that all leave that band, so one noisy point does not end it;
//  4. E is the least-squares slope over that range, with its 95 % Student-t interval.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bias/beam_geometry.h"
#include "io/recording_data.h"
#include "json/json_value.h"
#include "model/material_params.h"

namespace sma::cal {

struct TensileData {
    std::vector<double> strain;      // mm/mm
    std::vector<double> stress_MPa;
    std::string source;
    bool percentInFile = false;      // the file's strain column was strain_pct
};

TensileData tensileDataFromRecording(const Recording& rec);

struct BeamModulusOptions {
    std::optional<std::pair<double, double>> strainRange;  // mm/mm, inclusive; none: detect
    double noiseSigmas = 3.0;
    double relTolerance = 0.001;
    int runLength = 3;
};

struct BeamModulusFit {
    double E_MPa = 0;
    double E_ci95_low = 0, E_ci95_high = 0;
    double intercept_MPa = 0;
    double r2 = 0;
    double residualSd_MPa = 0;
    double strainLow = 0, strainHigh = 0;   // the range used, mm/mm
    std::size_t first = 0, last = 0;        // its data rows (0-based, inclusive)
    std::size_t n = 0;                      // points in the range
    bool detected = false;                  // true: range found automatically
    double width_mm = 0, thickness_mm = 0;  // the section the rigidity is for
    double EI_Nmm2 = 0;                     // E b h^3 / 12
    std::vector<double> residuals_MPa;      // over the range
};

// Throws std::invalid_argument naming the source for too few points, a constant column, a range
// with fewer than 3 points, a non-positive modulus, or a geometry without width/thickness.
BeamModulusFit fitBeamModulus(const TensileData& data, const BeamGeometry& geometry,
                              const BeamModulusOptions& options = {});

// Keys E_MPa, EI_Nmm2, E_ci95_MPa, r2, strain_range, n, detected_range, ...
json::Value toJson(const BeamModulusFit& f);

// beam.E_MPa and beam.EI_Nmm2 replaced, recorded under "calibration" (what "beam-modulus").
MaterialParams applyBeamModulus(const MaterialParams& p, const BeamModulusFit& f, const std::string& from);

} // namespace sma::cal
