#pragma once
// The network of thesis 6.3.2 (Figs. 6.3c, 6.3d): three inputs, one hidden layer of ten tanh
// neurons, one linear output, inputs and output mapped to [-1, 1] by their training range (the
// MATLAB toolbox's mapminmax, which the thesis used). ANN-I ("ekf") reads (T_est, dT_est/dt,
// delta_est) of a base filter, ANN-II ("direct") reads (V, dV/dt, R_meas); both give the
// displacement. The JSON file names the kind, the base filter, the inputs, the normalisation,
// the weights and the recordings it was trained on (docs/calibration.md, "ANN").
#include <Eigen/Core>
#include <string>
#include <vector>

#include "json/json_value.h"

namespace sma::est {

enum class AnnKind { Ekf, Direct };  // ANN-I, ANN-II
const char* toString(AnnKind k);     // "ekf", "direct"
AnnKind parseAnnKind(const std::string& s);  // throws std::invalid_argument naming the value

// A causal derivative of a measured or estimated signal: the "dirty derivative" s / (tau s + 1),
// so that the same value is available live as offline (the thesis does not say how its rates were
// formed; a plain difference of a 100 Hz signal is mostly noise). Irregular steps are fine.
class CausalDerivative {
public:
    explicit CausalDerivative(double tau_s = 0.2) : tau_(tau_s) {}
    void reset() { started_ = false; }
    double update(double t_s, double x);

private:
    double tau_;
    double lastT_ = 0, lastX_ = 0, e_ = 0;  // e: the signal minus its lagged copy
    bool started_ = false;
};

struct AnnNetwork {
    static constexpr int kInputs = 3, kHidden = 10;
    using Input = Eigen::Matrix<double, kInputs, 1>;
    static constexpr int kWeights = kHidden * kInputs + kHidden + kHidden + 1;  // 51

    AnnKind kind = AnnKind::Ekf;
    std::string baseFilter = "ekf-explicit";  // ANN-I only
    double derivativeTau_s = 0.2;             // CausalDerivative of the rate inputs
    Input inMin = Input::Constant(-1), inMax = Input::Constant(1);
    double outMin = -1, outMax = 1;
    Eigen::Matrix<double, kHidden, kInputs> W1 = Eigen::Matrix<double, kHidden, kInputs>::Zero();
    Eigen::Matrix<double, kHidden, 1> b1 = Eigen::Matrix<double, kHidden, 1>::Zero();
    Eigen::Matrix<double, 1, kHidden> W2 = Eigen::Matrix<double, 1, kHidden>::Zero();
    double b2 = 0;
    // What the training knew: its recordings, and the displacement RMSE on the held-out samples
    // (the band the net reports: it has no covariance of its own).
    std::vector<std::string> trainedOn;
    double validationRmse_mm = 0;
    long long seed = 1;

    // The input names, in order: T_est_C, dT_est_dt_C_per_s, delta_est_mm or V_sma_V,
    // dV_dt_V_per_s, R_meas_ohm.
    std::vector<std::string> inputNames() const;
    // Inputs scaled to [-1, 1] by the training range.
    Input normalise(const Input& x) const;
    // The network on normalised inputs (normalised output), and the displacement in mm.
    double forwardNormalised(const Input& u) const;
    double predict(const Input& x) const;

    // All weights in one vector (W1 row-major, b1, W2, b2) and back.
    Eigen::Matrix<double, kWeights, 1> weights() const;
    void setWeights(const Eigen::Matrix<double, kWeights, 1>& w);

    json::Value toJson() const;
    // Every problem names the field ("net.W1: must be 10 x 3 numbers"); source names the file.
    static AnnNetwork fromJson(const json::Value& j, const std::string& source);
    static AnnNetwork load(const std::string& path);
    void save(const std::string& path) const;
};

} // namespace sma::est
