#include "estimators/manifold_smoother.h"

#include <Eigen/Cholesky>
#include <algorithm>

namespace sma::est {

namespace {
constexpr int N = ManifoldStepRecord::N;
using Vec = kf::Vec<N>;
using Mat = kf::Mat<N>;

// The displacement of step r at the smoothed state (xs, Ps).
void smoothOutput(const ManifoldStepRecord& r, const Vec& xs, const Mat& Ps, SmoothedStep& out) {
    const Eigen::LDLT<Mat> ldlt(r.PFilt);
    const Vec B = ldlt.solve(r.Pxd);  // Cov(x, delta) -> regression coefficients of delta on x
    out.delta_mm = r.delta_mm + B.dot(xs - r.xFilt);
    out.varDelta = std::max(0.0, r.varDelta + B.dot((Ps - r.PFilt) * B));
    out.x = xs;
    out.Pdiag = Ps.diagonal();
}
} // namespace

void ManifoldBackwardPass::smoothBlock(const std::vector<ManifoldStepRecord>& steps, std::vector<SmoothedStep>& out) {
    out.resize(steps.size());
    for (std::size_t i = steps.size(); i-- > 0;) {
        const ManifoldStepRecord& r = steps[i];
        const ManifoldStepRecord* next = i + 1 < steps.size() ? &steps[i + 1] : haveNext_ ? &next_ : nullptr;
        if (!r.valid) {
            haveNext_ = false;
            out[i].delta_mm = r.delta_mm;
            out[i].varDelta = r.varDelta;
            continue;
        }
        if (haveNext_ && next && next->valid && next->linked) {
            // G = C P^-^{-1}, from G^T = P^-^{-1} C^T (P^- symmetric).
            const Mat G = next->PPred.ldlt().solve(next->C.transpose()).transpose();
            const Vec x = r.xFilt + G * (xs_ - next->xPred);
            Mat P = r.PFilt + G * (Ps_ - next->PPred) * G.transpose();
            P = 0.5 * (P + P.transpose()).eval();
            xs_ = x;
            Ps_ = P;
        } else {
            xs_ = r.xFilt;
            Ps_ = r.PFilt;
        }
        haveNext_ = true;
        smoothOutput(r, xs_, Ps_, out[i]);
    }
    if (!steps.empty()) next_ = steps.front();  // the link of the next block's last step
}

std::vector<SmoothedStep> smoothManifoldSteps(const std::vector<ManifoldStepRecord>& steps) {
    std::vector<SmoothedStep> out;
    ManifoldBackwardPass pass;
    pass.smoothBlock(steps, out);
    return out;
}

} // namespace sma::est
