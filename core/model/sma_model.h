#pragma once
// The coupled lumped model of a resistively heated SMA wire working against a bias
// system: constitutive law (Buravalla-Khandelwal rate form 2.6 / B.1), phase kinetics
// (phase_kinetics.h), heat balance (2.39-2.41, B.21-B.27), kinematics of the bias
// (bias_system.h) and resistance (3.42-3.45, 6.35-6.36).
//
// Derivation (consistent with docs/thesis-errata.md "Consistent equation set"; slips 6-8 fixed):
//   dsigma = D deps - eps_l D dxiS + g dxi + Theta dT,  g = (eps - eps_l xiS)(Dm - Da)   (B.1)
//   dxi = psi1 dsigma + psi2 dT,  dxiS = psi3 dsigma + psi4 dT                           (2.35-2.36)
//   deps = A1 dsigma, A1 = dPsi/dsigma (spring: -A/(Ks L0); beam: tabulated)              (3.22, 3.35)
//   => Xa dsigma = D A1 dsigma + Ya dT,  Xa = 1 - g psi1 + eps_l D psi3,
//                                        Ya = g psi2 - eps_l D psi4 + Theta               (B.6-B.7)
//   => F5 = dsigma/dT = Ya / (Xa - D A1)          (spring: Xa + D A/(Ks L0), slip 6; beam B.20)
//   heat: Vm Cv dT/dt = P + Vm lambda dxi/dt, P = V^2 R_w/(R_w+R_s)^2 - h A_surf (T - T_amb)
//   => dT/dt = P / (Vm (Cv - lambda (psi2 + psi1 F5))),  dsigma/dt = F5 dT/dt           (B.27, slip 8)
// The integrated form sigma = D(xi)(eps - eps_l xiS) + Theta (T - T0) + C has dC = 0 along
// every exact trajectory: invariantC() is the diagnostic for integrators and filters.
#include <cmath>
#include <memory>
#include <string>

#include "bias/bias_system.h"
#include "bias/linear_spring.h"
#include "bias/tabulated_curve.h"
#include "model/heat_transfer.h"
#include "model/material_params.h"
#include "model/phase_diagram.h"
#include "model/phase_kinetics.h"

namespace sma {

enum class SystemKind { Spring, Beam };
SystemKind parseSystemKind(const std::string& s);  // "spring" | "beam", throws std::invalid_argument
const char* toString(SystemKind k);

// Everything about the wire between two instants besides (T, sigma).
struct WireState {
    double T = 0, sigma = 0;          // °C, MPa
    double xi = 1, xiS = 0;           // martensite fractions after the last step
    PhaseMemory mem;                  // segment memory (2.6.2.2)
    Transformation status = Transformation::Passive;
};

// Departures of a wire from its nominal parameter set that estimators learn (the plant
// uses the identity). The transformation-temperature shift moves As, Af, Ms, Mf together,
// which is the same as the material seeing T - dTtr; segment memory is kept in that frame.
// A bias stiffness scale s maps sigma to sigma / s in the bias relations: for the spring
// Ks -> s Ks, for the beam EI -> s EI (the elastica depends on F / EI only).
struct ModelAdjust {
    double hScale = 1.0;      // multiplies h(T)
    double cvScale = 1.0;     // multiplies Cv
    double dTtr_C = 0.0;      // common shift of As, Af, Ms, Mf
    double Rseries_ohm = 0.0; // added to the set's series resistance
    double stiffScale = 1.0;  // bias stiffness scale
    // Shift of the initial pre-stress sigma0 (MPa). Only the manifold filter reads it (its C and
    // the displacement's zero: selfsense's pre-stress hypothesis P); the rates do not depend on it.
    double dSigma0_MPa = 0.0;
};

// The electrical side of the heat balance at a point: the wire's resistance, the Joule power
// it takes and the net power (Joule - convection), with the bias strain and its slope there.
// beginStep reports the ones it computed, so that the first rate evaluation at the same point
// need not repeat them (rates(..., known)).
struct PowerParts {
    double R_wire_ohm = 0, joule_W = 0, P_W = 0;
    double eps = 0, A1 = 0;  // strain and dstrain/dsigma (set by beginStep only)
};

// Right-hand side of the rate equations and the quantities around it.
struct ModelRates {
    double dT = 0, dsigma = 0;        // °C/s, MPa/s
    double P_W = 0;                   // net heating power (Joule - convection)
    double joule_W = 0;
    double R_wire_ohm = 0;
    double F5 = 0;                    // dsigma/dT on the path
    PhaseFractions phase;
};

class SmaModel {
public:
    SmaModel(const MaterialParams& params, SystemKind system);
    SmaModel(const MaterialParams& params, std::unique_ptr<BiasSystem> bias);
    SmaModel(const SmaModel& o);
    SmaModel& operator=(const SmaModel& o);
    SmaModel(SmaModel&&) noexcept = default;
    SmaModel& operator=(SmaModel&&) noexcept = default;

