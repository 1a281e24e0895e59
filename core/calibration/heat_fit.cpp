#include "calibration/heat_fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "calibration/calibration_input.h"
#include "calibration/calibration_record.h"
#include "calibration/nelder_mead.h"
#include "numerics/parallel_for.h"
#include "sim/plant_simulator.h"

namespace sma::cal {
namespace {

std::string label(const std::string& s) { return s.empty() ? std::string("<recording>") : s; }

// The searched coefficients of a convection model, as pointers into a ConvectionParams.
struct CoefficientMap {
    std::vector<std::string> keys;
    std::vector<double ConvectionParams::*> plain;  // for h0, h1, alpha1
    std::vector<std::pair<QuadraticH ConvectionParams::*, double QuadraticH::*>> quad;
    std::vector<bool> isQuad;

    static CoefficientMap of(ConvectionModel m) {
        CoefficientMap c;
        auto addPlain = [&](const char* k, double ConvectionParams::*f) {
            c.keys.emplace_back(k);
            c.plain.push_back(f);
            c.quad.emplace_back(nullptr, nullptr);
            c.isQuad.push_back(false);
        };
        auto addQuad = [&](const std::string& k, QuadraticH ConvectionParams::*q, double QuadraticH::*f) {
            c.keys.push_back(k);
            c.plain.push_back(nullptr);
            c.quad.emplace_back(q, f);
            c.isQuad.push_back(true);
        };
        switch (m) {
        case ConvectionModel::QuadraticT:
            addPlain("h0_W_per_mm2K", &ConvectionParams::h0);
            addPlain("h1_W_per_mm2K_per_C2", &ConvectionParams::h1);
            break;
        case ConvectionModel::LinearAlpha:
            addPlain("h0_W_per_mm2K", &ConvectionParams::h0);
            addPlain("alpha1_per_C", &ConvectionParams::alpha1);
            break;
        case ConvectionModel::HeatingCooling:
            for (auto [side, q] : {std::pair{"heating", &ConvectionParams::heating},
                                   std::pair{"cooling", &ConvectionParams::cooling}}) {
                addQuad(std::string(side) + ".a0_W_per_mm2K", q, &QuadraticH::a0);
                addQuad(std::string(side) + ".b0_W_per_mm2K_per_C", q, &QuadraticH::b0);
                addQuad(std::string(side) + ".c0_W_per_mm2K_per_C2", q, &QuadraticH::c0);
            }
            break;
        }
        return c;
    }
    std::size_t size() const { return keys.size(); }
    double& at(ConvectionParams& p, std::size_t i) const {
        return isQuad[i] ? (p.*(quad[i].first)).*(quad[i].second) : p.*(plain[i]);
    }
    double get(const ConvectionParams& p, std::size_t i) const { return at(const_cast<ConvectionParams&>(p), i); }
};

// The convection with its scale folded into the coefficients (the scale multiplies all of h).
ConvectionParams folded(ConvectionParams c) {
    const CoefficientMap map = CoefficientMap::of(c.model);
    for (std::size_t i = 0; i < map.size(); ++i)
        if (!(c.model == ConvectionModel::LinearAlpha && map.keys[i] == "alpha1_per_C")) map.at(c, i) *= c.scale;
    c.scale = 1.0;
    return c;
}

MaterialParams withConvection(MaterialParams p, SystemKind system, const ConvectionParams& c) {
    if (system == SystemKind::Beam) p.beam.convection = c;
    else p.convection = c;
    return p;
}

// One worker's simulator: the bias is built once (the beam tabulates its elastica) and cloned
// into a model per evaluation, because only the convection changes between evaluations.
class OpenLoopRunner {
public:
    OpenLoopRunner(const HeatFitInput& in, const MaterialParams& p, SystemKind system, double substep,
                   const CalibrationControl* control)
        : in_(in), p_(p), system_(system), substep_(substep), control_(control), bias_(makeBiasSystem(p, system)) {}

