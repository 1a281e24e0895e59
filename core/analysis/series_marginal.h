#pragma once
// The series resistance integrated out of one noiseless run's likelihood in closed form (the
// five-unknown Bayes oracle, bayes_oracle.h; docs/decisions.md, entry 64).
//
// R_s adds to the measured resistance: R_j = Rrun_j + u, with Rrun_j the run's resistance at
// the R_s it was run with (R^) and u = R_s - R^ an unknown constant. Given the rest of theta,
// with the prior u ~ N(m0, P0) (m0 = -R^: the prior of R_s is centred on the set's R_series) and
// e_j = Rmeas_j - Rrun_j = u + n_j, n_j ~ N(0, r_j):
//     p(e_0..k | theta) = ∫ N(u; m0, P0) prod_j N(e_j; u, r_j) du.
// Completing the square in u, with A = 1/P0 + sum 1/r_j, B = m0/P0 + sum e_j/r_j,
// C = m0²/P0 + sum e_j²/r_j:
//     ln p = -1/2 (C - B²/A) + 1/2 ln(1 / (P0 A)) - 1/2 sum ln(2 pi r_j),
// and u | e_0..k ~ N(B/A, 1/A). The same number comes sample by sample from the scalar Kalman
// filter on a constant (the chain rule p(e_0..k) = prod_j p(e_j | e_0..j-1)): the predictive of
// e_j is N(m_j-1, P_j-1 + r_j), then m_j = m_j-1 + K (e_j - m_j-1), P_j = (1 - K) P_j-1,
// K = P_j-1 / (P_j-1 + r_j). That form is used: it never subtracts the two large sums C and
// B²/A. As the oracle's plain likelihood, the terms -1/2 ln(2 pi r_j) (the same for every theta)
// are left out, so what is accumulated is
//     l_k = sum_j [ -1/2 ln((P_j-1 + r_j) / r_j) - 1/2 (e_j - m_j-1)² / (P_j-1 + r_j) ],
// which with P0 -> 0 is the known-R_s likelihood -1/2 sum (e_j - m0)² / r_j. The ln term is the
// same for every theta too (P_j does not depend on the data), so the weights do not feel it; it
// is kept so that l_k is the marginal itself (the test checks it against quadrature over u).
#include <cmath>

namespace sma::analysis {

class SeriesMarginal {
public:
    SeriesMarginal(double priorMean, double priorVar) : m_(priorMean), P_(priorVar) {}
    // A measurement with residual e = Rmeas - Rrun and 1 / (2 r) (the oracle's inv2r); returns
    // the log-likelihood so far. inv2r <= 0 (no variance known: no information) is skipped.
    double add(double e, double inv2r) {
        if (!(inv2r > 0)) return ll_;
        const double r = 0.5 / inv2r, S = P_ + r, innov = e - m_;
        ll_ -= 0.5 * (std::log(S / r) + innov * innov / S);
        const double K = P_ / S;
        m_ += K * innov;
        P_ *= 1.0 - K;
        return ll_;
    }
    double logLik() const { return ll_; }
    double mean() const { return m_; }  // of u given the residuals so far
    double var() const { return P_; }

private:
    double m_, P_, ll_ = 0;
};

} // namespace sma::analysis