    // Initial state of the parameter set (the system's override if it has one).
    WireState initialState() const;

    // Rates at (T, sigma) for a frozen status and memory (one RK stage). V is the voltage
    // across the wire terminals (it includes R_series when the set has one).
    // known (optional): the PowerParts of this same point, status, memory and V as beginStep
    // reported them; the values are then taken instead of computed (they are the same numbers).
    ModelRates rates(double T, double sigma, Transformation status, const PhaseMemory& mem, double V,
                     const ModelAdjust& adj = {}, const PowerParts* known = nullptr) const;

    // Start of a step (2.7.2 / 6.2.1): classify the zone from the current point and the sign
    // of the net power, and reset the memory to the current state when the status changes
    // and at every passive step. start (optional) receives the power parts it computed and
    // returns true when they are exactly what rates() would compute at the resulting state with
    // the same V (the new status is passive, so the resistivity is the memory's, and the strain
    // comes from the same evaluation); false otherwise (*start is then not to be used).
    bool beginStep(WireState& s, double V, const ModelAdjust& adj = {}, PowerParts* start = nullptr) const;
    // After (T, sigma) moved: the fractions from the closed forms with the segment memory.
    void commitFractions(WireState& s, const ModelAdjust& adj = {}) const;
    PhaseFractions fractions(double T, double sigma, Transformation status, const PhaseMemory& mem,
                             const ModelAdjust& adj = {}) const {
        return kinetics_.evaluate(status, mem, T - adj.dTtr_C, sigma);
    }

    // Ω mm. Inline with wireResistance (below): the filters call them several times per sigma point.
    double resistivity(double xi, Transformation status, const PhaseMemory& j) const {
        const auto& m = p_.material;
        if (p_.resistivity == ResistivityModel::Mixture) return m.rhoM * xi + m.rhoA * (1.0 - xi);  // 3.43
        // Modified model (6.35-6.36), anchored at the segment's base point so it is continuous:
        // cooling rises exponentially from rho_j towards rhoM, heating falls linearly to rhoA.
        if (status == Transformation::Forward) {
            const double span = 1.0 - j.xi_j;
            if (span <= 1e-12) return j.rho_j;
            return m.rhoM - (m.rhoM - j.rho_j) * std::exp(-4.0 * (xi - j.xi_j) / span);  // 6.35
        }
        if (status == Transformation::Reverse) {
            if (j.xi_j <= 1e-12) return m.rhoA;
            return m.rhoA + (j.rho_j - m.rhoA) * xi / j.xi_j;  // 6.36 (linear in xi)
        }
        return j.rho_j;
    }
    // T stays in the signature: the resistivity (3.42) has no temperature term, R(T) enters
    // only through xi, but callers pass the whole state so a thermal coefficient needs no
    // change of theirs.
    double wireResistance(double /*T*/, double sigma, double xi, Transformation status, const PhaseMemory& mem,
                          const ModelAdjust& adj = {}) const {
        // R = rho L / A with L = L0 (1 + eps(sigma)); the area change is neglected (3.42-3.45).
        return resistivity(xi, status, mem) * Lu_ * (1.0 + strain(sigma, adj)) / A_;
    }
    // What a divider across the wire terminals measures: wire + series resistance.
    double measuredResistance(const WireState& s, const ModelAdjust& adj = {}) const;
    double measuredResistanceAt(double T, double sigma, Transformation status, const PhaseMemory& mem,
                                const ModelAdjust& adj = {}) const;
    // Net heating power at the current state, W.
    double netPower(double T, double R_wire, double V, const ModelAdjust& adj = {}) const;

