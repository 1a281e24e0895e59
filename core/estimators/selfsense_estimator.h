#pragma once
// "selfsense": the estimator SMA SelfSense recommends (design and figures:
// docs/selfsense-estimator.md).
//
// Four hypotheses about the wire run side by side, each an unscented filter on the
// constitutive manifold that learns the wire's uncertain parameters (manifold_ukf.h):
//   A - learned: h, Cv, the transformation-temperature shift and the series resistance
//       learned within the set's stated spreads, the bias stiffness as calibrated (0.5 %).
//       A is a Gaussian sum of three filters over the heat-transfer scale (A-: h lower, A0:
//       the set's, A+: h higher, together about the stated spread): before the first
//       transformation nothing in R shows T, so by the first onset the belief about h is
//       spread over both sides (the wire is ahead or behind), which one Gaussian cannot hold,
//       and a wire near the set's h needs a term near it (with two terms at h x 0.84 and x 1.19
//       the sharper N won the onset there and S then took a stiffness error for it:
//       docs/decisions.md, entry 59);
//   N - the nominal wire: h, Cv and the transformation temperatures (nearly) fixed at the
//       set's values, T and the series resistance learned, the stiffness as calibrated;
//   S - the nominal heat balance, but the stiffness may be off: a Gaussian sum of two filters
//       (S-: softer, S+: stiffer than calibrated, at x0.97 and x1.03 with 1.5 %
//       each by default), whose sum has the weight a few-% stiffness error needs early, where
//       one Gaussian at 0 would have it only in its tail;
//   P - the nominal heat balance, but the mounting pre-stress sigma0 may be off (its prior sd the
//       set's sigma0_sd_MPa): a shifted sigma0 moves the forward and reverse onsets by different
//       amounts (dsigma0/C_M, dsigma0/C_A), which R shows at the first transformation, and moves
//       the displacement by up to 0.35 mm, which R does not. Its prior is small (1e-3), its share of
//       the output is held at 1e-4 until a transformation has tested the heat balance (entry 82), and
//       a gate shuts it out once the record shows an error P would otherwise take for a pre-stress - a
//       resistivity, the resistance model (prestress_gate.h; docs/decisions.md, entry 68).
// The stiffness is nearly invisible in the resistance, so learning it when it is right
// costs accuracy (the price of an extra unknown), while not learning it when it is wrong
// leaves a displacement error the resistance cannot correct. The same holds for h, Cv and
// the temperature shift when the resistance is as noisy as the rig's divider makes it
// (sd 0.2-1 ohm): learning them from weak evidence walks them off (docs/decisions.md,
// entry 4). Bayesian model averaging settles it from the data: each hypothesis' innovation
// likelihood updates its probability (Occam's razor comes for free: wider
// predictions are penalised unless they are needed), and the output is the
// probability-weighted mixture with its spread.
#include <array>
#include <memory>

#include "estimators/manifold_ukf.h"
#include "estimators/prestress_gate.h"
#include "model/parameter_uncertainty.h"

