#pragma once
// Whether a filter's scores on a recording say its result should not be trusted, in words
// `smasense-cli estimate` prints and puts into the filter's `warnings` (issue 24, item 5):
//  * the mean NIS outside the chi-square 99 % band: for a filter whose innovations are what
//    it claims, N * mean NIS over N measured samples is chi2(N), so the mean lies in
//    [chi2_0.005(N) / N, chi2_0.995(N) / N] (about 1 +- 2.58 sqrt(2 / N)) 99 % of the time;
//    outside it the filter's covariance, its r or its model is wrong (thesis 4.3.3 tunes q and r
//    so that it is not);
//  * where the recording has the truth, a 2-sigma coverage below 0.5: the band the filter draws
//    holds the true displacement less than half the time (a calibrated band holds it 95 %).
#include <string>
#include <utility>
#include <vector>

#include "estimators/offline_run.h"

namespace sma::est {

// The 99 % band of the mean of n chi2(1) variables; n >= 1.
std::pair<double, double> meanNisBand99(long long n);

// The warnings for m (empty: nothing suspect). Texts name the figure and the band.
std::vector<std::string> suspectResultWarnings(const RunMetrics& m);

} // namespace sma::est
