#pragma once
// Convective heat-transfer coefficient h(T) of the heat balance 2.39, W/(mm^2 K).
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
    // dh/dT, for analytic Jacobians.
    double dh_dT(double T, bool heating) const {
        const double dT = T - Tamb_;
        switch (c_.model) {
        case ConvectionModel::QuadraticT: return c_.scale * 2.0 * c_.h1 * T;
        case ConvectionModel::LinearAlpha: return c_.scale * c_.h0 * c_.alpha1;
        case ConvectionModel::HeatingCooling: {
            const QuadraticH& q = heating ? c_.heating : c_.cooling;
            return c_.scale * (q.b0 + 2.0 * q.c0 * dT);
        }
        }
        return 0.0;
    }
    // The thesis (4.4.4, [92]) uses one set while heating and another while cooling but does
    // not say how to tell them apart. Here the wire is "heating" when the Joule power beats
    // the loss computed with the cooling set: with h_heat > h_cool (Table 4.1) this keeps the
    // heating set at the hot steady state and switches without chattering. hScale is a scale
    // on h applied outside this object (an estimator's learned a_h): the switch must see the
    // same loss the heat balance uses, or a wire whose h was learned as x1.3 would keep the
    // heating set (h_heat > h_cool) for part of its cooling and cool too fast.
    bool isHeating(double T, double joule_W, double Asurf_mm2, double hScale = 1.0) const {
        if (c_.model != ConvectionModel::HeatingCooling) return true;
        return joule_W > hScale * h(T, false) * Asurf_mm2 * (T - Tamb_);
    }
    double ambient() const { return Tamb_; }
    const ConvectionParams& params() const { return c_; }

private:
    ConvectionParams c_;
    double Tamb_;
};

} // namespace sma
