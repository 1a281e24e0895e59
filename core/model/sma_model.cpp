#include "model/sma_model.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sma {

SystemKind parseSystemKind(const std::string& s) {
    if (s == "spring") return SystemKind::Spring;
    if (s == "beam") return SystemKind::Beam;
    throw std::invalid_argument("unknown bias system '" + s + "' (expected spring or beam)");
}

const char* toString(SystemKind k) { return k == SystemKind::Spring ? "spring" : "beam"; }

namespace {
ConvectionParams convectionFor(const MaterialParams& p, const std::string& system) {
    if (system == "beam" && p.beam.convection) return *p.beam.convection;
    return p.convection;
}
InitialState initialFor(const MaterialParams& p, const std::string& system) {
    if (system == "beam" && p.beam.initial) return *p.beam.initial;
    return p.initial;
}
} // namespace

SmaModel::SmaModel(const MaterialParams& params, SystemKind system)
    : SmaModel(params, makeBiasSystem(params, system)) {}

SmaModel::SmaModel(const MaterialParams& params, std::unique_ptr<BiasSystem> bias)
    : p_(params), bias_(std::move(bias)), diagram_(params.material), kinetics_(params.material),
      heat_(convectionFor(params, bias_->name()), params.T_amb_C), init_(initialFor(params, bias_->name())) {
    init();
}

SmaModel::SmaModel(const SmaModel& o)
    : p_(o.p_), bias_(o.bias_->clone()), diagram_(o.diagram_), kinetics_(o.kinetics_), heat_(o.heat_),
      init_(o.init_), A_(o.A_), Asurf_(o.Asurf_), Vm_(o.Vm_), Lu_(o.Lu_), linear_(o.linear_), linEps0_(o.linEps0_),
      linSlope_(o.linSlope_), strainCurve_(bias_->strainCurve()), tipCurve_(bias_->displacementCurve()),
      spring_(dynamic_cast<const LinearSpring*>(bias_.get())) {}

SmaModel& SmaModel::operator=(const SmaModel& o) {
    if (this != &o) {
        SmaModel tmp(o);
        *this = std::move(tmp);
    }
    return *this;
}

void SmaModel::init() {
    const double d = p_.d_mm;
    A_ = std::numbers::pi * d * d / 4.0;
    const double L = bias_->wireLength_mm();
    Asurf_ = std::numbers::pi * d * L;  // lateral surface of the lumped wire (2.39)
    Vm_ = A_ * L;
    Lu_ = bias_->unstretchedLength_mm();
    linear_ = bias_->isLinear();
    linEps0_ = linear_ ? bias_->strain(0.0) : 0.0;
    linSlope_ = linear_ ? bias_->dStrainDSigma(0.0) : 0.0;
    strainCurve_ = bias_->strainCurve();
    tipCurve_ = bias_->displacementCurve();
    spring_ = dynamic_cast<const LinearSpring*>(bias_.get());
}

WireState SmaModel::initialState() const {
    WireState s;
    s.T = init_.T0;
    s.sigma = init_.sigma0;
    s.xi = init_.xi0;
    s.xiS = init_.xiS0;
    s.status = Transformation::Passive;
    s.mem = PhaseMemory{s.sigma, s.T, s.xi, s.xiS, 0.0};
    s.mem.rho_j = p_.material.rhoM * s.xi + p_.material.rhoA * (1.0 - s.xi);
    return s;
}

inline double SmaModel::convectionLoss_W(double T, double joule_W, const ModelAdjust& adj) const {
    return adj.hScale * heat_.hEffective(T, joule_W, Asurf_, adj.hScale) * Asurf_ * (T - heat_.ambient());  // 2.39
}

inline PowerParts SmaModel::powerParts(double T, double Rw, double V, const ModelAdjust& adj) const {
    PowerParts p;
    p.R_wire_ohm = Rw;
    const double Rt = Rw + seriesResistance(adj);
    p.joule_W = V * V * Rw / (Rt * Rt);  // only the wire's share heats the wire
    p.P_W = p.joule_W - convectionLoss_W(T, p.joule_W, adj);
    return p;
}

double SmaModel::netPower(double T, double Rw, double V, const ModelAdjust& adj) const {
    return powerParts(T, Rw, V, adj).P_W;
}

