#include "estimators/ann_network.h"

#include <cmath>
#include <stdexcept>

namespace sma::est {

const char* toString(AnnKind k) { return k == AnnKind::Ekf ? "ekf" : "direct"; }

AnnKind parseAnnKind(const std::string& s) {
    if (s == "ekf") return AnnKind::Ekf;
    if (s == "direct") return AnnKind::Direct;
    throw std::invalid_argument("ANN kind must be 'ekf' (ANN-I) or 'direct' (ANN-II), got '" + s.substr(0, 40) + "'");
}

double CausalDerivative::update(double t_s, double x) {
    if (!started_ || !std::isfinite(lastX_)) {
        started_ = true;
        lastT_ = t_s;
        lastX_ = x;
        e_ = 0;
        return 0.0;
    }
    const double dt = t_s - lastT_;
    if (!(dt > 0) || !std::isfinite(x)) return e_ / tau_;
    // Exact over the interval for x linear in between (first-order hold): the lag e = x - xf of
    // xf' = (x - xf) / tau obeys e' = s - e / tau with s the interval's slope, so
    // e1 = a e0 + s tau (1 - a), a = exp(-dt / tau); the rate e / tau tends to s on a ramp.
    const double a = std::exp(-dt / tau_);
    const double slope = (x - lastX_) / dt;
    e_ = a * e_ + slope * tau_ * (1.0 - a);
    lastT_ = t_s;
    lastX_ = x;
    return e_ / tau_;
}

std::vector<std::string> AnnNetwork::inputNames() const {
    if (kind == AnnKind::Ekf) return {"T_est_C", "dT_est_dt_C_per_s", "delta_est_mm"};
    return {"V_sma_V", "dV_dt_V_per_s", "R_meas_ohm"};
}

AnnNetwork::Input AnnNetwork::normalise(const Input& x) const {
    Input u;
    for (int i = 0; i < kInputs; ++i) {
        const double span = inMax(i) - inMin(i);
        u(i) = span > 0 ? 2.0 * (x(i) - inMin(i)) / span - 1.0 : 0.0;
    }
    return u;
}

double AnnNetwork::forwardNormalised(const Input& u) const {
    const Eigen::Matrix<double, kHidden, 1> a = (W1 * u + b1).array().tanh();
    return W2.dot(a) + b2;
}

double AnnNetwork::predict(const Input& x) const {
    const double y = forwardNormalised(normalise(x));
    return outMin + 0.5 * (y + 1.0) * (outMax - outMin);
}

Eigen::Matrix<double, AnnNetwork::kWeights, 1> AnnNetwork::weights() const {
    Eigen::Matrix<double, kWeights, 1> w;
    int k = 0;
    for (int i = 0; i < kHidden; ++i)
        for (int j = 0; j < kInputs; ++j) w(k++) = W1(i, j);
    for (int i = 0; i < kHidden; ++i) w(k++) = b1(i);
    for (int i = 0; i < kHidden; ++i) w(k++) = W2(i);
    w(k) = b2;
    return w;
}

void AnnNetwork::setWeights(const Eigen::Matrix<double, kWeights, 1>& w) {
    int k = 0;
    for (int i = 0; i < kHidden; ++i)
        for (int j = 0; j < kInputs; ++j) W1(i, j) = w(k++);
    for (int i = 0; i < kHidden; ++i) b1(i) = w(k++);
    for (int i = 0; i < kHidden; ++i) W2(i) = w(k++);
    b2 = w(k);
}

namespace {
json::Array numbers(const double* v, int n) {
    json::Array a;
    for (int i = 0; i < n; ++i) a.emplace_back(v[i]);
    return a;
}

// The n numbers of j[key] into out; throws naming the file and the field.
void readNumbers(const json::Value& j, const char* key, int n, double* out, const std::string& source) {
    const json::Value* v = j.find(key);
    const std::string where = source + ": " + key;
    if (!v || !v->isArray() || v->size() != std::size_t(n))
        throw std::invalid_argument(where + ": must be an array of " + std::to_string(n) + " numbers");
    for (int i = 0; i < n; ++i) {
        const json::Value& x = v->asArray()[std::size_t(i)];
        if (!x.isNumber() || !std::isfinite(x.asNumber()))
            throw std::invalid_argument(where + "[" + std::to_string(i) + "]: must be a finite number");
        out[i] = x.asNumber();
    }
}

double readNumber(const json::Value& j, const char* key, const std::string& source) {
    double x = 0;
    const json::Value* v = j.find(key);
    if (!v || !v->isNumber() || !std::isfinite(v->asNumber()))
        throw std::invalid_argument(source + ": " + key + ": must be a finite number");
    x = v->asNumber();
    return x;
}

std::string readString(const json::Value& j, const char* key, const std::string& source) {
    const json::Value* v = j.find(key);
    if (!v || !v->isString()) throw std::invalid_argument(source + ": " + key + ": must be a string");
    return v->asString();
}
} // namespace

json::Value AnnNetwork::toJson() const {
    json::Value j;
    j.set("format", "smasense-ann-1");
    j.set("kind", toString(kind));
    j.set("thesis", kind == AnnKind::Ekf ? "ANN-I (6.3.2, Fig. 6.3c)" : "ANN-II (6.3.2, Fig. 6.3d)");
    j.set("base_filter", kind == AnnKind::Ekf ? json::Value(baseFilter) : json::Value(nullptr));
    json::Array names;
    for (const auto& n : inputNames()) names.emplace_back(n);
    j.set("inputs", names);
    j.set("output", "delta_mm");
    j.set("hidden", kHidden);
    j.set("activation", "tanh");
    j.set("derivative_tau_s", derivativeTau_s);
    j.set("input_min", numbers(inMin.data(), kInputs));
    j.set("input_max", numbers(inMax.data(), kInputs));
    j.set("output_min", outMin);
    j.set("output_max", outMax);
    const Eigen::Matrix<double, kHidden, kInputs, Eigen::RowMajor> w1 = W1;
    j.set("W1", numbers(w1.data(), kHidden * kInputs));
    j.set("b1", numbers(b1.data(), kHidden));
    j.set("W2", numbers(W2.data(), kHidden));
    j.set("b2", b2);
    json::Array src;
    for (const auto& s : trainedOn) src.emplace_back(s);
    j.set("trained_on", src);
    j.set("validation_rmse_mm", validationRmse_mm);
    j.set("seed", seed);
    return j;
}

AnnNetwork AnnNetwork::fromJson(const json::Value& j, const std::string& source) {
    if (!j.isObject()) throw std::invalid_argument(source + ": a neural-net file must be a JSON object");
    if (readString(j, "format", source) != "smasense-ann-1")
        throw std::invalid_argument(source + ": format: must be \"smasense-ann-1\" (written by calibrate ann)");
    AnnNetwork n;
    try {
        n.kind = parseAnnKind(readString(j, "kind", source));
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(source + ": kind: " + e.what());
    }
    if (n.kind == AnnKind::Ekf) n.baseFilter = readString(j, "base_filter", source);
    else n.baseFilter.clear();
    if (readNumber(j, "hidden", source) != kHidden)
        throw std::invalid_argument(source + ": hidden: must be " + std::to_string(kHidden) + " (thesis 6.3.2)");
    n.derivativeTau_s = readNumber(j, "derivative_tau_s", source);
    if (!(n.derivativeTau_s > 0) || n.derivativeTau_s > 100)
        throw std::invalid_argument(source + ": derivative_tau_s: must be in (0, 100] s");
    readNumbers(j, "input_min", kInputs, n.inMin.data(), source);
    readNumbers(j, "input_max", kInputs, n.inMax.data(), source);
    n.outMin = readNumber(j, "output_min", source);
    n.outMax = readNumber(j, "output_max", source);
    Eigen::Matrix<double, kHidden, kInputs, Eigen::RowMajor> w1;
    readNumbers(j, "W1", kHidden * kInputs, w1.data(), source);
    n.W1 = w1;
    readNumbers(j, "b1", kHidden, n.b1.data(), source);
    readNumbers(j, "W2", kHidden, n.W2.data(), source);
    n.b2 = readNumber(j, "b2", source);
    if (const json::Value* t = j.find("trained_on"); t && t->isArray())
        for (const auto& s : t->asArray())
            if (s.isString()) n.trainedOn.push_back(s.asString());
    n.validationRmse_mm = readNumber(j, "validation_rmse_mm", source);
    if (const json::Value* s = j.find("seed"); s && s->isNumber()) n.seed = static_cast<long long>(s->asNumber());
    return n;
}

AnnNetwork AnnNetwork::load(const std::string& path) { return fromJson(json::parseFile(path, InputKind::NeuralNet), path); }

void AnnNetwork::save(const std::string& path) const { json::writeFile(path, toJson()); }

} // namespace sma::est