    // Sum of squared displacement errors; fills delta (if given) with the model's displacement.
    // Stops early (returning the partial sum, already above it) once the sum exceeds cutoff.
    double sse(const ConvectionParams& c, std::vector<double>* delta, double cutoff = INFINITY) const {
        PlantSimulator sim(SmaModel(withConvection(p_, system_, c), bias_->clone()), substep_);
        const SmaModel& model = sim.model();
        const double d0 = model.displacementAbs(sim.state().sigma);
        const std::size_t n = in_.t_s.size();
        if (delta) delta->assign(n, NAN);
        double se = 0;
        sim.advance(0.0, in_.V_sma_V[0]);
        for (std::size_t k = 0; k < n; ++k) {
            if (k > 0) sim.advance(in_.t_s[k] - in_.t_s[0] - sim.time(), in_.V_sma_V[k - 1], in_.V_sma_V[k]);
            const double sigma = sim.state().sigma;
            if (!std::isfinite(sigma) || !std::isfinite(sim.state().T)) return INFINITY;
            const double d = model.displacementAbs(sigma) - d0;
            if (delta) (*delta)[k] = d;
            const double m = in_.delta_meas_mm[k];
            if (std::isfinite(m)) se += (d - m) * (d - m);
            if (se > cutoff) return se;
            if (control_ && (k & 511) == 511) control_->throwIfCancelled();
        }
        return se;
    }

private:
    const HeatFitInput& in_;
    const MaterialParams& p_;
    SystemKind system_;
    double substep_;
    const CalibrationControl* control_;
    std::unique_ptr<BiasSystem> bias_;
};

struct ErrorStats {
    double objective = 0, rmse = 0, maxErr = 0;
};
ErrorStats stats(const std::vector<double>& model, const std::vector<double>& meas) {
    ErrorStats s;
    double se = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < model.size(); ++k) {
        if (!std::isfinite(meas[k])) continue;
        const double e = std::isfinite(model[k]) ? model[k] - meas[k] : INFINITY;
        se += e * e;
        s.maxErr = std::max(s.maxErr, std::abs(e));
        ++n;
    }
    s.objective = std::sqrt(se);
    s.rmse = n ? std::sqrt(se / n) : NAN;
    return s;
}

} // namespace

HeatFitInput heatFitInputFromRecording(const Recording& rec) {
    HeatFitInput in;
    in.source = rec.source;
    if (!rec.column("delta_meas_mm")) {
        std::string has;
        for (const auto& c : rec.columns) has += (has.empty() ? "" : ", ") + c;
        throw RecordingError(label(rec.source), 0, 0, 0,
                             "missing column delta_meas_mm: the heat fit compares the open-loop model with the "
                             "measured displacement (the file has: " +
                                 (has.empty() ? std::string("none") : has) + ")");
    }
    requireColumns(rec, {"t_s", "V_sma_V"}, rec.source);
    in.t_s = *rec.column("t_s");
    in.V_sma_V = *rec.column("V_sma_V");
    in.delta_meas_mm = *rec.column("delta_meas_mm");
    requireFinite(in.t_s, "t_s", rec.source);
    requireFinite(in.V_sma_V, "V_sma_V", rec.source);
    return in;
}

ConvectionParams thesisTable41Initial() {
    ConvectionParams c;
    c.model = ConvectionModel::HeatingCooling;
    c.heating = {1.8e-4, 1e-6, 1e-8};
    c.cooling = {2e-4, 1e-6, 1e-8};
    return c;
}

ConvectionParams convectionOf(const MaterialParams& p, SystemKind system) {
    if (system == SystemKind::Beam && p.beam.convection) return *p.beam.convection;
    return p.convection;
}

std::vector<double> openLoopDisplacement(const HeatFitInput& in, const MaterialParams& p, SystemKind system,
                                         const ConvectionParams& c, double substep_s) {
    OpenLoopRunner r(in, p, system, substep_s, nullptr);
    std::vector<double> d;
    r.sse(c, &d);
    return d;
}

