// sma_fw_paramgen: writes fw_params.h, the constants of the on-board estimator (firmware
// fw_ekf_model.*), from the host's own parameter set, bias system, rig file and estimator
// settings, so the board and the host filters run the same numbers (docs/decisions.md,
// "On-board EKF constants at build time").
//
//   sma_fw_paramgen <params spec> <rig file> <out header>
//
// The port covers what the thesis's Arduino rig (chapter 7) uses: the linear spring, the
// mixture resistivity (3.43) and the quadratic h(T) of 2.41. Anything else is refused with the
// field that the firmware cannot follow, instead of a board that silently disagrees.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "devices/rig/rig_config.h"
#include "estimators/estimator.h"
#include "estimators/thesis_ekf_aug.h"
#include "estimators/thesis_filter_model.h"
#include "model/material_params.h"
#include "model/sma_model.h"

namespace {

std::string num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.9ef", v);
    return b;
}

struct Writer {
    std::ostringstream os;
    void def(const char* name, double v, const char* why) {
        os << "#define " << name << " " << num(v) << " // " << why << "\n";
    }
    void defInt(const char* name, long v, const char* why) { os << "#define " << name << " " << v << " // " << why << "\n"; }
};

void requireSupported(const sma::MaterialParams& p) {
    if (p.convection.model != sma::ConvectionModel::QuadraticT)
        throw std::invalid_argument(p.name + ": thermal.convection.model: the on-board EKF supports quadratic-T (2.41) only");
    if (p.resistivity != sma::ResistivityModel::Mixture)
        throw std::invalid_argument(p.name + ": electrical.resistivity_model: the on-board EKF supports mixture (3.43) only");
}

void writeMaterial(Writer& w, const sma::MaterialParams& p) {
    const sma::SmaMaterial& m = p.material;
    w.def("FW_CVA", m.Cva, "J/(K mm^3)");
    w.def("FW_CVM", m.Cvm, "J/(K mm^3)");
    w.def("FW_RHOA", m.rhoA, "ohm mm");
    w.def("FW_RHOM", m.rhoM, "ohm mm");
    w.def("FW_DA", m.Da, "MPa");
    w.def("FW_DM", m.Dm, "MPa");
    w.def("FW_CM", m.CM, "MPa/C");
    w.def("FW_CA", m.CA, "MPa/C");
    w.def("FW_AS", m.As, "C");
    w.def("FW_AF", m.Af, "C");
    w.def("FW_MS", m.Ms, "C");
    w.def("FW_MF", m.Mf, "C");
    w.def("FW_SIGMA_S", m.sigma_s, "MPa");
    w.def("FW_SIGMA_F", m.sigma_f, "MPa");
    w.def("FW_EPS_L", m.eps_l, "");
    w.def("FW_THETA", m.Theta, "MPa/C");
    w.def("FW_LAMBDA", m.lambda, "J/mm^3");
    w.def("FW_CV_SCALE", p.cvScale, "parameter set's Cv scale");
}

void writeModel(Writer& w, const sma::MaterialParams& p, const sma::SmaModel& model) {
    const sma::ConvectionParams& c = model.heat().params();
    w.def("FW_H0", c.scale * c.h0, "W/(mm^2 K), h = h0 + h1 T^2 (2.41), scale folded in");
    w.def("FW_H1", c.scale * c.h1, "W/(mm^2 K C^2)");
    w.def("FW_T_AMB", model.heat().ambient(), "C");
    w.def("FW_R_SERIES", p.R_series_ohm, "ohm");
    w.def("FW_AREA", model.area_mm2(), "mm^2");
    w.def("FW_ASURF", model.surface_mm2(), "mm^2");
    w.def("FW_VM", model.volume_mm3(), "mm^3");
    w.def("FW_LU_OVER_A", model.bias().unstretchedLength_mm() / model.area_mm2(), "1/mm");
    w.def("FW_EPS_AT_0", model.strain(0.0), "spring strain at zero stress (3.21)");
    w.def("FW_EPS_SLOPE", model.dStrain(0.0), "d eps/d sigma, 1/MPa (3.22)");
    w.def("FW_DDELTA", model.dDisplacement(0.0), "mm/MPa, d delta/d sigma of the spring");
    const sma::WireState s = model.initialState();
    w.def("FW_T0", s.T, "initial state (3.6.1.3)");
    w.def("FW_SIGMA0", s.sigma, "MPa");
    w.def("FW_XI0", s.xi, "");
    w.def("FW_XIS0", s.xiS, "");
    w.defInt("FW_ZONES_OVERLAPPED", model.diagram().algorithm() == sma::ZoneAlgorithm::Overlapped ? 1 : 0,
             "6.2.1 rule (strips meet somewhere up to 1000 MPa) or 2.7.1");
}

