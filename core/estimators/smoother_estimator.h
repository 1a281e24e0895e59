#pragma once
// "smoother" (offline only): the fixed-interval smoother of "selfsense". Every estimate uses the
// whole record, so what the filter learns late (h, Cv, the temperature shift, the stiffness) also
// corrects the samples before it was learned.
//  1. selfsense runs forward over the record (each stretch between time gaps on its own): its
//     hypotheses' probabilities at the end are P(hypothesis | all the data) - the hypotheses are
//     fixed models, so these are the smoothed model probabilities;
//  1b. each of A's terms that carries weight runs forward again, its prior re-centred on where
//     the first pass ended, and replaces the first pass where its innovations explain R better
//     (the first pass can end in a wrong mode of the h-Cv-dTtr ridge: entry 73);
//  2. each hypothesis that carries weight (>= 5 %) runs again, block by block from the last
//     (from checkpoints the forward pass took), recording its steps, and the unscented RTS
//     backward pass (manifold_smoother.h) smooths its state and displacement;
//  3. the estimate is the mixture of the smoothed hypotheses with the final probabilities, its
//     band the mixture's spread plus selfsense's floors (model error, stiffness).
// prepare() does the work; step() hands the estimates out. Fed samples that were not prepared
// (a live stream), it is selfsense itself.
#include <array>
#include <vector>

#include "estimators/manifold_smoother.h"
#include "estimators/selfsense_estimator.h"

namespace sma::est {

struct SmootherOptions {
    // Step 1b: a second forward pass of A's terms from their first pass's end, kept where it
    // explains the record better (SmootherEstimator::secondPass; docs/decisions.md, entry 73).
    bool secondPass = true;
};

class SmootherEstimator final : public Estimator {
public:
    SmootherEstimator(const SmaModel& model, const EstimatorSettings& settings, const SelfsenseOptions& opt,
                      const SmootherOptions& sopt = {});
    std::string name() const override { return "smoother"; }
    void reset() override;
    void prepare(const EstimationInput& in) override;
    const Estimate& step(const Sample& s) override;
    std::vector<std::string> parameterNames() const override { return forward_.parameterNames(); }
    const kf::FilterDiagnostics& diagnostics() const override { return forward_.diagnostics(); }
    // Threads of prepare() (default 2: its hypotheses run side by side; the result is the same).
    void setWorkerThreads(std::size_t n) override { threads_ = n < 1 ? 1 : n; }

    // Minimum final probability of a hypothesis the backward pass smooths; the others leave the
    // mixture. At 1e-3 an hour of a matched wire re-ran N, S- and S+ (0.98 / 0.01 / 0.01): 9.8 s
    // CPU; at 0.05 only N, 6.6 s. Evaluate, seeds 21-22, pooled RMSE and truth inside +-1 / 2 sd:
    // constant chain 0.0037, 0.817 / 0.961 either way; rig 0.0127 both, 0.768 / 0.912 -> 0.760 /
    // 0.911 (docs/decisions.md, entry 39).
    static constexpr double kMinWeight = 0.05;
    // What the second pass did with hypothesis k in the last stretch prepared.
    enum class SecondPass { NotRun, Rejected, Kept };
    SecondPass secondPassOf(int k) const { return secondPass_[static_cast<std::size_t>(k)]; }
    // Samples per block of the backward pass (its records: ~1 MB per smoothed hypothesis).
    static constexpr std::size_t kBlock = 1024;

private:
    // Samples [a, b) of in: one stretch without a time gap.
    void smoothSegment(const EstimationInput& in, std::size_t a, std::size_t b);
    // The smoothed hypotheses of one block and their final probabilities (w: those smoothed).
    struct Mixture {
        std::array<double, SelfsenseEstimator::kHypotheses> p{}, w{}, floor2{};
        double wsum = 0;
        std::array<std::vector<SmoothedStep>, SelfsenseEstimator::kHypotheses> smoothed;
    };
    void mixBlock(const Mixture& mix, std::size_t k0, std::size_t k1);
    void forwardPass(const EstimationInput& in, std::size_t a, std::size_t b, SelfsenseEstimator& pass,
                     std::array<std::vector<ManifoldUkf>, SelfsenseEstimator::kHypotheses>& checkpoints);

    // Step 1b (SmootherOptions::secondPass): A's terms run again, re-centred; see the .cpp.
    void secondPass(const EstimationInput& in, std::size_t a, std::size_t b, const SelfsenseEstimator& pass,
                    const std::array<double, SelfsenseEstimator::kHypotheses>& p,
                    std::array<std::vector<ManifoldUkf>, SelfsenseEstimator::kHypotheses>& checkpoints);

    std::size_t threads_ = 2;
    SmootherOptions sopt_;
    std::array<double, SelfsenseEstimator::kHypotheses> logL_{};  // each hypothesis' first-pass log-likelihood
    std::array<SecondPass, SelfsenseEstimator::kHypotheses> secondPass_{};
    SmaModel model_;
    EstimatorSettings settings_;
    SelfsenseEstimator forward_;  // the live fallback, and the template of every pass
    std::vector<Estimate> out_;
    std::size_t cursor_ = 0;
    bool inSync_ = false;
    Estimate estimate_;
};

} // namespace sma::est
