#include "calibration/heat_fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "calibration/calibration_input.h"
#include "calibration/calibration_record.h"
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
    double sse(const ConvectionParams& c, std::vector<double>* delta) const {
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
    {
        MaterialParams check = withConvection(p, o.system, r.start);
        check.validateOrThrow();
    }

    const int workers = std::max(1, o.workers);
    std::vector<std::shared_ptr<OpenLoopRunner>> runners;
    for (int w = 0; w < workers; ++w)
        runners.push_back(std::make_shared<OpenLoopRunner>(in, p, o.system, o.substep_s, &control));
    auto toParams = [&](const std::vector<double>& u) {
        ConvectionParams c = r.start;
        for (std::size_t j = 0; j < free.size(); ++j) map.at(c, free[j]) = map.get(r.start, free[j]) * std::exp(u[j]);
        return c;
    };
    std::vector<PointObjective> pointObjectives;
    for (int w = 0; w < workers; ++w) {
        auto runner = runners[static_cast<std::size_t>(w)];
        pointObjectives.push_back([runner, toParams](const std::vector<double>& u) {
            return std::sqrt(runner->sse(toParams(u), nullptr));  // 4.4
        });
    }
    const BatchObjective batch = parallelBatch(std::move(pointObjectives));

    NelderMeadOptions search = o.search;
    search.parallelism = workers;
    const double logXTol = std::log(std::max(search.xTol, 1e-12));
    const double logStep = std::log(std::max(search.steps.empty() ? search.initialStep : search.steps[0], 1e-12));
    auto onIteration = [&](const NelderMeadIteration& it) {
        control.throwIfCancelled();
        CalibrationProgress pr;
        pr.step = it.iteration;
        pr.evaluations = it.evaluations;
        pr.objective = it.bestF;
        // The simplex shrinks roughly geometrically from the start step to xTol: a usable estimate.
        const double bySize = it.simplexSize > 0 ? (logStep - std::log(it.simplexSize)) / (logStep - logXTol) : 1.0;
        const double byCount = std::max(static_cast<double>(it.iteration) / search.maxIterations,
                                        static_cast<double>(it.evaluations) / search.maxEvaluations);
        pr.fraction = std::clamp(std::max(bySize, byCount), 0.0, 0.99);
        control.report(pr);
    };
    control.throwIfCancelled();
    const NelderMeadResult nm = nelderMead(batch, std::vector<double>(free.size(), 0.0), search, onIteration);
    r.fitted = toParams(nm.x);
    r.iterations = nm.iterations;
    r.evaluations = nm.evaluations;
    r.converged = nm.converged;
    r.stopReason = nm.stopReason;
    r.objectiveHistory = nm.history;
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
    runners[0]->sse(r.start, &r.delta_before_mm);
    runners[0]->sse(r.fitted, &r.delta_after_mm);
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
    done.step = r.iterations;
    done.evaluations = r.evaluations;
    done.objective = r.objective_after_mm;
    control.report(done);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

namespace {
json::Value convectionObject(const ConvectionParams& c) {
    // The same layout as a parameter file's convection object (material_params.cpp).
    json::Value o;
    switch (c.model) {
    case ConvectionModel::QuadraticT:
        o.set("model", "quadratic-T");
        o.set("h0_W_per_mm2K", c.h0);
        o.set("h1_W_per_mm2K_per_C2", c.h1);
        break;
    case ConvectionModel::LinearAlpha:
        o.set("model", "linear-alpha");
        o.set("h0_W_per_mm2K", c.h0);
        o.set("alpha1_per_C", c.alpha1);
        break;
    case ConvectionModel::HeatingCooling: {
        o.set("model", "heating-cooling");
        for (auto [side, q] : {std::pair{"heating", &c.heating}, std::pair{"cooling", &c.cooling}}) {
            json::Value s;
            s.set("a0_W_per_mm2K", q->a0);
            s.set("b0_W_per_mm2K_per_C", q->b0);
            s.set("c0_W_per_mm2K_per_C2", q->c0);
            o.set(side, s);
        }
        break;
    }
    }
    if (c.scale != 1.0) o.set("scale", c.scale);
    return o;
}
} // namespace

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
    j.set("convection", convectionObject(r.fitted));
    j.set("start_convection", convectionObject(r.start));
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
    json::Value prev = convectionObject(convectionOf(p, r.system));
    res.set("previous_convection", prev);
    appendCalibrationRecord(out, "heat", from, res);
    return out;
}

} // namespace sma::cal
