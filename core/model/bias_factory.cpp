// The bias element a parameter set describes. In model/, not bias/: it reads MaterialParams,
// and bias/ stays below model/ (model includes bias, never the reverse).
#include <numbers>
#include <stdexcept>

#include "bias/cantilever_beam.h"
#include "bias/linear_spring.h"
#include "model/sma_model.h"

namespace sma {

std::unique_ptr<BiasSystem> makeBiasSystem(const MaterialParams& p, SystemKind k) {
    const double A = std::numbers::pi * p.d_mm * p.d_mm / 4.0;
    switch (k) {
    case SystemKind::Spring:
        return std::make_unique<LinearSpring>(p.spring.Ks_N_per_mm, p.spring.L0_mm, A, p.material.eps0);
    case SystemKind::Beam:
        // Large-deflection elastica of the offset-wire cantilever, tabulated once (3.28-3.41).
        return std::make_unique<CantileverBeam>(p.beam.geometry, p.d_mm, p.material.eps0);
    }
    return nullptr;
}

} // namespace sma
