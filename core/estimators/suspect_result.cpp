#include "estimators/suspect_result.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>

#include "io/number_format.h"

namespace sma::est {

std::pair<double, double> meanNisBand99(long long n) {
    const double dof = static_cast<double>(n < 1 ? 1 : n);
    const boost::math::chi_squared chi2(dof);
    return {boost::math::quantile(chi2, 0.005) / dof, boost::math::quantile(chi2, 0.995) / dof};
}

std::vector<std::string> suspectResultWarnings(const RunMetrics& m) {
    std::vector<std::string> w;
    if (std::isfinite(m.mean_nis) && m.nis_count > 0) {
        const auto [lo, hi] = meanNisBand99(m.nis_count);
        if (m.mean_nis < lo || m.mean_nis > hi)
            w.push_back("mean NIS " + formatBrief(m.mean_nis) + " is outside the chi-square 99 % band [" +
                        formatBrief(lo) + ", " + formatBrief(hi) + "] of " + std::to_string(m.nis_count) +
                        " samples: the filter's predicted resistance spread is too " + (m.mean_nis > hi ? "narrow" : "wide") +
                        " (its r, q or model does not fit this recording)");
    }
    if (std::isfinite(m.cover2sigma_true) && m.cover2sigma_true < 0.5)
        w.push_back("2-sigma coverage of the truth " + formatBrief(m.cover2sigma_true) +
                    " < 0.5: the +-2 sigma band holds the true displacement less than half the time "
                    "(a calibrated band holds it 95 %)");
    return w;
}

} // namespace sma::est
