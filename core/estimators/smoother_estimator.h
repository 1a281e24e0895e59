#pragma once
// "smoother" (offline only): the fixed-interval smoother of "selfsense". Every estimate uses the
// whole record, so what the filter learns late (h, Cv, the temperature shift, the stiffness) also
// corrects the samples before it was learned.
//  1. selfsense runs forward over the record (each stretch between time gaps on its own): its
//     hypotheses' probabilities at the end are P(hypothesis | all the data) - the hypotheses are
//     fixed models, so these are the smoothed model probabilities;
//  2. each hypothesis that carries weight (>= 1e-3) runs again, recording its steps, and the
//     unscented RTS backward pass (manifold_smoother.h) smooths its state and displacement;
//  3. the estimate is the mixture of the smoothed hypotheses with the final probabilities, its
//     band the mixture's spread plus selfsense's floors (model error, stiffness).
// prepare() does the work; step() hands the estimates out. Fed samples that were not prepared
// (a live stream), it is selfsense itself.
#include <vector>

#include "estimators/selfsense_estimator.h"

namespace sma::est {

class SmootherEstimator final : public Estimator {
public:
    SmootherEstimator(const SmaModel& model, const EstimatorSettings& settings, const SelfsenseOptions& opt);
    std::string name() const override { return "smoother"; }
    void reset() override;
    void prepare(const EstimationInput& in) override;
    const Estimate& step(const Sample& s) override;
    std::vector<std::string> parameterNames() const override { return forward_.parameterNames(); }
    const kf::FilterDiagnostics& diagnostics() const override { return forward_.diagnostics(); }

    // Minimum final probability of a hypothesis the backward pass smooths.
    static constexpr double kMinWeight = 1e-3;

private:
    // Samples [a, b) of in: one stretch without a time gap.
    void smoothSegment(const EstimationInput& in, std::size_t a, std::size_t b);

    SelfsenseEstimator forward_;  // the live fallback, and the template of every pass
    std::vector<Estimate> out_;
    std::size_t cursor_ = 0;
    bool inSync_ = false;
    Estimate estimate_;
};

} // namespace sma::est
