#include "calibration/nelder_mead.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <stdexcept>

#include "numerics/parallel_for.h"

namespace sma::cal {
namespace {

using Point = std::vector<double>;

enum class Move { Start, Reflect, Expand, ContractOutside, ContractInside, Shrink };

class Search {
public:
    Search(const BatchObjective& f, const NelderMeadOptions& o, const IterationFn& cb)
        : f_(f), o_(o), cb_(cb), n_(0) {}

    NelderMeadResult run(const Point& x0) {
        n_ = x0.size();
        if (n_ == 0) throw std::invalid_argument("Nelder-Mead: no variables");
        if (!o_.steps.empty() && o_.steps.size() != n_)
            throw std::invalid_argument("Nelder-Mead: steps must have one entry per variable");
        const double nd = static_cast<double>(n_);
        alpha_ = 1.0;
        gamma_ = 1.0 + 2.0 / nd;
        rho_ = 0.75 - 0.5 / nd;
        sigma_ = 1.0 - 1.0 / nd;
        if (n_ == 1) {  // Gao-Han degenerates at n = 1 (sigma 0); use the classic set
            gamma_ = 2.0;
            rho_ = 0.5;
            sigma_ = 0.5;
        }
        start(x0);
        std::string why = iterate();
        for (int r = 0; r < o_.restarts && why == "converged"; ++r) {
            const double before = f_of_[0];
            const Point best = x_[0];
            start(best);
            why = iterate();
            if (why == "converged" && before - f_of_[0] <= o_.fTol * std::abs(before)) break;
        }
        res_.stopReason = why;
        res_.converged = why == "converged";
        res_.x = x_[0];
        res_.f = f_of_[0];
        return res_;
    }

private:
    void evaluate(std::vector<Point>& pts, std::vector<double>& fs, std::vector<double> cutoffs = {}) {
        fs.assign(pts.size(), 0.0);
        cutoffs.resize(pts.size(), INFINITY);
        f_(pts, cutoffs, fs);
        for (double& v : fs)
            if (!std::isfinite(v)) v = INFINITY;
        res_.evaluations += static_cast<int>(pts.size());
    }

    void start(const Point& x0) {
        x_.assign(n_ + 1, x0);
        for (std::size_t i = 0; i < n_; ++i) x_[i + 1][i] += o_.steps.empty() ? o_.initialStep : o_.steps[i];
        std::vector<Point> pts = x_;
        evaluate(pts, f_of_);
        sortSimplex();
        last_ = Move::Start;
        if (res_.history.empty()) res_.history.push_back(f_of_[0]);
    }

    void sortSimplex() {
        std::vector<std::size_t> idx(n_ + 1);
        std::iota(idx.begin(), idx.end(), 0);
        std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return f_of_[a] < f_of_[b]; });
        std::vector<Point> x(n_ + 1);
        std::vector<double> f(n_ + 1);
        for (std::size_t i = 0; i <= n_; ++i) {
            x[i] = x_[idx[i]];
            f[i] = f_of_[idx[i]];
        }
        x_.swap(x);
        f_of_.swap(f);
    }

    double simplexSize() const {
        double s = 0;
        for (std::size_t i = 1; i <= n_; ++i)
            for (std::size_t j = 0; j < n_; ++j) s = std::max(s, std::abs(x_[i][j] - x_[0][j]));
        return s;
    }

    Point along(const Point& c, const Point& worst, double t) const {  // c + t (c - worst)
        Point p(n_);
        for (std::size_t j = 0; j < n_; ++j) p[j] = c[j] + t * (c[j] - worst[j]);
        return p;
    }

    void replaceWorst(const Point& p, double fp, Move m) {
        x_[n_] = p;
        f_of_[n_] = fp;
        last_ = m;
    }

