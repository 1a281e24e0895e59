#pragma once
// "ann:net.json": a trained network of thesis 6.3 (ann_network.h) as a filter. ANN-I runs its
// base filter (the one the file names) and maps (T_est, dT_est/dt, delta_est) to the
// displacement; ANN-II maps (V, dV/dt, R_meas). Causal, so it serves live runs as well as
// offline ones. The network has no covariance: the band is the held-out RMSE of its training
// (delta_sd_mm), which says nothing about records unlike the training one (docs/calibration.md).
#include <memory>

#include "estimators/ann_network.h"
#include "estimators/estimator.h"

namespace sma::est {

// The network's inputs, formed sample by sample as they are live; the training uses the same
// class, so training and application see the same rates.
class AnnFeatures {
public:
    AnnFeatures(AnnKind kind, double tau_s) : kind_(kind), dT_(tau_s), dV_(tau_s) {}
    void reset() {
        dT_.reset();
        dV_.reset();
    }
    // base: the base filter's estimate of this sample (ANN-I; ignored by ANN-II).
    AnnNetwork::Input next(const Sample& s, const Estimate& base);

private:
    AnnKind kind_;
    CausalDerivative dT_, dV_;
    double lastR_ = 0;
};

class AnnEstimator final : public Estimator {
public:
    // base: the base filter for ANN-I (nullptr for ANN-II). label: the name to report.
    AnnEstimator(AnnNetwork net, std::unique_ptr<Estimator> base, std::string label);
    std::string name() const override { return label_; }
    void reset() override;
    const Estimate& step(const Sample& s) override;
    std::vector<std::string> parameterNames() const override { return base_ ? base_->parameterNames() : std::vector<std::string>{}; }
    const kf::FilterDiagnostics& diagnostics() const override { return base_ ? base_->diagnostics() : diag_; }
    const AnnNetwork& network() const { return net_; }

private:
    AnnNetwork net_;
    std::unique_ptr<Estimator> base_;
    std::string label_;
    AnnFeatures features_;
    Estimate estimate_;
};

} // namespace sma::est
