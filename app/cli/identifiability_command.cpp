// smasense-cli identifiability: what the resistance record of a simulated experiment can tell
// about the wire's uncertain parameters, and the Cramér–Rao bound that puts on the displacement
// (core/analysis/identifiability.h; docs/selfsense-estimator.md).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "analysis/identifiability.h"
#include "cli/arg_parser.h"
#include "cli/cli_output.h"
#include "cli/commands.h"
#include "model/material_params.h"
#include "waveform/waveform_loader.h"
#ifdef SMA_HAVE_SESSION
#include "devices/rig/rig_config.h"
#include "devices/rig/rig_resistance_noise.h"
#endif

namespace sma::cli {
namespace {

// One right-aligned column: a number, "known" for 0, infText for infinity.
std::string cell(double v, int width, const char* infText = "inf") {
    char buf[32];
    if (!std::isfinite(v)) std::snprintf(buf, sizeof buf, "%*s", width, v > 0 ? infText : "-");
    else if (v == 0.0) std::snprintf(buf, sizeof buf, "%*s", width, "known");
    else std::snprintf(buf, sizeof buf, "%*.4g", width, v);
    return buf;
}

json::Value num(double v) { return std::isfinite(v) ? json::Value(v) : json::Value(); }  // inf -> null

// What both reports print: the plant, the record, its sensitivities and the prior cases.
struct IdentifiabilityReport {
    MaterialParams params, nominal;
    bool haveNominal = false;
    SystemKind system = SystemKind::Spring;
    Waveform wave;
    analysis::RecordSettings rec;
    analysis::Sensitivities s;
    analysis::ThetaVec alone, dev;
    std::vector<analysis::PriorCase> cases;
    // --chain rig: the rows of s.dR are whitened by each sample's R sd, so the bounds take noise 1.
    struct Chain {
        std::string name = "constant", rig;
        double boundNoise_ohm = 0;           // what the bounds are called with
        double sdMin = 0, sdMedian = 0, sdMax = 0;
        std::size_t samplesWithoutR = 0;
    } chain;
};

#ifdef SMA_HAVE_SESSION
// Each sample's R sd from the rig's chain at the noiseless wire's voltage and resistance (the
// waveform across the wire, or its share of wire + R0); rows where the rig reports no R carry no
// information. The Fisher information S^T diag(1/r_k) S is then that of the whitened rows.
void whitenByRigNoise(IdentifiabilityReport& r, const dev::RigConfig& rig) {
    std::vector<double> sds;
    const double R0 = rig.conditioning.R0_ohm;
    for (Eigen::Index k = 0; k < r.s.dR.rows(); ++k) {
        const auto i = static_cast<std::size_t>(k);
        const double R = r.s.R_ohm[i], V = r.wave.voltage(r.s.t_s[i]);
        const double Vwire = r.wave.across() == Waveform::Across::Wire ? V : V * R / (R + R0);
        const double sd = dev::rigResistanceSd(rig, Vwire, R);
        if (std::isfinite(sd)) {
            r.s.dR.row(k) /= sd;
            sds.push_back(sd);
        } else {
            r.s.dR.row(k).setZero();
            ++r.chain.samplesWithoutR;
        }
    }
    r.chain.boundNoise_ohm = 1.0;
    if (sds.empty()) return;
    std::sort(sds.begin(), sds.end());
    r.chain.sdMin = sds.front();
    r.chain.sdMedian = sds[sds.size() / 2];
    r.chain.sdMax = sds.back();
}
#endif

void printIdentifiabilityJson(const IdentifiabilityReport& r) {
    const auto& [params, nominal, haveNominal, system, wave, rec, s, alone, dev, cases, chain] = r;
    const double noise = chain.boundNoise_ohm;
    const auto& names = analysis::thetaNames();
    json::Value j;
    j.set("params", params.name);
    j.set("system", toString(system));
    j.set("waveform", wave.name());
    j.set("chain", chain.name);
    if (chain.name == "rig") {
        j.set("rig", chain.rig);
        j.set("noise_ohm", chain.sdMedian);  // the median over the samples with R
        json::Value n;
        n.set("min", chain.sdMin);
        n.set("median", chain.sdMedian);
        n.set("max", chain.sdMax);
        j.set("rig_noise_ohm", n);
        j.set("samples_without_R", static_cast<double>(chain.samplesWithoutR));
    } else {
        j.set("noise_ohm", rec.noiseR_ohm);
    }
    j.set("rate_Hz", rec.rate_Hz);
    j.set("samples", static_cast<double>(s.t_s.size()));
    json::Value a;
    for (int k = 0; k < analysis::kThetaSize; ++k) a.set(names[k], num(alone(k)));
    j.set("data_only_sd", a);
    if (haveNominal) {
        json::Value d;
        for (int k = 0; k < analysis::kThetaSize; ++k) d.set(names[k], dev(k));
        j.set("nominal", nominal.name);
        j.set("deviation", d);
        analysis::PriorCase open{"open-loop", "", analysis::ThetaVec::Zero()};
        j.set("open_loop_linearised_rmse_mm",
              num(analysis::linearisedError(s.dR, s.dDelta, noise, open, dev).batch_mm));
    }
    json::Array bounds;
    for (const auto& c : cases) {
        const analysis::Bound b = analysis::cramerRaoBound(s.dR, s.dDelta, noise, c);
        json::Value o;
        o.set("prior", c.name);
        o.set("description", c.description);
        json::Value pr, sd;
        for (int k = 0; k < analysis::kThetaSize; ++k) {
            pr.set(names[k], num(c.sd(k)));
            sd.set(names[k], num(b.crbSd(k)));
        }
        o.set("prior_sd", pr);
        o.set("crb_sd", sd);
        o.set("delta_rmse_bound_batch_mm", num(b.deltaBatch_mm));
        o.set("delta_rmse_bound_causal_mm", num(b.deltaCausal_mm));
        o.set("delta_bound_batch_max_mm", num(b.deltaBatchMax_mm));
        if (haveNominal) {
            const auto l = analysis::linearisedError(s.dR, s.dDelta, noise, c, dev);
            o.set("linearised_rmse_batch_mm", num(l.batch_mm));
            o.set("linearised_rmse_causal_mm", num(l.causal_mm));
        }
        bounds.push_back(o);
    }
    j.set("bounds", json::Value(bounds));
    printJson(j);
}

void printIdentifiabilityTable(const IdentifiabilityReport& r) {
    const auto& [params, nominal, haveNominal, system, wave, rec, s, alone, dev, cases, chain] = r;
    const double noise = chain.boundNoise_ohm;
    const auto& names = analysis::thetaNames();
    std::cout << "Identifiability: " << params.name << ", " << toString(system) << ", waveform " << wave.name()
              << ", " << s.t_s.size() << " samples at " << fixed(rec.rate_Hz, 1) << " Hz, noise ";
    if (chain.name == "rig")
        std::cout << "of rig " << chain.rig << " (R sd " << fixed(chain.sdMin, 3) << " .. " << fixed(chain.sdMax, 3)
                  << " ohm, median " << fixed(chain.sdMedian, 3) << "; no R on " << chain.samplesWithoutR
                  << " samples)\n";
    else std::cout << fixed(rec.noiseR_ohm, 4) << " ohm\n";
    std::cout
              << "theta = [ln h-scale, ln Cv-scale, dTtr (C), Rs (ohm), ln Ks-scale, ln rhoA-scale, ln rhoM-scale,\n"
              << "sigma0 (MPa)]; sd in those units\n"
              << "('known': not estimated; 'inf': not identifiable). Displacement bounds in mm.\n\n";
    std::string head = "  prior        ";
    for (const char* n : names) head += std::string(14 - std::string(n).size(), ' ') + n;
    std::cout << head << "   batch RMSE  causal RMSE" << (haveNominal ? "  lin. batch  lin. causal" : "") << "\n";
    std::cout << "  data alone   ";
    for (int k = 0; k < analysis::kThetaSize; ++k) std::cout << cell(alone(k), 14);
    std::cout << "   (each with the others known)\n";
    for (const auto& c : cases) {
        const analysis::Bound b = analysis::cramerRaoBound(s.dR, s.dDelta, noise, c);
        std::string label = "  " + c.name;
        label.resize(15, ' ');
        std::cout << label;
        for (int k = 0; k < analysis::kThetaSize; ++k) std::cout << cell(b.crbSd(k), 14);
        std::cout << "  " << cell(b.deltaBatch_mm, 11) << "  " << cell(b.deltaCausal_mm, 11);
        if (haveNominal) {
            const auto l = analysis::linearisedError(s.dR, s.dDelta, noise, c, dev);
            std::cout << "  " << cell(l.batch_mm, 10) << "  " << cell(l.causal_mm, 11);
        }
        std::cout << "\n";
    }
    if (haveNominal) {
        analysis::PriorCase open{"open-loop", "", analysis::ThetaVec::Zero()};
        std::cout << "\nDeviation from " << nominal.name << ":";
        for (int k = 0; k < analysis::kThetaSize; ++k) std::cout << " " << names[k] << " " << fixed(dev(k), 4);
        std::cout << "\nlin. = linearised RMSE of the Bayes estimator with that prior at this deviation (not a bound);\n"
                  << "open loop (every parameter held at the nominal value), linearised: "
                  << fixed(analysis::linearisedError(s.dR, s.dDelta, noise, open, dev).batch_mm, 4) << " mm\n";
    }
    std::cout << "\nPriors (sd):\n";
    for (const auto& c : cases) {
        std::string label = "  " + c.name;
        label.resize(15, ' ');
        std::cout << label;
        for (int k = 0; k < analysis::kThetaSize; ++k) std::cout << cell(c.sd(k), 14, "flat");
        std::cout << "   " << c.description << "\n";
    }
}

#ifdef SMA_HAVE_SESSION
// With the rig's sensing floor (drive.sense_voltage_V, a floor on the supply across wire + R0) the
// wire sees max(V, V_sense R / (R + R0)) while a program plays: the waveform on the record's sample
// grid, the floor at the R of a first run without it (one fixed-point step: the floor's own heating
// moves R by little).
Waveform withSensingFloor(const IdentifiabilityReport& r, const dev::RigConfig& rig) {
    const double R0 = rig.conditioning.R0_ohm;
    std::vector<Waveform::Point> pts;
    for (std::size_t k = 0; k < r.s.t_s.size(); ++k) {
        const double t = r.s.t_s[k], R = r.s.R_ohm[k], V = r.wave.voltage(t);
        const double Vwire = r.wave.across() == Waveform::Across::Wire ? V : V * R / (R + R0);
        pts.emplace_back(t, std::max(Vwire, rig.senseVoltage_V * R / (R + R0)));
    }
    Waveform w = Waveform::pwl(std::move(pts), r.wave.duration_s(), r.wave.vmax_V());
    w.setName(r.wave.name() + " + sensing floor");
    return w;
}
#endif

// The record and its sensitivities. --chain constant: as simulated; rig: with the rig's sensing
// floor if it has one, the rows whitened by the rig's noise.
int recordSensitivities(const ArgParser& ap, const std::string& cmd, IdentifiabilityReport& report) {
    report.chain.name = ap.get("chain");
    report.chain.boundNoise_ohm = report.rec.noiseR_ohm;
    if (report.chain.name == "constant") {
        if (ap.has("rig")) throw UsageError(cmd + ": --rig needs --chain rig");
        report.s = analysis::computeSensitivities(report.params, report.system, report.wave, report.rec);
        return kOk;
    }
    if (report.chain.name != "rig")
        throw UsageError(cmd + ": --chain must be constant or rig, got '" + report.chain.name.substr(0, 40) + "'");
#ifdef SMA_HAVE_SESSION
    dev::RigConfig rig;
    try {
        report.chain.rig = ap.has("rig") ? ap.get("rig") : std::string("simulated");
        rig = ap.has("rig") ? dev::loadRigConfig(ap.get("rig")) : dev::defaultSimulatedRig();
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return kInputError;
    }
    report.s = analysis::computeSensitivities(report.params, report.system, report.wave, report.rec);
    if (rig.senseVoltage_V > 0) {
        report.wave = withSensingFloor(report, rig);
        report.s = analysis::computeSensitivities(report.params, report.system, report.wave, report.rec);
    }
    try {
        whitenByRigNoise(report, rig);
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return kInputError;
    }
    return kOk;
#else
    throw UsageError(cmd + ": --chain rig needs a build with the devices (this one has none)");
#endif
}

} // namespace

int identifiabilityCommand(const Args& args) {
    const std::string cmd = "smasense-cli identifiability";
    ArgParser ap(cmd,
                 "Fisher information of the resistance record about theta = [ln h-scale, ln Cv-scale, dTtr,\n"
                 "R_s, ln Ks-scale] (the parameters selfsense learns) and the wire's constants [ln rhoA-scale,\n"
                 "ln rhoM-scale, sigma0] (held known by selfsense), from central differences of the\n"
                 "noiseless plant, and the Cramer-Rao bounds it gives: per parameter, and on the displacement\n"
                 "RMSE (batch: the whole record; causal: the information up to each sample), for the\n"
                 "selfsense priors and variants, and with the wire's constants unknown too (A+wire, A+rho,\n"
                 "A+sigma0). Evaluated at the plant's true parameters (--params).");
    ap.option("params", "file|builtin", "the plant's parameter set", "thesis-table-3.1");
    ap.option("system", "spring|beam", "bias system", "spring");
    ap.option("waveform", "file|builtin", "voltage waveform: builtin name, JSON or CSV file", "thesis-full");
    ap.option("noise-ohm", "S", "standard deviation of the measured resistance, ohm", "0.05");
    ap.option("rate-hz", "F", "sampling rate, Hz", "100");
    ap.option("nominal", "file|builtin",
              "the filter's nominal set: adds the linearised error of the Bayes estimator with each prior\n"
              "when the plant deviates from it by theta(plant) - theta(nominal)");
    ap.option("chain", "constant|rig",
              "how R is measured: constant (--noise-ohm on every sample) or rig (each sample's sd from the\n"
              "rig's divider, ADC and averaging at the wire's V and R; no information where it reports no R)",
              "constant");
    ap.option("rig", "rig.json", "--chain rig: the rig file whose signal chain to use (default: the built-in simulated rig)");
    ap.option("rho-sd", "F",
              "relative sd of the resistivities rhoA, rhoM in the wire cases (A+wire, A+rho); default: the\n"
              "set's uncertainty.rho_rel_sd (the nominal set's with --nominal)");
    ap.option("sigma0-sd-mpa", "S",
              "sd of the pre-stress sigma0 in the wire cases (A+wire, A+sigma0), MPa; default: the set's\n"
              "uncertainty.sigma0_sd_MPa");
    ap.flag("json", "print the result as one JSON object");
    if (!ap.parse(args)) return kOk;

    IdentifiabilityReport report;
    analysis::RecordSettings& rec = report.rec;
    rec.noiseR_ohm = ap.number("noise-ohm");
    rec.rate_Hz = ap.number("rate-hz");
    if (!(rec.noiseR_ohm > 0)) throw UsageError(cmd + ": --noise-ohm must be > 0");
    if (!(rec.rate_Hz > 0) || rec.rate_Hz > 1e5) throw UsageError(cmd + ": --rate-hz must be in (0, 1e5]");
    const double rhoSd = ap.has("rho-sd") ? ap.number("rho-sd") : 1.0;
    const double sigma0Sd = ap.has("sigma0-sd-mpa") ? ap.number("sigma0-sd-mpa") : 1.0;
    if (!(rhoSd > 0) || !(sigma0Sd > 0)) throw UsageError(cmd + ": --rho-sd and --sigma0-sd-mpa must be > 0");
    const SystemKind system = report.system = systemOption(ap, cmd);
    MaterialParams& params = report.params;
    MaterialParams& nominal = report.nominal;
    Waveform& wave = report.wave;
    const bool haveNominal = report.haveNominal = ap.has("nominal");
    try {
        params = loadParams(ap.get("params"));
        params.validateOrThrow();
        if (haveNominal) {
            nominal = loadParams(ap.get("nominal"));
            nominal.validateOrThrow();
        }
        wave = loadWaveform(ap.get("waveform"));
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return kInputError;
    }

    if (const int rc = recordSensitivities(ap, cmd, report); rc != kOk) return rc;
    report.alone = analysis::dataOnlySd(report.s.dR, report.chain.boundNoise_ohm);
    // The priors are what the filter's set says it knows: the nominal set's when one is given.
    const ParameterUncertainty& known = haveNominal ? nominal.uncertainty : params.uncertainty;
    report.cases = analysis::selfsensePriorCases(known);
    // What the record could tell if the wire's resistivities and pre-stress were unknown too.
    analysis::WireSpread spread{known.rho_rel_sd, known.sigma0_sd_MPa};
    if (ap.has("rho-sd")) spread.rho_rel_sd = rhoSd;
    if (ap.has("sigma0-sd-mpa")) spread.sigma0_sd_MPa = sigma0Sd;
    for (auto& c : analysis::wirePriorCases(known, spread)) report.cases.push_back(std::move(c));
    report.dev = haveNominal ? analysis::thetaBetween(nominal, params, system) : analysis::ThetaVec::Zero();

    if (ap.isSet("json")) printIdentifiabilityJson(report);
    else printIdentifiabilityTable(report);
    return kOk;
}

} // namespace sma::cli
