#pragma once
// The Rauch-Tung-Striebel backward pass of an unscented filter on the constitutive manifold
// (manifold_ukf.h), over the steps it recorded (ManifoldStepRecord): with G_k = C_{k+1}
// (P^-_{k+1})^-1 the smoothed state is x^s_k = x_k + G_k (x^s_{k+1} - x^-_{k+1}) and
// P^s_k = P_k + G_k (P^s_{k+1} - P^-_{k+1}) G_k^T (the unscented RTS smoother, Sarkka 2008,
// with C from the same sigma points as the filter's time update). The displacement is not a
// state - it is the manifold's output - so it is smoothed as the filter's output regressed on
// the state at that step: delta^s = delta + B (x^s - x), var^s = var + B (P^s - P) B^T with
// B = Cov(delta, x) P^-1 (the Gaussian conditional the filter's own cloud implies).
// Steps without a link (the first of a run, after a reset) or after a divergence start afresh.
#include <vector>

#include "estimators/manifold_ukf.h"

namespace sma::est {

struct SmoothedStep {
    double delta_mm = 0, varDelta = 0;
    kf::Vec<ManifoldStepRecord::N> x;     // smoothed state [T, ln a_h, ln a_c, dTtr, Rs, ln s_K]
    kf::Vec<ManifoldStepRecord::N> Pdiag;  // its variances
};

// The backward pass over a record handed in blocks, last block first: each call smooths the
// steps of one block given the smoothed belief of the block after it (kept from the previous
// call), so a whole record never has to be held at once (the smoother re-runs each block from
// a checkpoint of the filter: smoother_estimator.cpp). Blocks must be consecutive and non-empty.
class ManifoldBackwardPass {
public:
    // Smooths steps (the block just before the last one passed), out resized to steps.size().
    void smoothBlock(const std::vector<ManifoldStepRecord>& steps, std::vector<SmoothedStep>& out);

private:
    static constexpr int N = ManifoldStepRecord::N;
    kf::Vec<N> xs_ = kf::Vec<N>::Zero();  // the smoothed belief of the step after the next block
    kf::Mat<N> Ps_ = kf::Mat<N>::Zero();
    bool haveNext_ = false;               // xs_, Ps_ and next_ hold that step
    ManifoldStepRecord next_;             // that step's record (its prior and its link)
};

// The whole record at once (one block).
std::vector<SmoothedStep> smoothManifoldSteps(const std::vector<ManifoldStepRecord>& steps);

} // namespace sma::est
