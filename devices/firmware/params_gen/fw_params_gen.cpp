// sma_fw_paramgen: writes fw_params.h, the constants of the on-board estimator (firmware
// fw_ekf_model.*), from the host's own parameter set, bias system, rig file and estimator
// settings, so the board and the host filters run the same numbers (docs/decisions.md,
// "On-board EKF constants at build time").
//
//   sma_fw_paramgen <params spec> <rig file> <out header> [<waveform> <out waveform header>]
//
// The optional waveform becomes the standalone mode's program (thesis Fig. 7.7; fw_standalone.h):
// its breakpoints in flash and the rig's drive and limits it runs under.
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
#include <utility>
#include <vector>

#include "devices/rig/rig_config.h"
#include "estimators/estimator.h"
#include "estimators/thesis_ekf_aug.h"
#include "estimators/thesis_filter_model.h"
#include "model/material_params.h"
#include "model/sma_model.h"
#include "waveform/waveform_loader.h"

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

// The waveform sampled every 10 ms (the stream's period) as piecewise-linear breakpoints: a
// sample is left out while the line between the kept neighbours stays within 2 mV of every
// sample in between (steps keep both corners 10 ms apart). t in 10 ms units, V in mV.
std::vector<std::pair<long, long>> breakpoints(const sma::Waveform& wave) {
    const long n = std::lround(wave.duration_s() / 0.01);
    if (n < 1 || n > 65000) throw std::invalid_argument(wave.name() + ": the standalone program must last 0.01-650 s");
    std::vector<long> mV(std::size_t(n) + 1);
    for (long k = 0; k <= n; ++k) mV[std::size_t(k)] = std::lround(1000.0 * wave.voltage(0.01 * double(k)));
    mV[std::size_t(n)] = 0;  // the run ends at 0 V
    std::vector<std::pair<long, long>> out{{0, mV[0]}};
    long a = 0;
    for (long b = 2; b <= n; ++b) {
        bool fits = true;
        for (long k = a + 1; k < b && fits; ++k) {
            const double line = double(mV[std::size_t(a)]) + double(mV[std::size_t(b)] - mV[std::size_t(a)]) * double(k - a) / double(b - a);
            fits = std::abs(line - double(mV[std::size_t(k)])) <= 2.0;
        }
        if (!fits) {
            a = b - 1;
            out.emplace_back(a, mV[std::size_t(a)]);
        }
    }
    out.emplace_back(n, mV[std::size_t(n)]);
    return out;
}

void writeStandalone(const std::string& spec, const sma::dev::RigConfig& rig, const std::string& path) {
    const sma::Waveform wave = sma::loadWaveform(spec);
    if (wave.vmax_V() > rig.limits.maxVoltage_V && wave.across() == sma::Waveform::Across::WireR0)
        throw std::invalid_argument(spec + ": Vmax_V exceeds the rig's limits.max_voltage_V");
    const auto pts = breakpoints(wave);
    Writer w;
    w.os << "#pragma once\n// Generated by sma_fw_paramgen from " << spec << ": do not edit.\n";
    w.os << "// The standalone program (fw_standalone.h) and the rig's drive and limits it runs under.\n";
    w.os << "#include <avr/pgmspace.h>\n#include <stdint.h>\n";
    w.os << "#define FW_SA_WAVE_NAME \"" << wave.name().substr(0, 24) << "\"\n";
    w.defInt("FW_SA_ACROSS_WIRE", wave.across() == sma::Waveform::Across::Wire ? 1 : 0,
             "1: volts across the wire (the supply gives V (R + R0) / R, 4.2), 0: across wire + R0");
    w.def("FW_SA_MAX_V", rig.limits.maxVoltage_V, "V, limits.max_voltage_V: the set-point never exceeds it");
    w.def("FW_SA_MAX_T_C", rig.limits.maxWireTemperature_C, "C, limits.max_wire_temperature_C on the EKF's T");
    w.def("FW_SA_DUTY_PER_V", 1023.0 / (rig.analog.gain * rig.analog.fullScale_V), "PWM counts per set-point volt (7.2)");
    w.def("FW_SA_MIN_WIRE_R", rig.limits.minWireResistance_ohm, "ohm, R before one is measured");
    w.defInt("FW_SA_POINTS", long(pts.size()), "breakpoints");
    w.os << "static const uint16_t kFwSaWave[FW_SA_POINTS][2] PROGMEM = {  // {t / 10 ms, mV}\n";
    for (const auto& [t, v] : pts) w.os << "    {" << t << ", " << v << "},\n";
    w.os << "};\n";
    std::ofstream out(path);
    out << w.os.str();
    if (!out) throw std::runtime_error(path + ": cannot write");
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 4 && argc != 6) {
        std::cerr << "usage: sma_fw_paramgen <params spec> <rig file> <out header> [<waveform> <out waveform header>]\n";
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
        if (argc == 6) writeStandalone(argv[4], rig, argv[5]);
    } catch (const std::exception& e) {
        std::cerr << "sma_fw_paramgen: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
