#pragma once
// Transformation temperatures from DSC (thesis 6.2): As, Af, Ms, Mf at zero stress and, if known,
// the stress slopes CA, CM of the transformation lines (the tan phi of 2.37-2.38 / 6.1). The check
// says what the phase diagram (model/phase_diagram.h) will do with them: whether the forward and
// reverse strips overlap - at zero stress (Ms > As, the DSC case of 6.2) or only above some stress
// (CA != CM makes the lines cross) - and so which zone algorithm applies, the separated one of
// 2.7.1-2.7.2 or the direction-aware one of 6.2.1.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "json/json_value.h"
#include "model/material_params.h"
#include "model/phase_diagram.h"

namespace sma::cal {

struct TransformationTemperatures {
    double As_C = 0, Af_C = 0, Ms_C = 0, Mf_C = 0;
    std::optional<double> CA_MPa_per_C, CM_MPa_per_C;  // none: keep the set's
    // How well the four are known: the sd of their common error, °C (a DSC reading is good to
    // about 1 °C). It becomes the set's uncertainty.transformation_T_sd_C, the prior of the
    // selfsense estimator's temperature shift. None: keep the set's.
    std::optional<double> sd_C = std::nullopt;
};

struct TemperatureCheck {
    SmaMaterial material;                                   // the set's material with the new values
    bool overlapsAtZeroStress = false;                      // Ms > As
    std::optional<std::pair<double, double>> overlapRange_MPa;  // where the strips intersect, in [0, 1000] MPa
    ZoneAlgorithm algorithm = ZoneAlgorithm::Separated;
    std::vector<std::string> notes;                         // plain-language remarks for the operator
};

// Throws std::invalid_argument naming the field for non-finite values, Mf >= Ms, As >= Af, a
// slope <= 0 or an sd outside (0, 20] °C.
TemperatureCheck checkTransformationTemperatures(const MaterialParams& base, const TransformationTemperatures& t);

const char* zoneAlgorithmName(ZoneAlgorithm a);  // "separated" | "overlapped"

// Keys overlaps_at_zero_stress, overlap_stress_range_MPa ([lo, hi] or null), zone_algorithm,
// As_C, Af_C, Ms_C, Mf_C, CA_MPa_per_C, CM_MPa_per_C, notes.
json::Value toJson(const TemperatureCheck& c);

// The set with the new temperatures (and slopes), validated, recorded under "calibration"
// (what "transformation-temperatures", from e.g. "DSC, 5 C/min").
MaterialParams applyTransformationTemperatures(const MaterialParams& base, const TransformationTemperatures& t,
                                               const std::string& from);

} // namespace sma::cal