namespace {

// Eigen-decomposition of a small symmetric matrix (row-major n x n, n <= 6 here):
// A = V diag(w) V^T, V's columns the eigenvectors (row-major), w ascending.
void symmetricEigen(const std::vector<double>& A, std::size_t n, std::vector<double>& V, std::vector<double>& w) {
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const auto size = static_cast<Eigen::Index>(n);
    const Eigen::SelfAdjointEigenSolver<RowMajor> solver(Eigen::Map<const RowMajor>(A.data(), size, size));
    V.resize(n * n);
    Eigen::Map<RowMajor>(V.data(), size, size) = solver.eigenvectors();
    w.assign(solver.eigenvalues().begin(), solver.eigenvalues().end());
}

// Iterations, evaluations and the objective history over all stages and cycles.
struct FitLedger {
    int iterations = 0, evaluations = 0;
    std::vector<double> history;
};

struct StageOutcome {
    std::vector<double> u;
    double f = 0;
    bool converged = false;
    std::string stopReason;
};

// One stage at one plant sub-step: cycles of probe (J = d delta / d u), whitening, Gauss-Newton
// trial and at most 10 n Nelder-Mead iterations in the whitened coordinates, each cycle starting
// where the last ended, until a cycle gains less than the stage's tolerance. Re-probing matters
// because the metric of the start is wrong far from it (h enters the heat balance nonlinearly).
class HeatFitStage {
public:
    HeatFitStage(const HeatFitInput& in, const MaterialParams& p, const HeatFitOptions& o, double substep,
                 const CalibrationControl& control, const ConvectionParams& start, const CoefficientMap& map,
                 const std::vector<std::size_t>& free)
        : in_(in), o_(o), control_(control), start_(start), map_(map), free_(free), n_(free.size()) {
        for (int w = 0; w < std::max(1, o.workers); ++w)
            runners_.push_back(std::make_shared<OpenLoopRunner>(in, p, o.system, substep, &control));
        for (std::size_t k = 0; k < in.t_s.size(); ++k)
            if (std::isfinite(in.delta_meas_mm[k])) rows_.push_back(k);
    }

    ConvectionParams params(const std::vector<double>& u) const {
        ConvectionParams c = start_;
        for (std::size_t j = 0; j < n_; ++j) map_.at(c, free_[j]) = map_.get(start_, free_[j]) * std::exp(u[j]);
        return c;
    }
    std::shared_ptr<OpenLoopRunner> runner(std::size_t i) const { return runners_[i]; }

    StageOutcome run(const std::vector<double>& uStart, std::size_t stageIndex, std::size_t stageCount,
                     FitLedger& ledger) {
        stageIndex_ = stageIndex;
        stageCount_ = stageCount;
        within_ = 0;
        StageOutcome out;
        out.u = uStart;
        const int itStart = ledger.iterations, evStart = ledger.evaluations;
        for (;;) {
            const int itLeft = o_.maxIterations - (ledger.iterations - itStart);
            const int evLeft = o_.maxEvaluations - (ledger.evaluations - evStart);
            if (itLeft <= 0) {
                out.stopReason = "max iterations";
                break;
            }
            if (evLeft <= 0) {
                out.stopReason = "max evaluations";
                break;
            }
            double fStart = 0;
            out.u = cycle(out.u, itLeft, evLeft, ledger, fStart, out.f);
            // No real gain in a whole cycle: the simplex sits at the minimum (or on the jitter the
            // zone logic leaves in the objective, see docs/calibration.md) - done either way.
            if (fStart - out.f <= stageTolerance() * fStart) {
                out.converged = true;
                out.stopReason = "converged";
                break;
            }
        }
        return out;
    }

private:
    // The coarse stage only has to get near; its own optimum is off by its sub-step error anyway.
    double stageTolerance() const {
        const bool last = stageIndex_ + 1 == stageCount_;
        return last ? o_.relTolerance : std::max(o_.relTolerance, kCoarseTolerance);
    }
    static constexpr double kProbe = 0.02;            // ln units: central differences at +-2 %
    static constexpr double kCoarseTolerance = 0.03;  // the coarse stage ends below 3 % gain per cycle
    static constexpr double kMaxLn = 7.0;   // coefficients stay within e^+-7 (x1100) of the start

