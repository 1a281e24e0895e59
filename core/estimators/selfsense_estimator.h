#pragma once
// "selfsense": the estimator SMA SelfSense recommends (design and figures:
// docs/selfsense-estimator.md).
//
// Two hypotheses about the wire run side by side, each an unscented filter on the
// constitutive manifold that learns the wire's uncertain parameters (manifold_ukf.h):
//   A - the bias stiffness is as calibrated (ln Ks prior sd 0.5 %),
//   B - the bias stiffness may be off (ln Ks prior sd 3 %).
// The stiffness is nearly invisible in the resistance, so learning it when it is right
// costs accuracy (the price of an extra unknown), while not learning it when it is wrong
// leaves a displacement error the resistance cannot correct. Bayesian model averaging
// settles it from the data: each hypothesis' innovation likelihood updates its
// probability (Occam's razor comes for free: B's wider predictions are penalised unless
// they are needed), and the output is the probability-weighted mixture with its spread.
#include <memory>

#include "estimators/manifold_ukf.h"

namespace sma::est {

struct SelfsenseOptions {
    ManifoldPriors fixedKs;     // hypothesis A
    ManifoldPriors freeKs;      // hypothesis B
    double priorFree = 0.05;    // prior probability of B (0.1 lets noise favour B: seed 1, full cycle)
    double maxLogOdds = 20.0;   // keeps either hypothesis revivable (a slow Markov switch)
    // Stiffness floor of the displacement band: an sd of ln Ks the band keeps whatever the
    // data say (the displacement from the start scales with 1/Ks, so this adds
    // stiffBandFloor * |delta| in quadrature). A 5 % stiffness error can go unnoticed for a
    // whole record (docs/selfsense-estimator.md, Limits); without the floor the band would
    // then claim a precision the resistance cannot give.
    double stiffBandFloor = 0.02;
    SelfsenseOptions() {
        fixedKs.lnKs_sd = 0.005;
        freeKs.lnKs_sd = 0.03;
    }
};

class SelfsenseEstimator final : public Estimator {
public:
    SelfsenseEstimator(const SmaModel& model, const EstimatorSettings& settings, const SelfsenseOptions& opt = {});
    std::string name() const override { return "selfsense"; }
    void reset() override;
    const Estimate& step(const Sample& s) override;
    std::vector<std::string> parameterNames() const override {
        return {"h_scale", "cv_scale", "dTtr_C", "Rs_ohm", "Ks_scale", "p_Ks_free"};
    }
    const kf::FilterDiagnostics& diagnostics() const override { return a_.diagnostics(); }
    double probabilityFree() const;

private:
    ManifoldUkf a_, b_;
    SelfsenseOptions opt_;
    double logOdds_ = 0;  // log P(B|data)/P(A|data)
    Estimate e_;
};

} // namespace sma::est
