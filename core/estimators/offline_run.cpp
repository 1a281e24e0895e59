#include "estimators/offline_run.h"

#include <chrono>
#include <cmath>
#include <locale>
#include <sstream>
#include <stdexcept>

#include "estimators/model_adequacy_monitor.h"
#include "estimators/time_gap_guard.h"
#include "io/number_format.h"

namespace sma::est {

EstimationInput estimationInput(const Recording& rec) {
    requireColumns(rec, {"t_s", "V_sma_V", "R_meas_ohm"}, rec.source);
    EstimationInput in;
    in.t = *rec.column("t_s");
    in.V = *rec.column("V_sma_V");
    in.R = *rec.column("R_meas_ohm");
    in.deltaMeas = rec.column("delta_meas_mm");
    in.deltaTrue = rec.column("delta_true_mm");
    in.Rvar = rec.column("R_var_ohm2"); // recorded by rigs that know their noise: offline = live
    if (in.t.empty()) throw std::invalid_argument(rec.source + ": the recording has no samples");
    auto num = [](double v) { return formatBrief(v); };
    std::size_t gaps = 0, firstGap = 0;
    for (std::size_t k = 1; k < in.t.size(); ++k)
        if (isTimeGap(in.t[k - 1], in.t[k]) && gaps++ == 0) firstGap = k;
    if (gaps)
        in.warnings.push_back(rec.source + ": " + std::to_string(gaps) + " time step(s) longer than " +
                              num(kMaxTimeStep_s) + " s (the first from t = " + num(in.t[firstGap - 1]) + " to " +
                              num(in.t[firstGap]) + " s): the filters restart after each gap");
    if (in.t.size() > 1 && in.t.front() == in.t.back())
        in.warnings.push_back(rec.source + ": all " + std::to_string(in.t.size()) + " rows have the same time (t = " +
                              num(in.t.front()) + " s): no time passes, the filters only see the measurements");
    std::size_t nonPositive = 0, usable = 0;
    double firstBad = NAN;
    for (std::size_t k = 0; k < in.R.size(); ++k) {
        if (std::isfinite(in.R[k]) && in.R[k] <= 0 && nonPositive++ == 0) firstBad = in.t[k];
        usable += std::isfinite(in.R[k]) && in.R[k] > 0;
    }
    if (nonPositive)
        in.warnings.push_back(rec.source + ": " + std::to_string(nonPositive) +
                              " row(s) have R_meas_ohm <= 0 (the first at t = " + num(firstBad) +
                              " s): not a wire's resistance");
    if (usable == 0)
        in.warnings.push_back(rec.source + ": no usable resistance measurement (every R_meas_ohm is NaN or <= 0): "
                              "the filters can only run the model open loop");
    return in;
}

RunMetrics runEstimator(Estimator& e, const EstimationInput& in,
                        const std::function<void(size_t, const Estimate&)>& onStep) {
    RunMetrics m;
    m.filter = e.name();
    e.reset();
    double seM = 0, seT = 0, nis = 0;
    long long nM = 0, nT = 0, nN = 0, covT = 0, cov1T = 0, covM = 0;
    double maxM = 0, maxT = 0;
    const auto tPrepare = std::chrono::steady_clock::now();
    e.prepare(in);  // the smoother's passes over the whole record count as its steps' time
    double busy = std::chrono::duration<double>(std::chrono::steady_clock::now() - tPrepare).count();
    for (size_t k = 0; k < in.t.size(); ++k) {
        Sample s{in.t[k], in.V[k], in.R[k]};
        if (in.Rvar) s.R_var_ohm2 = (*in.Rvar)[k];
        const auto t0 = std::chrono::steady_clock::now();
        const Estimate& est = e.step(s);
        busy += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (onStep) onStep(k, est);
        if (est.diverged && !m.diverged) {
            m.diverged = true;
            m.diverged_at_s = s.t_s;
        }
        if (std::isfinite(s.R_meas_ohm) && est.nis > 0) {
            nis += est.nis;
            ++nN;
        } else if (std::isfinite(s.R_meas_ohm) && e.name() != "openloop") {
            ++nN;
        }
        const double band = 2.0 * est.delta_sd_mm;
        if (in.deltaMeas && std::isfinite((*in.deltaMeas)[k])) {
            const double err = est.delta_mm - (*in.deltaMeas)[k];
            seM += err * err;
            maxM = std::max(maxM, std::abs(err));
            covM += std::abs(err) <= band ? 1 : 0;
            ++nM;
        }
        if (in.deltaTrue && std::isfinite((*in.deltaTrue)[k])) {
            const double err = est.delta_mm - (*in.deltaTrue)[k];
            seT += err * err;
            maxT = std::max(maxT, std::abs(err));
            covT += std::abs(err) <= band ? 1 : 0;
            cov1T += std::abs(err) <= est.delta_sd_mm ? 1 : 0;
            ++nT;
        }
    }
    m.steps = static_cast<long long>(in.t.size());
    m.us_per_step = m.steps ? 1e6 * busy / m.steps : 0;
    if (nM) {
        m.rmse_mm = std::sqrt(seM / nM);
        m.max_err_mm = maxM;
        m.cover2sigma_meas = double(covM) / nM;
    }
    if (nT) {
        m.rmse_true_mm = std::sqrt(seT / nT);
        m.max_err_true_mm = maxT;
        m.cover2sigma_true = double(covT) / nT;
        m.cover1sigma_true = double(cov1T) / nT;
    }
    if (nN && e.name() != "openloop") {
        m.mean_nis = nis / nN;
        m.nis_count = nN;
    }
    m.recoveries = e.diagnostics().recoveries;
    return m;
}

double rmse(const std::vector<double>& a, const std::vector<double>& b) {
    double se = 0;
    size_t n = 0;
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        if (std::isfinite(a[i]) && std::isfinite(b[i])) {
            se += (a[i] - b[i]) * (a[i] - b[i]);
            ++n;
        }
    return n ? std::sqrt(se / n) : NAN;
}

RunMetrics runEstimatorWatched(Estimator& e, const EstimationInput& in, const MaterialParams& set,
                               const std::function<void(size_t, const Estimate&)>& onStep) {
    ModelAdequacyMonitor monitor(set, e.parameterNames());
    RunMetrics m = runEstimator(e, in, [&](size_t k, const Estimate& x) {
        monitor.update(in.t[k], x, std::isfinite(in.R[k]));
        if (onStep) onStep(k, x);
    });
    for (const auto& w : monitor.warnings()) m.warnings.push_back(w.text);
    return m;
}

} // namespace sma::est