namespace sma::est {

struct SelfsenseOptions {
    ManifoldPriors learned;       // hypothesis A as the set states it (split in three below)
    ManifoldPriors nominal;       // hypothesis N
    ManifoldPriors stiffnessOff;  // one term of hypothesis S (its mean is set per term)
    ManifoldPriors prestress;     // hypothesis P: N with the initial pre-stress sigma0 free
    // Prior probabilities of N and S (A has the rest). N at 0.1 rather than 0.05 keeps more
    // margin on the matched plant (worst 0.0100 mm against 0.0124, measured with the larger
    // N and S drifts of the time) at a small cost in the stiffness rows. S (its two terms together)
    // at 0.04: since A's drifts are small, A explains a stiffness error longer by its heat
    // parameters, and at 0.03 Ks x 1.05 on thesis-full seed 1 missed (1.06 of its limit; 0.96
    // at 0.04). With the rig's divider noise a larger S takes noise for a stiffness error
    // (rig-like matched plant, worst RMSE 0.0214 mm at 0.04, 0.0197 at 0.03), and at 0.02 the
    // stiffness rows lose (40 of 44, seeds 1-11, measured with the larger A drifts;
    // docs/decisions.md, entry 7).
    // N at 0.2 since entry 72: on the beam (24 mm of delta per ohm over the first onset) the
    // learned wire cannot time the first transformation from R, and the set being exact is what
    // reaches "the open loop + 0.02 mm" there (rig chain, matched beam seeds 4-8: 12 -> 15 of 20
    // runs; 9 of 12 on the tuning seeds 1-3 at 0.15, 0.2 and 0.25 alike, but from 0.25 the
    // constant chain's Cv x 0.9 thesis-decaying seed 7 misses a third of the best thesis variant).
    // N's extra weight comes from A, S and P in proportion (kRestScale), so A : S : P stay as
    // tuned (entries 7 and 68); taken from A alone, Cv x 0.9's rig misses grew 0.0331 -> 0.0351 mm.
    static constexpr double kRestScale = (1.0 - 0.2) / (1.0 - 0.1);
    double priorNominal = 0.2;
    double priorStiffnessOff = 0.04 * kRestScale;  // S- and S+ together
    // P's prior probability and when it is shut out (prestress_gate.h). At 0.03 P took the
    // filter's own small integration error on matched wires for a pre-stress (constant chain,
    // matched square-10s seed 1: 0.0078 -> 0.107 mm; entry 63); at 1e-4 (of the 0.9 N left then)
    // it wins only where the first onsets say so. 1e-3 since entry 82, with P's share of the output
    // held below (prestressShareUntilTested): a sigma0 error's evidence against A0 is small per cycle
    // (an onset shift of dsigma0/C_A and dsigma0/C_M, which A's temperature shift copies to 0.13 degC
    // for 8 MPa), so at 9e-5 P won the square wave's record only after 20-30 s of a 0.2-0.35 mm error.
    // At 3e-3 (one more of issue 19's runs) the constant chain's Cv x 0.9 thesis-partial seed 7 missed
    // (0.0305 mm: P wins the hot level after the first heating with sigma0 -5 MPa); 0.0245 at 1e-3.
    double priorPrestress = 1e-3;
    // Until the heat balance has been tested by a transformation, P's share of the output is at most
    // prestressShareUntilTested (its evidence counts from the first sample all the same). The first
    // onset alone cannot tell a pre-stress from a heat-balance error: a Cv x 0.9 wire's early onset is
    // explained by P (the set's h and Cv, sigma0 -11 MPa) better than by A, and P then holds 0.4-0.9 of
    // the weight until the reverse transformation that follows shows that its heat balance is the set's
    // and is wrong (constant chain, Cv x 0.9 thesis-decaying seed 1 at a prior of 0.03: 0.0061 ->
    // 0.0287 mm unheld, 0.0058 mm held). Tested: the likeliest of the six other hypotheses has left a
    // reverse transformation (its zone) and stayed out of it for prestressTestDelay_s; the last second
    // of such a transformation and the hot level after it are where a wrong heat balance shows
    // (released as soon as that hypothesis leaves the zone: 0.0144 mm in the same run). The held share
    // is P's prior before entry 82 (docs/decisions.md, entry 82).
    double prestressShareUntilTested = 1e-4 * kRestScale;
    double prestressTestDelay_s = 1.0;
    PrestressGate::Options prestressGate;
    // S's terms sit at ln s_K = -/+ stiffSplit, each with stiffnessOff.lnKs_sd.
    double stiffSplit = 0.03;
    // Every hypothesis stays within maxLogOdds of the best, so each can come back (a slow
    // Markov switch). At 20 a hypothesis long dismissed could win a cooling onset for a few
    // samples when A's innovations were briefly large there: h x 1.3 square-10s, seed 25,
    // N (the set's h, 10 degC too hot) took 0.84 of the weight and the displacement jumped
    // 0.9 mm at 45.1 s; seed 26 0.29 mm. At 30 both stay below 0.09 mm, and nothing else
    // changes (seeds 1-30, all cases; rig-like, beam and the plant-error suite unchanged).
    double maxLogOdds = 30.0;
    // Stiffness floor of the displacement band: an sd of ln Ks the band keeps whatever the
    // data say (the displacement from the start scales with 1/Ks, so this adds
    // stiffBandFloor * |delta| in quadrature). A 5 % stiffness error can go unnoticed for a
    // whole record (docs/selfsense-estimator.md, "Limits"); without the floor the band would
    // then claim a precision the resistance cannot give.
    double stiffBandFloor = 0.02;
    // A's Gaussian sum over ln h: terms at -hSplitMean, 0 and +hSplitMean x the stated sd, each
    // with hSplitSd x the stated sd and a third of A's probability (the sum's sd is 0.93 of the
    // stated; for the default 20 %: h x 0.82, x 1 and x 1.22, 9 % each). 0 = one filter (then
    // the three are the same). Against two terms at -/+ 0.85 with 0.527 (sum sd = stated): rig
    // seeds 1-3 / 4-8 / 9-13, 83 / 142 / 143 runs of 96 / 160 / 160 pass against 78 / 137 / 141,
    // pooled RMSE 8-13 % lower; terms 0.577 sd wide (sum sd = stated) pass the same runs but cost
    // Cv x 0.9 decaying seed 7 its pinned margin (docs/decisions.md, entry 59).
    double hSplitMean = 1.0;
    double hSplitSd = 0.45;
    // The priors that follow from how well the parameter set is known (its "uncertainty"
    // section). A takes them as they are. N keeps h, Cv and the temperatures at the set's values
    // (within 0.05 %, 0.05 %, 0.01 °C, or the stated spread if tighter) and the stiffness as stated.
    // S is N with the stiffness off: its two terms at -/+ max(3 %, 2 x stated), each with half
    // that. Against one S at 2 % (seeds 1-11): misses of the targets 18 -> 14, Ks x 1.05 met
    // on 43 of 44 runs instead of 39, the matched worst case 0.0093 -> 0.0087 mm
    // (docs/decisions.md, entry 7). One S at 3 % fails the matched full cycle of seed 1
    // (0.0172 mm) when N's and S's temperature drifts. The defaults of ParameterUncertainty give the tested priors.
    explicit SelfsenseOptions(const ParameterUncertainty& u);
    SelfsenseOptions() : SelfsenseOptions(ParameterUncertainty{}) {}
};

// One hypothesis as configured: its priors and its prior probability.
struct SelfsenseHypothesis {
    ManifoldPriors priors;
    double probability = 0;
};

class SelfsenseEstimator final : public Estimator {
public:
    // A0 and P last, so that N and S keep the indices (2; 3, 4) they had with five.
    static constexpr int kHypotheses = 7;  // A-, A+, N, S-, S+, A0, P
    static constexpr int kPrestress = 6;
    // A's three terms over h (A-, A+, A0): the learned wire, the smoother's second pass re-runs them.
    static constexpr std::array<int, 3> kLearnedTerms{0, 1, 5};
    // Log density of a hypothesis' innovation under its predictive N(0, S); 0 where no R was
    // measured. The hypotheses' weights (and the smoother's whole-record comparisons) sum it.
    static double innovationLogLikelihood(const Estimate& e, double S);
    SelfsenseEstimator(const SmaModel& model, const EstimatorSettings& settings, const SelfsenseOptions& opt = {});
    std::string name() const override { return "selfsense"; }
    void reset() override;
    const Estimate& step(const Sample& s) override;
    std::vector<std::string> parameterNames() const override {
        // p_Ks_free: the probability of S, the hypothesis whose stiffness may be off.
        // dsigma0_MPa: the mounting pre-stress's shift from the set's sigma0, as the mixture has
        // it (P's learned shift, 0 in the others; decision 68).
        return {"h_scale", "cv_scale", "dTtr_C", "Rs_ohm", "Ks_scale", "p_Ks_free", "dsigma0_MPa"};
    }
    const kf::FilterDiagnostics& diagnostics() const override { return hypotheses_[0].diagnostics(); }
    double probabilityNominal() const { return probability(2); }
    double probabilityStiffnessOff() const { return probability(3) + probability(4); }
    double probabilityPrestress() const { return probability(kPrestress); }
    bool prestressAdmitted() const { return gate_.open(); }  // false: P shut out for this record
    bool prestressTested() const { return prestressTested_; }  // false: P's output share still held
    double probability(int k) const;
    std::array<double, kHypotheses> probabilities() const;  // P(k | data) of every hypothesis
    // Hypothesis k as configured (A-, A+, N, S-, S+, A0, P): the smoother re-runs the ones that count.
    const ManifoldUkf& hypothesis(int k) const { return hypotheses_[static_cast<std::size_t>(k)]; }
    // step() in two parts, for a caller that steps the hypotheses itself (the smoother, on two
    // threads): est[k] is what hypothesis k's step(s) returned, S[k] its lastS() right after.
    ManifoldUkf& hypothesisToStep(int k) { return hypotheses_[static_cast<std::size_t>(k)]; }
    const Estimate& combine(const Sample& s, const std::array<const Estimate*, kHypotheses>& est,
                            const std::array<double, kHypotheses>& S);
    const SelfsenseOptions& options() const { return opt_; }

private:
    std::array<ManifoldUkf, kHypotheses> hypotheses_;
    std::array<double, kHypotheses> logPrior_{}, logW_{};  // log P(k | data), up to a constant
    PrestressGate gate_;
    // P's share of the output held (SelfsenseOptions::prestressShareUntilTested) until the six's
    // likeliest hypothesis has been in the reverse zone and out of it again for prestressTestDelay_s.
    bool sawReverse_ = false, leftReverse_ = false, prestressTested_ = false;
    double leftReverseAt_s_ = 0;
    void followTest(const Sample& s, const std::array<const Estimate*, kHypotheses>& est);
    // The mixture without P: its NIS feeds the gate (P would fit part of what the gate watches).
    void observeForGate(const Sample& s, const std::array<const Estimate*, kHypotheses>& est,
                        const std::array<double, kHypotheses>& lastS);
    SelfsenseOptions opt_;
    Estimate estimate_;
};

// Every hypothesis of selfsense in the estimator's order (A-, A+, N, S-, S+, A0, P; A's three terms
// share what N, S and P leave): what the estimator runs, and what the Bayes oracle takes as
// selfsense's own prior (analysis/bayes_oracle.h).
std::array<SelfsenseHypothesis, SelfsenseEstimator::kHypotheses> selfsenseHypotheses(const SelfsenseOptions& opt);

} // namespace sma::est