    // The Gauss-Newton normal equations at uStart, H = J^T J and g = J^T r, from central differences
    // of the displacement (2n + 1 plant runs side by side); fStart is objective 4.4 there.
    struct NormalEquations {
        std::vector<double> H, g;
    };
    NormalEquations probe(const std::vector<double>& uStart, FitLedger& ledger, double& fStart) {
        const std::size_t n = n_;
        // Displacements at the start and a probe step along each coordinate, side by side.
        // Central differences: d[1 + 2j] at +probe, d[2 + 2j] at -probe along coordinate j.
        std::vector<std::vector<double>> d(2 * n + 1);
        std::vector<double> sse(2 * n + 1);
        numerics::parallelFor(static_cast<std::size_t>(std::max(1, o_.workers)), 2 * n + 1, [&](std::size_t w, std::size_t i) {
            std::vector<double> u = uStart;
            if (i > 0) u[(i - 1) / 2] += (i % 2 == 1 ? kProbe : -kProbe);
            sse[i] = runners_[w]->sse(params(u), &d[i]);
        });
        ledger.evaluations += static_cast<int>(2 * n + 1);
        fStart = std::sqrt(sse[0]);
        std::vector<std::vector<double>> J(n, std::vector<double>(rows_.size()));
        std::vector<double> r0(rows_.size());
        bool finite = std::isfinite(fStart);
        for (std::size_t a = 0; a < rows_.size(); ++a) {
            const std::size_t k = rows_[a];
            r0[a] = d[0][k] - in_.delta_meas_mm[k];
            for (std::size_t j = 0; j < n; ++j) {
                J[j][a] = (d[1 + 2 * j][k] - d[2 + 2 * j][k]) / (2.0 * kProbe);
                finite = finite && std::isfinite(J[j][a]);
            }
        }
        if (!finite)
            throw std::invalid_argument(label(in_.source) +
                                        ": the open-loop model does not run with these convection coefficients (the "
                                        "displacement is not finite)");
        NormalEquations ne{std::vector<double>(n * n), std::vector<double>(n, 0.0)};
        std::vector<double>& H = ne.H;
        std::vector<double>& g = ne.g;
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t j = 0; j < n; ++j) {
                double h = 0;
                for (std::size_t a = 0; a < rows_.size(); ++a) h += J[i][a] * J[j][a];
                H[i * n + j] = h;
            }
            for (std::size_t a = 0; a < rows_.size(); ++a) g[i] += J[i][a] * r0[a];
        }
        return ne;
    }

    // T = V L^-1/2 and b = L^-1/2 V^T g of J^T J = V L V^T: in z = T^-1 (u - uStart) the sum of
    // squares is ~ SSE0 + 2 b.z + |z|^2, a round valley.
    struct Whitening {
        std::vector<double> T, b;
    };
    Whitening whiten(const NormalEquations& ne) const {
        const std::size_t n = n_;
        const std::vector<double>& H = ne.H;
        const std::vector<double>& g = ne.g;
        // Whitening of the Gauss-Newton metric J^T J = V L V^T; near-null directions are floored
        // so the simplex cannot take absurd steps along what the data do not determine.
        std::vector<double> V, lambda;
        symmetricEigen(H, n, V, lambda);
        const double lmax = std::max(*std::max_element(lambda.begin(), lambda.end()), 1e-300);
        for (double& l : lambda) l = std::max(l, 1e-10 * lmax);
        Whitening w{std::vector<double>(n * n), std::vector<double>(n, 0.0)};
        std::vector<double>& T = w.T;
        std::vector<double>& b = w.b;
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < n; ++j) T[i * n + j] = V[i * n + j] / std::sqrt(lambda[j]);
        for (std::size_t j = 0; j < n; ++j) {
            for (std::size_t i = 0; i < n; ++i) b[j] += V[i * n + j] * g[i];
            b[j] /= std::sqrt(lambda[j]);
        }
        return w;
    }

    // The simplex of one cycle: its budget, an edge as long as the Gauss-Newton step (no edge moving
    // a coefficient by more than 50 %), and tolerances measured against the objective itself.
    NelderMeadOptions simplexOptions(int itLeft, int evLeft, double gnLength, double fRef,
                                     const std::vector<double>& T) const {
        const std::size_t n = n_;
        NelderMeadOptions nmo;
        nmo.maxIterations = std::min(itLeft, static_cast<int>(10 * n));
        nmo.maxEvaluations = std::max(1, evLeft - static_cast<int>(n + 2));
        nmo.parallelism = o_.workers;
        nmo.restarts = 0;  // the next cycle is the restart
        // In z a unit step adds ~1 mm^2 to the sum of squares near the optimum, so the simplex
        // edge and the tolerances are measured against the objective itself.
        const double edge = std::max(0.5 * gnLength, 0.02 * fRef);
        nmo.xTol = std::max(o_.simplexTolerance * fRef, 1e-12);
        nmo.fTol = stageTolerance();
        nmo.steps.assign(n, edge);
        for (std::size_t j = 0; j < n; ++j) {  // no edge moves a coefficient by more than 50 %
            double col = 0;
            for (std::size_t i = 0; i < n; ++i) col = std::max(col, std::abs(T[i * n + j]));
            if (col > 0) nmo.steps[j] = std::min(nmo.steps[j], std::log(1.5) / col);
        }
        return nmo;
    }

    std::vector<double> cycle(const std::vector<double>& uStart, int itLeft, int evLeft, FitLedger& ledger,
                              double& fStart, double& fEnd) {
        const std::size_t n = n_;
        const Whitening w = whiten(probe(uStart, ledger, fStart));
        const std::vector<double>& T = w.T;
        const std::vector<double>& b = w.b;
        auto toU = [uStart, T, n](const std::vector<double>& z) {
            std::vector<double> u = uStart;
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t j = 0; j < n; ++j) u[i] += T[i * n + j] * z[j];
            return u;
        };
        std::vector<PointObjective> objectives;
        for (auto& runner : runners_)
            objectives.push_back([this, runner, toU](const std::vector<double>& z, double cutoff) -> double {
                const std::vector<double> u = toU(z);
                for (double v : u)
                    if (!(std::abs(v) <= kMaxLn)) return INFINITY;
                return std::sqrt(runner->sse(params(u), nullptr, cutoff * cutoff));  // 4.4
            });
        const BatchObjective batch = parallelBatch(std::move(objectives));

        // Start from the better of uStart and its Gauss-Newton step z = -b.
        double gnLength = 0;
        for (double v : b) gnLength += v * v;
        gnLength = std::sqrt(gnLength);
        std::vector<std::vector<double>> trial(1, std::vector<double>(n));
        for (std::size_t j = 0; j < n; ++j) trial[0][j] = -b[j];
        std::vector<double> fTrial;
        batch(trial, {fStart}, fTrial);
        ledger.evaluations += 1;
        std::vector<double> z0(n, 0.0);
        double fRef = fStart;
        if (fTrial[0] < fRef) {
            fRef = fTrial[0];
            z0 = trial[0];
        }

        const NelderMeadOptions nmo = simplexOptions(itLeft, evLeft, gnLength, fRef, T);
        const double logEdge = std::log(*std::max_element(nmo.steps.begin(), nmo.steps.end()));
        const double logTol = std::log(nmo.xTol);
        const int itBase = ledger.iterations, evBase = ledger.evaluations;
        auto onIteration = [&](const NelderMeadIteration& it) {
            control_.throwIfCancelled();
            ledger.history.push_back(it.bestF);
            CalibrationProgress pr;
            pr.stage = static_cast<int>(stageIndex_) + 1;
            pr.stages = static_cast<int>(stageCount_);
            pr.step = itBase + it.iteration;
            pr.evaluations = evBase + it.evaluations;
            pr.objective = it.bestF;
            // The simplex shrinks roughly geometrically from its edge to xTol: a usable estimate,
            // kept monotone over the cycles of the stage.
            const double bySize =
                it.simplexSize > 0 && logEdge > logTol ? (logEdge - std::log(it.simplexSize)) / (logEdge - logTol) : 1.0;
            within_ = std::max(within_, std::clamp(bySize, 0.0, 1.0));
            pr.fraction = std::min(0.99, (static_cast<double>(stageIndex_) + within_) / static_cast<double>(stageCount_));
            control_.report(pr);
        };
        if (ledger.history.empty()) ledger.history.push_back(fStart);
        const NelderMeadResult nm = nelderMead(batch, z0, nmo, onIteration);
        ledger.iterations += nm.iterations;
        ledger.evaluations += nm.evaluations;
        fEnd = nm.f;
        return toU(nm.x);
    }

    const HeatFitInput& in_;
    const HeatFitOptions& o_;
    const CalibrationControl& control_;
    const ConvectionParams& start_;
    const CoefficientMap& map_;
    const std::vector<std::size_t>& free_;
    std::size_t n_;
    std::vector<std::size_t> rows_;
    std::vector<std::shared_ptr<OpenLoopRunner>> runners_;
    std::size_t stageIndex_ = 0, stageCount_ = 1;
    double within_ = 0;
};

} // namespace

