#pragma once
// Nelder-Mead simplex search (the "simplex search algorithm" of thesis 4.4.4, ref. [93]), with
// the dimension-adaptive coefficients of Gao & Han (2012): reflection 1, expansion 1 + 2/n,
// contraction 0.75 - 1/(2n), shrink 1 - 1/n (the classic 1, 2, 1/2, 1/2 for n = 2).
//
// Parallel use: the objective is handed batches of points. With parallelism > 1 each iteration
// evaluates the reflection together with one speculative point - the expansion if the last
// move went well (reflect/expand), else the inside contraction - and a shrink evaluates its n
// points in one batch. Which point the method moves to is decided exactly as in the serial
// method, so the path and the result do not depend on the parallelism; only wall time does.
//
// Stops when the simplex is small (max coordinate distance to the best vertex <= xTol) AND flat
// (f_worst - f_best <= fTol |f_best|), or at maxIterations / maxEvaluations. After convergence it
// restarts `restarts` times from the best vertex with a fresh simplex (a collapsed simplex can
// stall away from the minimum); a restart that gains less than fTol ends the search.
// A non-finite objective value counts as +infinity (a point the model cannot run).
#include <functional>
#include <string>
#include <vector>

namespace sma::cal {

struct NelderMeadOptions {
    int maxIterations = 2000;
    int maxEvaluations = 6000;
    double xTol = 1e-4;
    double fTol = 1e-7;
    double initialStep = 0.1;          // simplex edge along each coordinate
    std::vector<double> steps;         // per coordinate (overrides initialStep) if not empty
    int restarts = 1;
    int parallelism = 1;               // > 1: speculative batches of 2 (see above)
};

struct NelderMeadIteration {
    int iteration = 0;
    int evaluations = 0;
    double bestF = 0;
    const std::vector<double>* bestX = nullptr;
    double simplexSize = 0;            // max coordinate distance to the best vertex
};

struct NelderMeadResult {
    std::vector<double> x;
    double f = 0;
    int iterations = 0;
    int evaluations = 0;
    bool converged = false;
    std::string stopReason;            // "converged", "max iterations", "max evaluations"
    std::vector<double> history;       // best f after each iteration (history[0]: the start simplex)
};

// fs[i] = f(xs[i]) for each point of the batch (fs has xs.size() entries on entry). The method
// only needs to know whether some points beat a threshold, so each comes with a cutoff: once
// f(xs[i]) is known to exceed cutoffs[i] the objective may stop early and return any value above
// it (an expensive simulation can quit half way). A cutoff of +infinity asks for the exact value.
// Values above their cutoff never become vertices, so the path is the same as with exact values.
using BatchObjective = std::function<void(const std::vector<std::vector<double>>& xs,
                                          const std::vector<double>& cutoffs, std::vector<double>& fs)>;
using IterationFn = std::function<void(const NelderMeadIteration&)>;

// Exceptions from the objective (e.g. a cancellation) propagate.
NelderMeadResult nelderMead(const BatchObjective& f, const std::vector<double>& x0, const NelderMeadOptions& options = {},
                            const IterationFn& onIteration = {});

// A batch objective over per-worker single-point objectives f(x, cutoff) (cutoff as above):
// worker w is only ever called from one thread at a time, so each may own its mutable state (a
// simulator). Batches of one run on the calling thread; larger ones on up to workers.size()
// threads (the calling one included).
using PointObjective = std::function<double(const std::vector<double>& x, double cutoff)>;
BatchObjective parallelBatch(std::vector<PointObjective> workers);

} // namespace sma::cal
