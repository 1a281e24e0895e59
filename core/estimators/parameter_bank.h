#pragma once
// The smoother's bank along the ridge of a learned hypothesis' parameter posterior
// (smoother_estimator.h, step 2; docs/decisions.md, entry 65).
//
// Where R is blind for long stretches (a square wave's coolings at 0 V), the heating alone leaves
// h, Cv and the temperature shift on a ridge: the record pins a combination of them, not each.
// The forward filter's one Gaussian lands somewhere on that ridge and stays (its sigma points
// span a curved region at the first onset and it moves little after), so its end can sit a sd or
// more from where the whole record's posterior has its mass (decision 47). The bank puts a
// quadrature along the ridge instead: the ridge coordinate u is the major axis of the first
// pass's posterior of (ln a_h, ln a_c, dTtr) in the prior's units; member i starts at the
// Gaussian conditional on u = u_i (its mean moved along the ridge with its correlations, its
// covariance what is left once u is given), so it holds u (nearly) fixed and learns the rest.
// Run over the whole record, its innovation log-likelihood logL_i and A's prior at its centre
// give its weight, exp(logL_i + logPrior_i) normalised: a Riemann sum of P(theta | all R) along
// a line with equal spacing, which is what E[delta | all R] needs where delta depends strongly
// on where on the ridge the wire is.
#include <vector>

#include "estimators/manifold_ukf.h"

namespace sma::est {

struct BankMember {
    kf::Gaussian<ManifoldUkf::N> start;  // the parameters' start (startParametersFrom); T unused
    double logPrior = 0;                 // log of A's prior density at the start's mean
};

// The members along the ridge of the mixture of terms (their beliefs at the end of the first
// pass, weighted by w), `members` of them (odd), `spacing` sd of u apart. The prior is the
// Gaussian sum of the terms' own priors (ManifoldPriors), in equal shares.
std::vector<BankMember> ridgeBank(const std::vector<const ManifoldUkf*>& terms, const std::vector<double>& w,
                                  int members, double spacing);

// The first pass's sd along the ridge in the prior's units (the largest of the mixture's
// (lnAh, lnAc, dTtr) sds after scaling each by A's prior sd): how long the ridge the record left is.
double ridgeLength(const std::vector<const ManifoldUkf*>& terms, const std::vector<double>& w);

// log N(innovation; 0, S): a step's share of the whole-record log-likelihood (0 when R was not
// measured or the update skipped), as selfsense weighs its hypotheses.
double innovationLogLikelihood(const Estimate& e, double S);

} // namespace sma::est
