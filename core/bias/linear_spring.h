#pragma once
// Linear spring bias (thesis 3.5.1.1, Eqs. 3.19-3.23, B.8-B.10):
//   delta = sigma A / Ks                      (3.19, force balance)
//   eps   = eps0 - sigma A / (Ks L0)          (3.21; eps0 is the strain at zero load, slip 18)
// L0 is the unstretched wire length (3.20), so R uses L0 (1 + eps) (3.44) directly.
#include "bias/bias_system.h"

namespace sma {

class LinearSpring final : public BiasSystem {
public:
    LinearSpring(double Ks_N_per_mm, double L0_mm, double wireArea_mm2, double eps0)
        : Ks_(Ks_N_per_mm), L0_(L0_mm), A_(wireArea_mm2), eps0_(eps0), k_(wireArea_mm2 / (Ks_N_per_mm * L0_mm)) {}

    std::string name() const override { return "spring"; }
    double strain(double sigma) const override { return eps0_ - k_ * sigma; }
    double dStrainDSigma(double) const override { return -k_; }  // -A/(Ks L0), 3.22
    double strainWithSlope(double sigma, double& dStrain) const override {
        dStrain = -k_;
        return eps0_ - k_ * sigma;
    }
    double strainCurvatureBound(double, double) const override { return 0.0; }
    double displacement_mm(double sigma) const override { return sigma * A_ / Ks_; }
    double dDisplacementDSigma(double) const override { return A_ / Ks_; }
    bool isLinear() const override { return true; }
    double wireLength_mm() const override { return L0_; }
    double unstretchedLength_mm() const override { return L0_; }
    std::unique_ptr<BiasSystem> clone() const override { return std::make_unique<LinearSpring>(*this); }

    double compliance() const { return k_; }  // A/(Ks L0), per MPa

private:
    double Ks_, L0_, A_, eps0_, k_;
};

} // namespace sma
