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

std::vector<SmoothedStep> smoothManifoldSteps(const std::vector<ManifoldStepRecord>& steps) {
    std::vector<SmoothedStep> out(steps.size());
    if (steps.empty()) return out;
    Vec xs = Vec::Zero();
    Mat Ps = Mat::Zero();
    bool haveNext = false;  // xs, Ps hold step k+1's smoothed belief
    for (std::size_t i = steps.size(); i-- > 0;) {
        const ManifoldStepRecord& r = steps[i];
        if (!r.valid) {
            haveNext = false;
            out[i].delta_mm = r.delta_mm;
            out[i].varDelta = r.varDelta;
            continue;
        }
        const ManifoldStepRecord* next = i + 1 < steps.size() ? &steps[i + 1] : nullptr;
        if (haveNext && next && next->valid && next->linked) {
            // G = C P^-^{-1}, from G^T = P^-^{-1} C^T (P^- symmetric).
            const Mat G = next->PPred.ldlt().solve(next->C.transpose()).transpose();
            const Vec x = r.xFilt + G * (xs - next->xPred);
            Mat P = r.PFilt + G * (Ps - next->PPred) * G.transpose();
            P = 0.5 * (P + P.transpose()).eval();
            xs = x;
            Ps = P;
        } else {
            xs = r.xFilt;
            Ps = r.PFilt;
        }
        haveNext = true;
        smoothOutput(r, xs, Ps, out[i]);
    }
    return out;
}

} // namespace sma::est
