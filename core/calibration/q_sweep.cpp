#include "calibration/q_sweep.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "io/number_format.h"

namespace sma::cal {
namespace {
std::string label(const std::string& s) { return s.empty() ? std::string("<recording>") : s; }
} // namespace

std::vector<double> logGrid(double qMin, double qMax, int perDecade) {
    if (!(qMin > 0) || !std::isfinite(qMin)) throw std::invalid_argument("q grid: the smallest q must be > 0");
    if (!(qMax >= qMin) || !std::isfinite(qMax)) throw std::invalid_argument("q grid: the largest q must be >= the smallest");
    if (perDecade < 1) throw std::invalid_argument("q grid: at least 1 point per decade");
    const double decades = std::log10(qMax / qMin);
    const int n = static_cast<int>(std::floor(decades * perDecade + 1e-9));
    std::vector<double> g;
    g.reserve(static_cast<std::size_t>(n) + 1);
    for (int k = 0; k <= n; ++k) g.push_back(qMin * std::pow(10.0, static_cast<double>(k) / perDecade));
    return g;
}

QSweepResult sweepQ(const est::EstimationInput& input, const EstimatorFactory& factory, const QSweepOptions& options,
                    const CalibrationControl& control, const std::string& source) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!input.deltaMeas)
        throw std::invalid_argument(label(source) +
                                    ": the q sweep scores the filter against the measured displacement, but the "
                                    "recording has no delta_meas_mm column");
    std::size_t nMeas = 0;
    for (double d : *input.deltaMeas) nMeas += std::isfinite(d) ? 1 : 0;
    if (nMeas == 0) throw std::invalid_argument(label(source) + ": column delta_meas_mm holds no values");
    const std::vector<double> grid =
        options.grid.empty() ? logGrid(options.qMin, options.qMax, options.perDecade) : options.grid;
    for (double q : grid)
        if (!(q >= 0) || !std::isfinite(q)) throw std::invalid_argument("q grid: every q must be >= 0 and finite");

    QSweepResult r;
    // Built here, not in a worker, so a bad filter name fails before any thread starts.
    r.filter = factory(grid.front())->name();
    r.grid.resize(grid.size());

    std::atomic<std::size_t> next{0};
    std::atomic<bool> stop{false};
    std::mutex mu;
    std::exception_ptr error;
    int done = 0;
    const double thesisFactor = std::sqrt(2.0 / (static_cast<double>(nMeas) + 1.0));  // slip 14

    auto work = [&] {
        try {
            for (;;) {
                if (stop.load() || control.cancelled()) return;
                const std::size_t i = next.fetch_add(1);
                if (i >= grid.size()) return;
                std::unique_ptr<est::Estimator> e = factory(grid[i]);
                const est::RunMetrics m = est::runEstimator(*e, input, [&](std::size_t k, const est::Estimate&) {
                    if ((k & 255) == 0 && (stop.load(std::memory_order_relaxed) || control.cancelled()))
                        throw CalibrationCancelled();
                });
                QSweepPoint p;
                p.q = grid[i];
                p.rmse_mm = m.rmse_mm;
                p.rmse_thesis_mm = m.rmse_mm * thesisFactor;
                p.max_err_mm = m.max_err_mm;
                p.rmse_true_mm = m.rmse_true_mm;
                p.diverged = m.diverged || !std::isfinite(m.rmse_mm);
                std::lock_guard<std::mutex> lock(mu);
                r.grid[i] = p;
                ++done;
                CalibrationProgress pr;
                pr.fraction = static_cast<double>(done) / grid.size();
                pr.step = done;
                pr.evaluations = done;
                pr.objective = p.rmse_mm;
                pr.q = p.q;
                pr.index = i;
                control.report(pr);
            }
        } catch (...) {
            std::lock_guard<std::mutex> lock(mu);
            if (!error) error = std::current_exception();
            stop = true;
        }
    };
    const int nThreads = std::max(1, std::min<int>(options.workers, static_cast<int>(grid.size())));
    std::vector<std::thread> pool;
    for (int w = 1; w < nThreads; ++w) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    control.throwIfCancelled();
    if (error) std::rethrow_exception(error);

    bool any = false;
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < r.grid.size(); ++i) {
        const QSweepPoint& p = r.grid[i];
        if (p.diverged) continue;
        lo = std::min(lo, p.rmse_mm);
        hi = std::max(hi, p.rmse_mm);
        if (!any || p.rmse_mm < r.best_rmse_mm) {
            r.bestIndex = i;
            r.best_q = p.q;
            r.best_rmse_mm = p.rmse_mm;
            any = true;
        }
    }
    if (!any)
        throw std::invalid_argument(label(source) + ": filter '" + r.filter + "' diverged for every q of the grid");
    r.qInsensitive = r.grid.size() > 1 && hi - lo <= 1e-12 * std::max(1e-300, std::abs(hi));
    if (auto w = gridEdgeWarning(r, source)) r.warnings.push_back(*w);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

std::optional<std::string> gridEdgeWarning(const QSweepResult& r, const std::string& source) {
    if (r.qInsensitive || r.grid.size() < 2 || (r.bestIndex != 0 && r.bestIndex + 1 != r.grid.size())) return std::nullopt;
    const bool low = r.bestIndex == 0;
    return label(source) + ": the best q (" + formatBrief(r.best_q) + ") is at the " + (low ? "lower" : "upper") +
           " edge of the grid [" + formatBrief(r.grid.front().q) + ", " + formatBrief(r.grid.back().q) +
           "]: the optimum may lie " + (low ? "below" : "above") + " it; widen the grid (" + (low ? "--q-min" : "--q-max") +
           ")";
}

QSweepResult sweepQ(const est::EstimationInput& input, const std::string& filter, const MaterialParams& params,
                    SystemKind system, const est::EstimatorSettings& base, const QSweepOptions& options,
                    const CalibrationControl& control, const std::string& source) {
    EstimatorFactory factory = [&](double q) {
        est::EstimatorSettings s = base;
        s.q = q;
        return est::makeEstimator(filter, params, system, s);
    };
    return sweepQ(input, factory, options, control, source);
}

json::Value toJson(const QSweepResult& r) {
    auto num = [](double v) { return std::isfinite(v) ? json::Value(v) : json::Value(nullptr); };
    json::Value j;
    j.set("best_q", r.best_q);
    j.set("best_rmse_mm", r.best_rmse_mm);
    json::Array g;
    for (const auto& p : r.grid) {
        json::Value o;
        o.set("q", p.q);
        o.set("rmse_mm", num(p.rmse_mm));
        o.set("rmse_thesis_formula_mm", num(p.rmse_thesis_mm));
        o.set("max_err_mm", num(p.max_err_mm));
        if (std::isfinite(p.rmse_true_mm)) o.set("rmse_true_mm", p.rmse_true_mm);
        o.set("diverged", p.diverged);
        g.push_back(o);
    }
    j.set("grid", g);
    j.set("filter", r.filter);
    j.set("q_insensitive", r.qInsensitive);
    j.set("seconds", r.seconds);
    json::Array w;
    for (const auto& x : r.warnings) w.emplace_back(x);
    j.set("warnings", w);
    return j;
}

} // namespace sma::cal