HeatFitResult fitHeatTransfer(const HeatFitInput& in, const MaterialParams& p, const HeatFitOptions& o,
                              const CalibrationControl& control) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string src = label(in.source);
    const std::size_t n = in.t_s.size();
    if (in.V_sma_V.size() != n || in.delta_meas_mm.size() != n)
        throw std::invalid_argument(src + ": t_s, V_sma_V and delta_meas_mm have different lengths");
    requireFinite(in.t_s, "t_s", in.source);
    requireFinite(in.V_sma_V, "V_sma_V", in.source);
    for (std::size_t k = 1; k < n; ++k)
        if (!(in.t_s[k] >= in.t_s[k - 1]))
            throw std::invalid_argument(src + ": column t_s, data row " + std::to_string(k + 1) + ": time goes backwards");
    std::vector<double> measured;
    for (double d : in.delta_meas_mm)
        if (std::isfinite(d)) measured.push_back(d);
    requireAtLeast(measured.size(), 10, "the heat fit (values of delta_meas_mm)", in.source);
    requireNotConstant(measured, "delta_meas_mm", in.source);
    if (!(o.substep_s > 0)) throw std::invalid_argument("heat fit: the plant sub-step must be > 0 s");

    HeatFitResult r;
    r.system = o.system;
    HeatFitStart start = o.start;
    if (start == HeatFitStart::Auto)
        start = o.system == SystemKind::Beam ? HeatFitStart::ThesisTable41Initial : HeatFitStart::ParameterSet;
    r.start = folded(start == HeatFitStart::ThesisTable41Initial ? thesisTable41Initial() : convectionOf(p, o.system));
    const CoefficientMap map = CoefficientMap::of(r.start.model);
    std::vector<std::size_t> free;
    for (std::size_t i = 0; i < map.size(); ++i) {
        const double v = map.get(r.start, i);
        if (!std::isfinite(v)) throw std::invalid_argument("heat fit: start value of " + map.keys[i] + " is not finite");
        if (v > 0) free.push_back(i);
    }
    if (free.empty())
        throw std::invalid_argument("heat fit: every convection coefficient starts at 0 or below; the search scales "
                                    "them (ln c) and needs positive start values");
    withConvection(p, o.system, r.start).validateOrThrow();
    control.throwIfCancelled();

    std::vector<double> substeps;
    for (double h : o.coarseSubsteps_s)
        if (h > o.substep_s && (substeps.empty() || h < substeps.back())) substeps.push_back(h);
    substeps.push_back(o.substep_s);
    std::vector<double> u(free.size(), 0.0);
    std::shared_ptr<OpenLoopRunner> finalRunner;
    FitLedger ledger;
    for (std::size_t s = 0; s < substeps.size(); ++s) {
        HeatFitStage stage(in, p, o, substeps[s], control, r.start, map, free);
        const StageOutcome out = stage.run(u, s, substeps.size(), ledger);
        u = out.u;
        r.converged = out.converged;
        r.stopReason = out.stopReason;
        ++r.stages;
        if (s + 1 == substeps.size()) {
            r.fitted = stage.params(u);
            finalRunner = stage.runner(0);
        }
    }
    r.iterations = ledger.iterations;
    r.evaluations = ledger.evaluations;
    r.objectiveHistory = ledger.history;
    for (std::size_t i = 0; i < map.size(); ++i) {
        HeatCoefficient c;
        c.key = map.keys[i];
        c.start = map.get(r.start, i);
        c.fitted = map.get(r.fitted, i);
        c.fixed = std::find(free.begin(), free.end(), i) == free.end();
        r.coefficients.push_back(c);
    }

    r.t_s = in.t_s;
    r.delta_meas_mm = in.delta_meas_mm;
    finalRunner->sse(r.start, &r.delta_before_mm);
    finalRunner->sse(r.fitted, &r.delta_after_mm);
    const ErrorStats before = stats(r.delta_before_mm, in.delta_meas_mm);
    const ErrorStats after = stats(r.delta_after_mm, in.delta_meas_mm);
    r.objective_before_mm = before.objective;
    r.objective_after_mm = after.objective;
    r.rmse_before_mm = before.rmse;
    r.rmse_after_mm = after.rmse;
    r.max_err_before_mm = before.maxErr;
    r.max_err_after_mm = after.maxErr;
    r.measured = measured.size();
    CalibrationProgress done;
    done.fraction = 1.0;
    done.stage = done.stages = r.stages;
    done.step = r.iterations;
    done.evaluations = r.evaluations;
    done.objective = r.objective_after_mm;
    control.report(done);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

