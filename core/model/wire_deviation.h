#pragma once
// How a real wire differs from its parameter set, in the five directions the selfsense
// estimator learns (docs/selfsense-estimator.md, "What is estimated"): one scale on h, one on
// Cv, a common shift of the four transformation temperatures, an extra series resistance and a
// scale on the bias stiffness. That is exactly what a ModelAdjust expresses for the model at run
// time; here it moves the parameter set itself, so the simulated rig can play a wire that is
// not the filter's model (the case the product exists for) and the identifiability analysis can
// move a set along those directions. Pure functions.
#include <string>
#include <vector>

#include "json/json_value.h"
#include "model/material_params.h"
#include "model/sma_model.h"

namespace sma {

// True when d leaves a set as it is.
bool isNoDeviation(const ModelAdjust& d);
// "h x0.9, Cv x1, +5 °C, +0.2 ohm, stiffness x1.05": for metadata and the device identity.
std::string describeDeviation(const ModelAdjust& d);
// Problems, each naming the field ("h_scale (0) must be in (0, 10]"); empty when usable.
std::vector<std::string> validateDeviation(const ModelAdjust& d);
// Keys h_scale, cv_scale, T_shift_C, R_series_ohm, stiffness_scale (as in a rig file's
// "simulation" section and a session's "rig.simulated_wire").
json::Value deviationJson(const ModelAdjust& d);

// The set p moved by d for `system`: h of the convection model that system's heat balance uses
// (the beam rig's own when the set has one), the stiffness of that system's bias. A model of
// the result behaves like SmaModel(p, system) run with adjust d (identifiability test).
MaterialParams deviated(const MaterialParams& p, SystemKind system, const ModelAdjust& d);

} // namespace sma
