#pragma once
// How a real wire differs from its parameter set, in the five directions the selfsense
// estimator learns (docs/selfsense-estimator.md, "What is estimated"): one scale on h, one on
// Cv, a common shift of the four transformation temperatures, an extra series resistance and a
// scale on the bias stiffness. The simulated rig uses it to play a wire that is not the filter's
// model (the case the product exists for), the identifiability analysis to move a set along
// those directions. A value type and a pure function; no state.
#include <string>
#include <vector>

#include "model/material_params.h"
#include "model/sma_model.h"

namespace sma {

struct WireDeviation {
    double hScale = 1.0;          // h(T) of the system's heat balance x hScale
    double cvScale = 1.0;         // Cva, Cvm x cvScale
    double dT_C = 0.0;            // As, Af, Ms, Mf + dT_C
    double Rseries_ohm = 0.0;     // + series resistance (leads, contacts)
    double stiffnessScale = 1.0;  // spring Ks or beam EI x stiffnessScale

    bool isNone() const {
        return hScale == 1.0 && cvScale == 1.0 && dT_C == 0.0 && Rseries_ohm == 0.0 && stiffnessScale == 1.0;
    }
    // "h x0.9, Cv x1, +5 °C, +0.2 ohm, stiffness x1.05": for metadata and the device identity.
    std::string describe() const;
    // Problems, each naming the field ("h_scale (0) must be > 0"); empty when usable.
    std::vector<std::string> validate() const;
    // Keys h_scale, cv_scale, T_shift_C, R_series_ohm, stiffness_scale (as in a rig file's
    // "simulation" section and a session's "rig.simulated_wire").
    json::Value toJson() const;
};

// The set p moved by d for `system`: h of the convection model that system's heat balance uses
// (the beam rig's own when the set has one), the stiffness of that system's bias.
MaterialParams deviated(const MaterialParams& p, SystemKind system, const WireDeviation& d);

} // namespace sma
