#pragma once
// "smoother" (offline only): the fixed-interval smoother of "selfsense". Every estimate uses the
// whole record, so what the filter learns late (h, Cv, the temperature shift, the stiffness) also
// corrects the samples before it was learned.
//  1. selfsense runs forward over the record (each stretch between time gaps on its own): its
//     hypotheses' probabilities at the end are P(hypothesis | all the data) - the hypotheses are
//     fixed models, so these are the smoothed model probabilities;
//  2. the learned hypothesis A (its three terms) is replaced by a bank of filters along the
//     ridge its parameters' posterior leaves (ParameterBank: h, Cv and the temperature shift
//     trade off against each other where R is blind, e.g. a square wave's coolings): each member
//     holds the ridge coordinate fixed, learns the rest, runs the whole record, and is weighted
//     by its whole-record likelihood times A's prior there - a quadrature of P(theta | all R)
//     along the ridge in place of the forward pass's one Gaussian (docs/decisions.md, entry 65);
//  3. each hypothesis or member that carries weight (>= 5 %) runs again, block by block from the
//     last (from checkpoints its forward run took), recording its steps, and the unscented RTS
//     backward pass (manifold_smoother.h) smooths its state and displacement;
//  4. the estimate is the mixture of the smoothed filters with their final probabilities, its
//     band the mixture's spread plus selfsense's floors (model error, stiffness).
// prepare() does the work; step() hands the estimates out. Fed samples that were not prepared
// (a live stream), it is selfsense itself.
#include <array>
#include <vector>

#include "estimators/manifold_smoother.h"
#include "estimators/selfsense_estimator.h"

namespace sma::est {

// Step 2, the bank along A's ridge (off: A's three terms are smoothed as the forward pass ran them).
struct SmootherOptions {
    bool bank = true;
    int bankMembers = 3;       // odd: the centre and (members - 1) / 2 on either side
    double bankSpacing = 1.5;  // members this many of the first pass's sd apart along the ridge
    // The bank runs where the first pass's sd along the ridge is at least this share of A's prior
    // sd (ridgeLength); where the record pins the heat balance A's one Gaussian stands.
    double bankMinRidge = 0.35;
};

class SmootherEstimator final : public Estimator {
public:
    SmootherEstimator(const SmaModel& model, const EstimatorSettings& settings, const SelfsenseOptions& opt,
                      const SmootherOptions& smoothing = {});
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
    // Samples per block of the backward pass (its records: ~1 MB per smoothed hypothesis).
    static constexpr std::size_t kBlock = 1024;

private:
    // One filter the backward pass smooths: a selfsense hypothesis or a bank member, with its
    // final probability, its band floor, the checkpoints its forward run took at each block's
    // start (its backward pass is kept beside it, smoothSegment).
    struct Smoothed {
        double w = 0, floor2 = 0;
        std::vector<ManifoldUkf> checkpoints;
        std::vector<ManifoldStepRecord> rec;
        std::vector<SmoothedStep> out;
    };
    // Samples [a, b) of in: one stretch without a time gap.
    void smoothSegment(const EstimationInput& in, std::size_t a, std::size_t b);
    void forwardPass(const EstimationInput& in, std::size_t a, std::size_t b, SelfsenseEstimator& pass,
                     std::array<std::vector<ManifoldUkf>, SelfsenseEstimator::kHypotheses>& checkpoints);
    // Step 2: the bank's members that carry >= kMinWeight of all (pA: A's final probability).
    std::vector<Smoothed> bankMembers(const EstimationInput& in, std::size_t a, std::size_t b,
                                      const SelfsenseEstimator& pass, double pA) const;
    // The estimates of samples [k0, k1) from the smoothed filters' block (p: the forward pass's).
    void mixBlock(const std::vector<Smoothed>& filters,
                  const std::array<double, SelfsenseEstimator::kHypotheses>& p, std::size_t k0, std::size_t k1);

    SmootherOptions smoothing_;
    std::size_t threads_ = 2;
    SelfsenseEstimator forward_;  // the live fallback, and the template of every pass
    std::vector<Estimate> out_;
    std::size_t cursor_ = 0;
    bool inSync_ = false;
    Estimate estimate_;
};

} // namespace sma::est
