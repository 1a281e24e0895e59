#pragma once
// "selfsense": the estimator SMA SelfSense recommends (design and figures:
// docs/selfsense-estimator.md).
//
// Three hypotheses about the wire run side by side, each an unscented filter on the
// constitutive manifold that learns the wire's uncertain parameters (manifold_ukf.h):
//   A - the bias stiffness is as calibrated (ln Ks prior sd 0.5 %),
//   B - the bias stiffness may be off (ln Ks prior sd 3 %),
//   N - the heat balance and the material are as nominal: h, Cv and the transformation
//       temperatures (nearly) fixed, T and the series resistance learned, the stiffness
//       within 1.5 %.
// The stiffness is nearly invisible in the resistance, so learning it when it is right
// costs accuracy (the price of an extra unknown), while not learning it when it is wrong
// leaves a displacement error the resistance cannot correct. The same holds for h, Cv and
// the temperature shift when the resistance is as noisy as the rig's divider makes it
// (sd 0.2-1 ohm): learning them from weak evidence walks them off (docs, "On the rig's
// divider noise"). Bayesian model averaging settles it from the data: each hypothesis'
// innovation likelihood updates its probability (Occam's razor comes for free: wider
// predictions are penalised unless they are needed), and the output is the
// probability-weighted mixture with its spread.
#include <array>
#include <memory>

#include "estimators/manifold_ukf.h"
#include "model/parameter_uncertainty.h"

namespace sma::est {

struct SelfsenseOptions {
    ManifoldPriors fixedKs;     // hypothesis A
    ManifoldPriors freeKs;      // hypothesis B
    ManifoldPriors nominal;     // hypothesis N
    double priorFree = 0.05;    // prior probability of B (0.1 lets noise favour B: seed 1, full cycle)
    // Prior probability of N. 0.3 wins more on the rig's matched plants but lets N keep its
    // weight where h, Cv and the temperatures are off in ways that partly cancel (combined
    // case, thesis-full, seed 1: 0.0229 mm against the target 0.0190).
    double priorNominal = 0.05;
    double maxLogOdds = 20.0;   // keeps every hypothesis revivable (a slow Markov switch)
    // Stiffness floor of the displacement band: an sd of ln Ks the band keeps whatever the
    // data say (the displacement from the start scales with 1/Ks, so this adds
    // stiffBandFloor * |delta| in quadrature). A 5 % stiffness error can go unnoticed for a
    // whole record (docs/selfsense-estimator.md, Limits); without the floor the band would
    // then claim a precision the resistance cannot give.
    double stiffBandFloor = 0.02;
    // The priors that follow from how well the parameter set is known (its "uncertainty"
    // section): A takes them as they are; B widens the stiffness to at least 3 % (twice the
    // stated spread when that is more); N keeps h, Cv and the temperatures at the set's values
    // (within 0.5 %, 0.5 %, 0.1 °C or the stated spread if tighter) and the stiffness within three
    // times the stated spread (1.5 % by default: with 0.5 % N out-fits B on a 5 % stiffness error,
    // partial, seed 7: 0.058 mm instead of 0.022; with 3 % it costs the matched plant, RMSE >
    // 0.015 mm). The defaults of ParameterUncertainty give the priors the design was tested with.
    explicit SelfsenseOptions(const ParameterUncertainty& u);
    SelfsenseOptions() : SelfsenseOptions(ParameterUncertainty{}) {}
};

class SelfsenseEstimator final : public Estimator {
public:
    static constexpr int kHypotheses = 3;  // A, B, N
    SelfsenseEstimator(const SmaModel& model, const EstimatorSettings& settings, const SelfsenseOptions& opt = {});
    std::string name() const override { return "selfsense"; }
    void reset() override;
    const Estimate& step(const Sample& s) override;
    std::vector<std::string> parameterNames() const override {
        return {"h_scale", "cv_scale", "dTtr_C", "Rs_ohm", "Ks_scale", "p_Ks_free"};
    }
    const kf::FilterDiagnostics& diagnostics() const override { return h_[0].diagnostics(); }
    double probabilityFree() const { return probability(1); }
    double probabilityNominal() const { return probability(2); }
    double probability(int k) const;

private:
    std::array<ManifoldUkf, kHypotheses> h_;
    std::array<double, kHypotheses> logPrior_{}, logW_{};  // log P(k | data), up to a constant
    SelfsenseOptions opt_;
    Estimate e_;
};

} // namespace sma::est