void writeFilter(Writer& w) {
    const sma::est::EstimatorSettings st;
    const sma::est::AugPrior aug;
    w.def("FW_Q", st.q, "process noise, Q = q I (4.3.3)");
    w.def("FW_R", st.r, "measurement variance, ohm^2");
    w.def("FW_P0_T", sma::est::kThesisP0_T, "C^2");
    w.def("FW_P0_SIGMA", sma::est::kThesisP0_sigma, "MPa^2");
    w.def("FW_MAX_STEP_S", sma::est::kThesisMaxStep_s, "longest integration step (3.6.1.3)");
    w.def("FW_AUG_ALPHA1_SD", aug.alpha1_sd, "1/C, ekf-aug prior");
    w.def("FW_AUG_ALPHA2_SD", aug.alpha2_sd, "");
    w.def("FW_AUG_MIN_SCALE", aug.minScale, "");
}

void writeConditioning(Writer& w, const sma::dev::ConditioningConfig& c) {
    w.def("FW_R0", c.R0_ohm, "divider reference resistor (4.2)");
    w.def("FW_VOLTS_PER_COUNT_VT", c.adcReference_V / c.adcFullScale_counts * c.dividerVT, "V_T per count (7.4)");
    w.def("FW_VOLTS_PER_COUNT_VSMA", c.adcReference_V / c.adcFullScale_counts * c.dividerVsma, "V_SMA per count");
    w.def("FW_MIN_CURRENT", c.minCurrent_A, "A: below it R is not a measurement");
    w.def("FW_MIN_READING_COUNTS", c.minReadingCounts, "counts on the V_SMA divider");
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::cerr << "usage: sma_fw_paramgen <params spec> <rig file> <out header>\n";
        return 2;
    }
    try {
        const sma::MaterialParams p = sma::loadParams(argv[1]);
        p.validateOrThrow(argv[1]);
        requireSupported(p);
        const sma::SmaModel model(p, sma::SystemKind::Spring);
        const sma::dev::RigConfig rig = sma::dev::loadRigConfig(argv[2]);
        if (std::isfinite(rig.conditioning.channelNoise_V))
            throw std::invalid_argument(std::string(argv[2]) +
                                        ": conditioning: a known channel noise gives the host a per-sample var(R); "
                                        "the on-board EKF uses the constant r");
        Writer w;
        w.os << "#pragma once\n// Generated by sma_fw_paramgen from " << argv[1] << " (spring) and " << argv[2]
             << ": do not edit.\n";
        w.os << "#define FW_PARAMS_NAME \"" << p.name.substr(0, 16) << "\"\n";
        writeMaterial(w, p);
        writeModel(w, p, model);
        writeFilter(w);
        writeConditioning(w, rig.conditioning);
        std::ofstream out(argv[3]);
        out << w.os.str();
        if (!out) throw std::runtime_error(std::string(argv[3]) + ": cannot write");
    } catch (const std::exception& e) {
        std::cerr << "sma_fw_paramgen: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
