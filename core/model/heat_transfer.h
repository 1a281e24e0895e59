#pragma once
// Convective heat-transfer coefficient h(T) of the heat balance 2.39, W/(mm^2 K).
#include <algorithm>

#include "model/material_params.h"

namespace sma {

class HeatTransfer {
public:
    HeatTransfer(const ConvectionParams& c, double T_amb_C) : c_(c), Tamb_(T_amb_C) {}

    // heating selects the heating quadratic of the HeatingCooling model (4.3, Table 4.1);
    // other models ignore it.
    double h(double T, bool heating) const {
        const double dT = T - Tamb_;
        switch (c_.model) {
        case ConvectionModel::QuadraticT: return c_.scale * (c_.h0 + c_.h1 * T * T);          // 2.41
        case ConvectionModel::LinearAlpha: return c_.scale * c_.h0 * (1.0 + c_.alpha1 * dT);  // 6.33
        case ConvectionModel::HeatingCooling: {
            const QuadraticH& q = heating ? c_.heating : c_.cooling;
            return c_.scale * (q.a0 + q.b0 * dT + q.c0 * dT * dT);                             // 4.3
        }
        }
        return 0.0;
    }
    // The thesis (4.4.4, [92]) uses one set while heating and another while cooling but does
    // not say how to tell them apart. The weight of the heating set follows the relative
    // surplus of the Joule power over the loss computed with the cooling set,
    //     s = joule / (h_cool A_surf (T - T_amb)) - 1,
    // rising smoothly (C1) from 0 at s = -g/2 to 1 at s = +g/2, g = h_heat / h_cool - 1 (the
    // sets' relative gap: for Table 4.1 26 % at ambient, 5 % at 140 °C above it, 1.5 % at 230 °C).
    // Why a blend and why that width:
    //  * a hard switch at s = 0 is a discontinuity of the rates exactly where a wire cooling
    //    onto a lower hold sits (the cooling set's steady state is s = 0): the finite-difference
    //    Jacobians of the thesis EKFs blew up there (ekf-aug's P_T 30 -> 9e13 on the beam);
    //  * centred on s = 0 and narrower than g, the blend keeps the hard switch's behaviour:
    //    cooling is on the cooling set, and the only steady state under power is the heating
    //    set's (s = g, weight 1), without chattering.
    // hScale is a scale on h applied outside this object (an estimator's learned a_h); it scales
    // both sets, so the switch sees the same loss the heat balance uses. Non-HeatingCooling
    // models: 1.
    double heatingWeight(double T, double joule_W, double Asurf_mm2, double hScale = 1.0) const {
        if (c_.model != ConvectionModel::HeatingCooling) return 1.0;
        return blend(h(T, false), h(T, true), T, joule_W, Asurf_mm2, hScale);
    }
    // The coefficient the heat balance uses at T with this Joule power (without hScale).
    double hEffective(double T, double joule_W, double Asurf_mm2, double hScale = 1.0) const {
        if (c_.model != ConvectionModel::HeatingCooling) return h(T, true);
        const double hCool = h(T, false), hHeat = h(T, true);
        return hCool + blend(hCool, hHeat, T, joule_W, Asurf_mm2, hScale) * (hHeat - hCool);
    }
    double ambient() const { return Tamb_; }
    const ConvectionParams& params() const { return c_; }

private:
    // heatingWeight from the two sets' coefficients at T.
    double blend(double hCool, double hHeat, double T, double joule_W, double Asurf_mm2, double hScale) const {
        const double lossCool = hScale * hCool * Asurf_mm2 * (T - Tamb_);
        if (!(lossCool > 0.0)) return joule_W >= lossCool ? 1.0 : 0.0;  // at or below ambient
        const double gap = hHeat / hCool - 1.0;
        const double halfWidth = gap > 2.0 * kMinHalfWidth ? 0.5 * gap : kMinHalfWidth;
        const double u = std::clamp((joule_W / lossCool - 1.0 + halfWidth) / (2.0 * halfWidth), 0.0, 1.0);
        return u * u * (3.0 - 2.0 * u);
    }
    // Half-width of the blend when the sets are (nearly) equal or the heating set is the lower.
    static constexpr double kMinHalfWidth = 0.005;
    ConvectionParams c_;
    double Tamb_;
};

} // namespace sma
