#pragma once
// The parameter set of one SMA wire actuator: material constants (thesis Table 3.1 /
// Table 6.1), the constants the thesis leaves out (docs/thesis-errata.md "Constants the thesis
// does not list"), the convection model (2.41, 4.3 / Table 4.1, 6.33), the resistivity
// model (3.43 or 6.35-6.36), the initial state (section 3.6.1.3) and both bias systems
// (spring 3.19-3.27, beam Table 3.3). Units are the thesis's: mm, s, °C, MPa, J, W, Ω.
// The JSON keys carry the units (see resources/params/*.json and README).
#include <optional>
#include <string>
#include <vector>

#include "bias/beam_geometry.h"
#include "json/json_value.h"
#include "model/parameter_uncertainty.h"

namespace sma {

// One quadratic h = a0 + b0 (T - T_amb) + c0 (T - T_amb)^2 of Eq. 4.3 (with the c0 of
// Table 4.1: the printed equation repeats b0, docs/thesis-errata.md slip 15). W/(mm^2 K).
struct QuadraticH {
    double a0 = 0, b0 = 0, c0 = 0;
};

enum class ConvectionModel {
    QuadraticT,      // h = h0 + h1 T^2                      (2.41, Elahinia & Ahmadian)
    HeatingCooling,  // separate QuadraticH for heating and cooling (4.3, Table 4.1)
    LinearAlpha,     // h = h0 (1 + alpha1 (T - T_amb))       (6.33)
};

struct ConvectionParams {
    ConvectionModel model = ConvectionModel::QuadraticT;
    double h0 = 0;        // W/(mm^2 K): QuadraticT and LinearAlpha
    double h1 = 0;        // W/(mm^2 K °C^2): QuadraticT
    double alpha1 = 0;    // 1/°C: LinearAlpha
    QuadraticH heating;   // HeatingCooling
    QuadraticH cooling;   // HeatingCooling
    double scale = 1.0;   // multiplies h of any model (a plant "h x 0.9" case is one edit)
};

enum class ResistivityModel {
    Mixture,   // rho = rhoM xi + rhoA (1 - xi)                          (3.43)
    Modified,  // exponential rise on cooling (6.35), linear on heating (6.36)
};

struct SmaMaterial {
    double Cva = 0, Cvm = 0;     // J/(K mm^3), volumetric specific heat of A and M
    double rhoA = 0, rhoM = 0;   // Ω mm
    double Da = 0, Dm = 0;       // MPa, Young's moduli
    double CM = 0, CA = 0;       // MPa/°C, slopes of the transformation lines (tan phi)
    double As = 0, Af = 0, Ms = 0, Mf = 0;  // °C at zero stress
    double sigma_s = 0, sigma_f = 0;        // MPa, detwinning start / finish
    double eps0 = 0;             // wire strain at zero load (prestrain), 3.21 / 3.33
    double eps_l = 0;            // maximum residual strain (not in the thesis)
    double Theta = 0;            // MPa/°C thermoelastic coefficient (not in the thesis)
    double lambda = 0;           // J/mm^3 latent heat per volume (not in the thesis)
};

struct InitialState {
    double sigma0 = 0;   // MPa
    double T0 = 0;       // °C
    double xi0 = 0;      // total martensite fraction
    double xiS0 = 0;     // stress-induced martensite fraction
};

struct SpringParams {
    double Ks_N_per_mm = 0;   // spring stiffness (4.3.2: 0.24 N/mm)
    double L0_mm = 0;         // unstretched wire length (4.3.1: 250 mm)
};

struct BeamParams {
    BeamGeometry geometry;                      // Table 3.3, 4.4.1
    std::optional<ConvectionParams> convection; // the beam rig's own h (Table 4.1 optimum)
    std::optional<InitialState> initial;        // if the beam starts elsewhere than the spring
};

struct MaterialParams {
    std::string name;
    std::string description;
    SmaMaterial material;
    double d_mm = 0;                 // wire diameter
    double T_amb_C = 0;              // ambient temperature T0 of the heat balance (2.39)
    ConvectionParams convection;     // the spring rig's h
    double cvScale = 1.0;            // Cv = Cv_mix (1 + alpha2) of 6.34 written as a scale
    ResistivityModel resistivity = ResistivityModel::Mixture;
    double R_series_ohm = 0;         // leads and contacts in series with the wire (measured with it)
    InitialState initial;
    SpringParams spring;
    BeamParams beam;
    ParameterUncertainty uncertainty;  // how well the above is known (the selfsense priors)
    json::Value extra;               // kept verbatim: "sources", "calibration" history, ...

    // Every violated constraint, each naming its JSON field ("material.Mf_C ...").
    std::vector<std::string> validate() const;
    // Throws std::invalid_argument listing every violation.
    // source: where the set came from (the --params file); named next to the set's own name when
    // it differs, since a copied file keeps the name of the set it was copied from.
    void validateOrThrow(const std::string& source = {}) const;

    static MaterialParams fromJson(const json::Value& v); // throws std::invalid_argument naming fields
    json::Value toJson() const;
};

// Reads a builtin name ("thesis-table-3.1") or a JSON file path. Throws with the file/field.
MaterialParams loadParams(const std::string& spec);

// The "uncertainty" section of a parameter set as JSON.
json::Value uncertaintyJson(const ParameterUncertainty& u);
// A convection model as a parameter file writes it ("thermal.convection"); the heat fit's
// calibration record uses the same layout.
json::Value convectionJson(const ConvectionParams& c);
std::vector<std::string> builtinParamNames();

} // namespace sma