    double invariantC(double T, double sigma, double xi, double xiS, const ModelAdjust& adj = {}) const;
    bool biasIsLinear() const { return linear_; }
    // The bias curves under the stiffness scale. An affine bias (the spring) is evaluated here,
    // from its two coefficients (the same arithmetic as LinearSpring, so the same values), and a
    // tabulated one (the beam) from its tables, inline (the same code as CantileverBeam's); the
    // virtual calls serve any other.
    double strain(double sigma, const ModelAdjust& adj = {}) const {
        const double x = sigma / adj.stiffScale;
        if (linear_) return linEps0_ + linSlope_ * x;
        return strainCurve_ ? (*strainCurve_)(x) : bias_->strain(x);
    }
    double dStrain(double sigma, const ModelAdjust& adj = {}) const {
        double A1;
        strainWithSlope(sigma, adj, A1);
        return A1;
    }
    // strain(sigma, adj) with dStrain(sigma, adj) in A1, in one bias lookup.
    double strainWithSlope(double sigma, const ModelAdjust& adj, double& A1) const {
        const double x = sigma / adj.stiffScale;
        double eps;
        if (linear_) {
            A1 = linSlope_;
            eps = linEps0_ + linSlope_ * x;
        } else {
            eps = strainCurve_ ? (*strainCurve_)(x, A1) : bias_->strainWithSlope(x, A1);
        }
        A1 /= adj.stiffScale;
        return eps;
    }
    // Bound on |d2 strain / d sigma2| over [lo, hi] (per MPa^2) under the stiffness scale.
    double strainCurvatureBound(double lo, double hi, const ModelAdjust& adj = {}) const {
        if (linear_) return 0.0;
        const double k = adj.stiffScale;
        return (strainCurve_ ? strainCurve_->curvatureBound(lo / k, hi / k) : bias_->strainCurvatureBound(lo / k, hi / k)) /
               (k * k);
    }
    double displacementAbs(double sigma, const ModelAdjust& adj = {}) const {
        const double x = sigma / adj.stiffScale;
        if (spring_) return spring_->displacement_mm(x);  // final class: inline, no virtual call
        return tipCurve_ ? (*tipCurve_)(x) : bias_->displacement_mm(x);
    }
    double dDisplacement(double sigma, const ModelAdjust& adj = {}) const {
        const double x = sigma / adj.stiffScale;
        double d;
        if (tipCurve_)
            (*tipCurve_)(x, d);
        else
            d = bias_->dDisplacementDSigma(x);
        return d / adj.stiffScale;
    }
    double seriesResistance(const ModelAdjust& adj = {}) const { return p_.R_series_ohm + adj.Rseries_ohm; }

    const MaterialParams& params() const { return p_; }
    const SmaMaterial& material() const { return p_.material; }
    const BiasSystem& bias() const { return *bias_; }
    const PhaseDiagram& diagram() const { return diagram_; }
    const PhaseKinetics& kinetics() const { return kinetics_; }
    const HeatTransfer& heat() const { return heat_; }
    double area_mm2() const { return A_; }
    double surface_mm2() const { return Asurf_; }
    double volume_mm3() const { return Vm_; }

private:
    // Convective loss at T for this Joule power (which picks the beam's heating/cooling blend).
    double convectionLoss_W(double T, double joule_W, const ModelAdjust& adj) const;
    // R_wire, the Joule power and the net power at T for the wire resistance Rw and voltage V:
    // the one arithmetic netPower, beginStep and rates share (so their values agree exactly).
    PowerParts powerParts(double T, double Rw, double V, const ModelAdjust& adj) const;
    void init();
    MaterialParams p_;
    std::unique_ptr<BiasSystem> bias_;
    PhaseDiagram diagram_;
    PhaseKinetics kinetics_;
    HeatTransfer heat_;
    InitialState init_;
    double A_ = 0, Asurf_ = 0, Vm_ = 0, Lu_ = 0;
    // bias_->isLinear(): strain = linEps0_ + linSlope_ sigma (at stiffness scale 1).
    bool linear_ = false;
    double linEps0_ = 0, linSlope_ = 0;
    // bias_->strainCurve() / displacementCurve(): owned by bias_ (they move with it; a copy
    // takes its clone's).
    const TabulatedCurve* strainCurve_ = nullptr;
    const TabulatedCurve* tipCurve_ = nullptr;
    // bias_ when it is a LinearSpring (owned by bias_, like the curves): its displacement inline.
    const LinearSpring* spring_ = nullptr;
};

std::unique_ptr<BiasSystem> makeBiasSystem(const MaterialParams& p, SystemKind k);

} // namespace sma