    // Runs until converged or a limit; returns why it stopped.
    std::string iterate() {
        for (;;) {
            const double size = simplexSize();
            const double spread = f_of_[n_] - f_of_[0];
            if (size <= o_.xTol && spread <= o_.fTol * std::abs(f_of_[0])) return "converged";
            if (res_.iterations >= o_.maxIterations) return "max iterations";
            if (res_.evaluations >= o_.maxEvaluations) return "max evaluations";

            Point c(n_, 0.0);
            for (std::size_t i = 0; i < n_; ++i)
                for (std::size_t j = 0; j < n_; ++j) c[j] += x_[i][j] / static_cast<double>(n_);
            const Point& worst = x_[n_];
            const Point xr = along(c, worst, alpha_);
            const Point xe = along(c, worst, alpha_ * gamma_);
            const Point xoc = along(c, worst, alpha_ * rho_);
            const Point xic = along(c, worst, -rho_);

            // Reflection, plus one speculative point when there is a second worker.
            std::vector<Point> batch{xr};
            const bool speculateExpand = last_ == Move::Reflect || last_ == Move::Expand || last_ == Move::Start;
            if (o_.parallelism > 1) batch.push_back(speculateExpand ? xe : xic);
            // Cutoffs: r matters below the worst; a speculative expansion only below the best
            // (else the reflection is taken), the inside contraction only below the worst.
            std::vector<double> cut{f_of_[n_]};
            if (batch.size() > 1) cut.push_back(speculateExpand ? f_of_[0] : f_of_[n_]);
            std::vector<double> fb;
            evaluate(batch, fb, cut);
            const double fr = fb[0];
            double fe = NAN, fic = NAN;
            if (batch.size() > 1) (speculateExpand ? fe : fic) = fb[1];
            auto single = [&](const Point& p, double cutoff) {
                std::vector<Point> b{p};
                std::vector<double> fv;
                evaluate(b, fv, {cutoff});
                return fv[0];
            };

            if (fr < f_of_[0]) {
                if (std::isnan(fe)) fe = single(xe, fr);
                if (fe < fr) replaceWorst(xe, fe, Move::Expand);
                else replaceWorst(xr, fr, Move::Reflect);
            } else if (fr < f_of_[n_ - 1]) {
                replaceWorst(xr, fr, Move::Reflect);
            } else {
                bool shrink = false;
                if (fr < f_of_[n_]) {
                    const double foc = single(xoc, fr);
                    if (foc <= fr) replaceWorst(xoc, foc, Move::ContractOutside);
                    else shrink = true;
                } else {
                    if (std::isnan(fic)) fic = single(xic, f_of_[n_]);
                    if (fic < f_of_[n_]) replaceWorst(xic, fic, Move::ContractInside);
                    else shrink = true;
                }
                if (shrink) {
                    std::vector<Point> pts;
                    for (std::size_t i = 1; i <= n_; ++i) {
                        Point p(n_);
                        for (std::size_t j = 0; j < n_; ++j) p[j] = x_[0][j] + sigma_ * (x_[i][j] - x_[0][j]);
                        pts.push_back(p);
                    }
                    std::vector<double> fs;
                    evaluate(pts, fs);
                    for (std::size_t i = 1; i <= n_; ++i) {
                        x_[i] = pts[i - 1];
                        f_of_[i] = fs[i - 1];
                    }
                    last_ = Move::Shrink;
                }
            }
            sortSimplex();
            ++res_.iterations;
            res_.history.push_back(f_of_[0]);
            if (cb_) {
                NelderMeadIteration it;
                it.iteration = res_.iterations;
                it.evaluations = res_.evaluations;
                it.bestF = f_of_[0];
                it.bestX = &x_[0];
                it.simplexSize = simplexSize();
                cb_(it);
            }
        }
    }

    const BatchObjective& f_;
    const NelderMeadOptions& o_;
    const IterationFn& cb_;
    std::size_t n_;
    double alpha_ = 1, gamma_ = 2, rho_ = 0.5, sigma_ = 0.5;
    std::vector<Point> x_;
    std::vector<double> f_of_;
    Move last_ = Move::Start;
    NelderMeadResult res_;
};

} // namespace

NelderMeadResult nelderMead(const BatchObjective& f, const std::vector<double>& x0, const NelderMeadOptions& options,
                            const IterationFn& onIteration) {
    Search s(f, options, onIteration);
    return s.run(x0);
}

BatchObjective parallelBatch(std::vector<PointObjective> workers) {
    if (workers.empty()) throw std::invalid_argument("parallelBatch: no workers");
    auto w = std::make_shared<std::vector<PointObjective>>(std::move(workers));
    return [w](const std::vector<std::vector<double>>& xs, const std::vector<double>& cutoffs,
               std::vector<double>& fs) {
        fs.resize(xs.size());
        auto cutoff = [&](std::size_t i) { return i < cutoffs.size() ? cutoffs[i] : INFINITY; };
        numerics::parallelFor(w->size(), xs.size(),
                              [&](std::size_t worker, std::size_t i) { fs[i] = (*w)[worker](xs[i], cutoff(i)); });
    };
}

} // namespace sma::cal