ModelRates SmaModel::rates(double T, double sigma, Transformation status, const PhaseMemory& mem, double V,
                           const ModelAdjust& adj, const PowerParts* known) const {
    const auto& m = p_.material;
    ModelRates r;
    r.phase = kinetics_.evaluate(status, mem, T - adj.dTtr_C, sigma);
    const PhaseFractions& f = r.phase;
    double A1 = known ? known->A1 : 0.0;
    const double eps = known ? known->eps : strainWithSlope(sigma, adj, A1);
    const double D = m.Dm * f.xi + m.Da * (1.0 - f.xi);          // 2.3
    const double g = (eps - m.eps_l * f.xiS) * (m.Dm - m.Da);
    const double Xa = 1.0 - g * f.psi1 + m.eps_l * D * f.psi3;   // B.7
    const double Ya = g * f.psi2 - m.eps_l * D * f.psi4 + m.Theta;
    double den = Xa - D * A1;                                    // B.13 / B.20 (slip 6)
    if (std::abs(den) < 1e-12) den = den < 0 ? -1e-12 : 1e-12;
    r.F5 = Ya / den;
    const PowerParts pw = known ? *known : powerParts(T, resistivity(f.xi, status, mem) * Lu_ * (1.0 + eps) / A_, V, adj);
    r.R_wire_ohm = pw.R_wire_ohm;
    r.joule_W = pw.joule_W;
    r.P_W = pw.P_W;
    const double Cv = (m.Cvm * f.xi + m.Cva * (1.0 - f.xi)) * p_.cvScale * adj.cvScale;  // 2.40, 6.34
    double cap = Vm_ * (Cv - m.lambda * (f.psi2 + f.psi1 * r.F5));        // B.27 (slip 8)
    // The effective capacity is positive in every zone for physical parameters; a tiny floor
    // keeps an absurd parameter set from dividing by zero.
    const double capFloor = 1e-3 * Vm_ * Cv;
    if (cap < capFloor) cap = capFloor;
    r.dT = r.P_W / cap;
    r.dsigma = r.F5 * r.dT;
    return r;
}

bool SmaModel::beginStep(WireState& s, double V, const ModelAdjust& adj, PowerParts* start) const {
    const PhaseMemory& mem = s.mem;
    const double rho = resistivity(s.xi, s.status, mem);
    // With a linear or tabulated bias strain() is strainWithSlope()'s value (the same code), so the
    // slope comes along for rates(); another bias keeps strain() (its two may differ in rounding).
    const bool sameStrain = linear_ || strainCurve_;
    double A1 = 0.0;
    const double eps = sameStrain ? strainWithSlope(s.sigma, adj, A1) : strain(s.sigma, adj);
    PowerParts pw = powerParts(s.T, rho * Lu_ * (1.0 + eps) / A_, V, adj);
    pw.eps = eps;
    pw.A1 = A1;
    const double Tm = s.T - adj.dTtr_C;  // the temperature the (shifted) material sees
    const Transformation next = diagram_.classify(Tm, s.sigma, pw.P_W);
    if (next != s.status || next == Transformation::Passive) {
        // Memory update (2.7.2 (c), 6.2.1 case 3): the new segment starts here.
        s.mem = PhaseMemory{s.sigma, Tm, s.xi, s.xiS, rho};
    }
    s.status = next;
    if (start) *start = pw;
    // Passive, rates() takes the memory's resistivity (rho, just stored) and the fractions xi, xiS,
    // at this sigma: its strain and slope are eps and A1.
    return next == Transformation::Passive && sameStrain;
}

void SmaModel::commitFractions(WireState& s, const ModelAdjust& adj) const {
    const PhaseFractions f = kinetics_.evaluate(s.status, s.mem, s.T - adj.dTtr_C, s.sigma);
    s.xi = f.xi;
    s.xiS = f.xiS;
}

double SmaModel::measuredResistanceAt(double T, double sigma, Transformation status, const PhaseMemory& mem,
                                      const ModelAdjust& adj) const {
    const PhaseFractions f = kinetics_.evaluate(status, mem, T - adj.dTtr_C, sigma);
    return wireResistance(T, sigma, f.xi, status, mem, adj) + seriesResistance(adj);
}

double SmaModel::measuredResistance(const WireState& s, const ModelAdjust& adj) const {
    return wireResistance(s.T, s.sigma, s.xi, s.status, s.mem, adj) + seriesResistance(adj);
}

double SmaModel::invariantC(double T, double sigma, double xi, double xiS, const ModelAdjust& adj) const {
    const auto& m = p_.material;
    const double D = m.Dm * xi + m.Da * (1.0 - xi);
    return sigma - D * (strain(sigma, adj) - m.eps_l * xiS) - m.Theta * (T - init_.T0);
}

} // namespace sma
