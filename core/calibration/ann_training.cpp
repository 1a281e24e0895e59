#include "calibration/ann_training.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "estimators/ann_estimator.h"

namespace sma::cal {

using est::AnnNetwork;
constexpr int kW = AnnNetwork::kWeights;
using WeightVec = Eigen::Matrix<double, kW, 1>;

namespace {

// Uniform in [0, 1) from the 53 high bits: the same numbers on every platform for a seed
// (std::uniform_real_distribution is implementation-defined).
class Uniform {
public:
    explicit Uniform(long long seed) : rng_(static_cast<std::uint64_t>(seed)) {}
    double operator()() { return double(rng_() >> 11) * 0x1.0p-53; }
    double in(double lo, double hi) { return lo + (hi - lo) * (*this)(); }
    std::size_t below(std::size_t n) { return std::min(n - 1, static_cast<std::size_t>((*this)() * double(n))); }

private:
    std::mt19937_64 rng_;
};

// Inputs and targets of one share of the samples, normalised.
struct Share {
    Eigen::Matrix<double, Eigen::Dynamic, AnnNetwork::kInputs> U;
    Eigen::VectorXd Y;
};

void appendRecording(const AnnTrainingInput& r, const AnnTrainingOptions& o, AnnDataset& d) {
    if (r.laser.size() != r.input.t.size())
        throw std::invalid_argument(r.source + ": no delta_meas_mm column (the ANN learns the laser's displacement)");
    std::unique_ptr<est::Estimator> base;
    if (o.kind == est::AnnKind::Ekf) base = est::makeEstimator(o.baseFilter, o.params, o.system, o.settings);
    est::AnnFeatures features(o.kind, o.derivativeTau_s);
    est::Estimate none;
    const auto& in = r.input;
    for (std::size_t k = 0; k < in.t.size(); ++k) {
        est::Sample s{in.t[k], in.V[k], in.R[k]};
        if (!r.Rvar.empty()) s.R_var_ohm2 = r.Rvar[k];
        const est::Estimate& e = base ? base->step(s) : none;
        const AnnNetwork::Input x = features.next(s, e);
        const double y = r.laser[k];
        if (!std::isfinite(y) || !x.allFinite() || (base && e.diverged)) continue;
        d.x.push_back(x);
        d.y.push_back(y);
    }
}

// Nguyen-Widrow (the toolbox's initnw) for inputs in [-1, 1]: each hidden neuron's weight row
// of length 0.7 H^(1/n), biases spread over the same range, so the neurons' active regions
// tile the input box.
void initialise(AnnNetwork& net, Uniform& u) {
    const double beta = 0.7 * std::pow(double(AnnNetwork::kHidden), 1.0 / AnnNetwork::kInputs);
    for (int i = 0; i < AnnNetwork::kHidden; ++i) {
        Eigen::Matrix<double, 1, AnnNetwork::kInputs> row;
        for (int j = 0; j < AnnNetwork::kInputs; ++j) row(j) = u.in(-1, 1);
        net.W1.row(i) = beta * row / std::max(1e-12, row.norm());
        net.b1(i) = beta * u.in(-1, 1);
        net.W2(i) = u.in(-0.5, 0.5);
    }
    net.b2 = 0;
}

// Residuals e = y - f(u) of a share, and (when J is given) the Jacobian df/dw.
void residuals(const AnnNetwork& net, const Share& s, Eigen::VectorXd& e, Eigen::MatrixXd* J) {
    const Eigen::Index n = s.Y.size();
    e.resize(n);
    if (J) J->resize(n, kW);
    constexpr int H = AnnNetwork::kHidden, I = AnnNetwork::kInputs;
    for (Eigen::Index k = 0; k < n; ++k) {
        const AnnNetwork::Input u = s.U.row(k).transpose();
        const Eigen::Matrix<double, H, 1> a = (net.W1 * u + net.b1).array().tanh();
        e(k) = s.Y(k) - (net.W2.dot(a) + net.b2);
        if (!J) continue;
        for (int i = 0; i < H; ++i) {
            const double g = net.W2(i) * (1.0 - a(i) * a(i));
            for (int j = 0; j < I; ++j) (*J)(k, i * I + j) = g * u(j);
            (*J)(k, H * I + i) = g;
            (*J)(k, H * I + H + i) = a(i);
        }
        (*J)(k, kW - 1) = 1.0;
    }
}

double meanSquare(const AnnNetwork& net, const Share& s) {
    Eigen::VectorXd e;
    residuals(net, s, e, nullptr);
    return s.Y.size() ? e.squaredNorm() / double(s.Y.size()) : 0.0;
}

// The three shares of the dataset (random, as the toolbox's dividerand), normalised.
void divide(const AnnDataset& d, const AnnNetwork& net, const AnnTrainingOptions& o, Uniform& u, Share out[3]) {
    std::vector<std::size_t> idx(d.y.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    for (std::size_t i = idx.size(); i > 1; --i) std::swap(idx[i - 1], idx[u.below(i)]);  // Fisher-Yates
    const std::size_t n = idx.size();
    const std::size_t nVal = std::size_t(std::lround(o.validationShare * double(n)));
    const std::size_t nTest = std::size_t(std::lround(o.testShare * double(n)));
    const std::size_t counts[3] = {n - nVal - nTest, nVal, nTest};
    std::size_t at = 0;
    for (int s = 0; s < 3; ++s) {
        out[s].U.resize(Eigen::Index(counts[s]), AnnNetwork::kInputs);
        out[s].Y.resize(Eigen::Index(counts[s]));
        for (std::size_t k = 0; k < counts[s]; ++k, ++at) {
            const std::size_t i = idx[at];
            out[s].U.row(Eigen::Index(k)) = net.normalise(d.x[i]).transpose();
            out[s].Y(Eigen::Index(k)) = 2.0 * (d.y[i] - net.outMin) / (net.outMax - net.outMin) - 1.0;
        }
    }
}

void fitNormalisation(const AnnDataset& d, AnnNetwork& net) {
    net.inMin.setConstant(std::numeric_limits<double>::infinity());
    net.inMax.setConstant(-std::numeric_limits<double>::infinity());
    net.outMin = std::numeric_limits<double>::infinity();
    net.outMax = -net.outMin;
    for (std::size_t k = 0; k < d.y.size(); ++k) {
        net.inMin = net.inMin.cwiseMin(d.x[k]);
        net.inMax = net.inMax.cwiseMax(d.x[k]);
        net.outMin = std::min(net.outMin, d.y[k]);
        net.outMax = std::max(net.outMax, d.y[k]);
    }
    if (!(net.outMax > net.outMin)) throw std::invalid_argument("the laser displacement never changes: nothing to learn");
}

// Evenly thinned to at most max samples (every k-th).
void thin(AnnDataset& d, std::size_t max) {
    if (d.y.size() <= max || max == 0) return;
    const double stride = double(d.y.size()) / double(max);
    AnnDataset t;
    for (std::size_t i = 0; i < max; ++i) {
        const std::size_t k = std::min(d.y.size() - 1, static_cast<std::size_t>(double(i) * stride));
        t.x.push_back(d.x[k]);
        t.y.push_back(d.y[k]);
    }
    d = std::move(t);
}

} // namespace

AnnTrainingInput annTrainingInput(const Recording& rec) {
    AnnTrainingInput r;
    r.source = rec.source;
    r.input = est::estimationInput(rec);
    const std::vector<double>* laser = rec.column("delta_meas_mm");
    if (!laser)
        throw std::invalid_argument(rec.source + ": no delta_meas_mm column (the ANN learns the laser's displacement)");
    r.laser = *laser;
    if (r.input.Rvar) r.Rvar = *r.input.Rvar;
    r.input.deltaMeas = r.input.deltaTrue = r.input.Rvar = nullptr;
    return r;
}

AnnDataset annDataset(const std::vector<AnnTrainingInput>& inputs, const AnnTrainingOptions& o) {
    if (inputs.empty()) throw std::invalid_argument("calibrate ann: no training recording");
    AnnDataset d;
    for (const auto& r : inputs) appendRecording(r, o, d);
    if (d.y.size() < 100)
        throw std::invalid_argument("the training recordings have " + std::to_string(d.y.size()) +
                                    " usable samples (finite laser and inputs); at least 100 are needed");
    return d;
}

namespace {

struct LmState {
    double mu = 1e-3;
    double trainMse = 0;
};

// One epoch of Levenberg-Marquardt: (J'J + mu I) dw = J'e, mu raised x10 until the error
// falls (or mu passes 1e10). Returns false when no step helps.
bool lmEpoch(AnnNetwork& net, const Share& train, LmState& st, double& gradNorm) {
    Eigen::VectorXd e;
    Eigen::MatrixXd J;
    residuals(net, train, e, &J);
    const Eigen::Matrix<double, kW, kW> JtJ = J.transpose() * J;
    const WeightVec g = J.transpose() * e;
    gradNorm = g.norm() / std::max<double>(1.0, double(train.Y.size()));
    const WeightVec w0 = net.weights();
    while (st.mu <= 1e10) {
        Eigen::Matrix<double, kW, kW> A = JtJ;
        A.diagonal().array() += st.mu;
        const WeightVec dw = A.ldlt().solve(g);
        net.setWeights(w0 + dw);
        const double mse = meanSquare(net, train);
        if (std::isfinite(mse) && mse < st.trainMse) {
            st.trainMse = mse;
            st.mu = std::max(1e-20, st.mu * 0.1);
            return true;
        }
        st.mu *= 10.0;
    }
    net.setWeights(w0);
    st.trainMse = meanSquare(net, train);
    return false;
}

} // namespace

AnnTrainingResult trainAnn(const std::vector<AnnTrainingInput>& inputs, const AnnTrainingOptions& o,
                           const CalibrationControl& control) {
    const auto t0 = std::chrono::steady_clock::now();
    AnnDataset d = annDataset(inputs, o);
    thin(d, o.maxSamples);
    AnnTrainingResult r;
    AnnNetwork& net = r.net;
    net.kind = o.kind;
    net.baseFilter = o.kind == est::AnnKind::Ekf ? o.baseFilter : "";
    net.derivativeTau_s = o.derivativeTau_s;
    net.seed = o.seed;
    for (const auto& in : inputs) net.trainedOn.push_back(in.source);
    fitNormalisation(d, net);
    Uniform u(o.seed);
    Share shares[3];
    divide(d, net, o, u, shares);
    const Share &train = shares[0], &val = shares[1], &test = shares[2];
    initialise(net, u);
    const double scale = 0.5 * (net.outMax - net.outMin);  // normalised -> mm
    LmState st;
    st.trainMse = meanSquare(net, train);
    double bestVal = meanSquare(net, val);
    WeightVec best = net.weights();
    r.history.push_back({0, scale * std::sqrt(st.trainMse), scale * std::sqrt(bestVal), st.mu});
    int fails = 0;
    r.stopReason = "max epochs";
    for (int epoch = 1; epoch <= o.maxEpochs; ++epoch) {
        control.throwIfCancelled();
        double grad = 0;
        if (!lmEpoch(net, train, st, grad)) {
            r.stopReason = "mu";
            break;
        }
        const double v = val.Y.size() ? meanSquare(net, val) : st.trainMse;
        r.history.push_back({epoch, scale * std::sqrt(st.trainMse), scale * std::sqrt(v), st.mu});
        if (v < bestVal) {
            bestVal = v;
            best = net.weights();
            r.bestEpoch = epoch;
            fails = 0;
        } else if (++fails >= o.maxFail) {
            r.stopReason = "validation";
            break;
        }
        if (grad < 1e-7) {
            r.stopReason = "gradient";
            break;
        }
        CalibrationProgress p;
        p.fraction = double(epoch) / o.maxEpochs;
        p.step = epoch;
        p.objective = scale * std::sqrt(v);
        control.report(p);
    }
    net.setWeights(best);
    r.samplesTrain = std::size_t(train.Y.size());
    r.samplesValidation = std::size_t(val.Y.size());
    r.samplesTest = std::size_t(test.Y.size());
    r.trainRmse_mm = scale * std::sqrt(meanSquare(net, train));
    r.validationRmse_mm = scale * std::sqrt(val.Y.size() ? meanSquare(net, val) : meanSquare(net, train));
    r.testRmse_mm = test.Y.size() ? scale * std::sqrt(meanSquare(net, test)) : NAN;
    net.validationRmse_mm = r.validationRmse_mm;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

json::Value toJson(const AnnTrainingResult& r) {
    json::Value j;
    j.set("kind", est::toString(r.net.kind));
    if (r.net.kind == est::AnnKind::Ekf) j.set("base_filter", r.net.baseFilter);
    j.set("samples_train", static_cast<double>(r.samplesTrain));
    j.set("samples_validation", static_cast<double>(r.samplesValidation));
    j.set("samples_test", static_cast<double>(r.samplesTest));
    j.set("epochs", static_cast<double>(r.history.empty() ? 0 : r.history.back().epoch));
    j.set("best_epoch", r.bestEpoch);
    j.set("stop", r.stopReason);
    j.set("train_rmse_mm", r.trainRmse_mm);
    j.set("validation_rmse_mm", r.validationRmse_mm);
    j.set("test_rmse_mm", std::isfinite(r.testRmse_mm) ? json::Value(r.testRmse_mm) : json::Value(nullptr));
    json::Array h;
    for (const auto& e : r.history) {
        json::Value x;
        x.set("epoch", e.epoch);
        x.set("train_rmse_mm", e.trainRmse_mm);
        x.set("validation_rmse_mm", e.validationRmse_mm);
        h.push_back(x);
    }
    j.set("history", h);
    j.set("seconds", r.seconds);
    return j;
}

} // namespace sma::cal