json::Value toJson(const HeatFitResult& r) {
    json::Value j;
    j.set("max_err_before_mm", r.max_err_before_mm);
    j.set("max_err_after_mm", r.max_err_after_mm);
    j.set("rmse_before_mm", r.rmse_before_mm);
    j.set("rmse_after_mm", r.rmse_after_mm);
    j.set("iterations", r.iterations);
    j.set("objective_before_mm", r.objective_before_mm);
    j.set("objective_after_mm", r.objective_after_mm);
    j.set("system", toString(r.system));
    const CoefficientMap map = CoefficientMap::of(r.fitted.model);
    for (std::size_t i = 0; i < map.size(); ++i) j.set(map.keys[i], map.get(r.fitted, i));
    j.set("convection", convectionJson(r.fitted));
    j.set("start_convection", convectionJson(r.start));
    json::Value coeffs;
    for (const auto& c : r.coefficients) {
        json::Value e;
        e.set("start", c.start);
        e.set("fitted", c.fitted);
        if (c.fixed) e.set("fixed", true);
        coeffs.set(c.key, e);
    }
    j.set("coefficients", coeffs);
    j.set("evaluations", r.evaluations);
    j.set("converged", r.converged);
    j.set("stop_reason", r.stopReason);
    j.set("samples_measured", static_cast<double>(r.measured));
    j.set("seconds", r.seconds);
    return j;
}

MaterialParams applyHeatFit(const MaterialParams& p, const HeatFitResult& r, const std::string& from) {
    MaterialParams out = withConvection(p, r.system, r.fitted);
    json::Value res = toJson(r);
    json::Value prev = convectionJson(convectionOf(p, r.system));
    res.set("previous_convection", prev);
    appendCalibrationRecord(out, "heat", from, res);
    return out;
}

} // namespace sma::cal
