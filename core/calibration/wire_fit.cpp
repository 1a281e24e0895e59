#include "calibration/wire_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "calibration/calibration_input.h"
#include "calibration/calibration_record.h"
#include "io/recording_params.h"
#include "model/wire_deviation.h"
#include "sim/plant_simulator.h"

namespace sma::cal {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct ParamInfo {
    const char* key;
    const char* unit;
    bool logScale;  // the fitted coordinate is ln(value / start)
};

// In WireParam order.
constexpr ParamInfo kInfo[kWireParams] = {
    {"rhoA_ohm_mm", "ohm mm", true},       {"rhoM_ohm_mm", "ohm mm", true},
    {"R_series_ohm", "ohm", false},        {"sigma0_MPa", "MPa", false},
    {"h_scale", "x set", true},            {"cv_scale", "x set", true},
    {"T_shift_C", "degC", false},          {"stiffness_scale", "x set", true},
    {"lambda_J_per_mm3", "J/mm^3", true},  {"eps_l", "", true},
};

std::string label(const std::string& s) { return s.empty() ? std::string("<recording>") : s; }

// The value of parameter i at the set (what x = 0 stands for).
double startValue(const MaterialParams& p, SystemKind system, int i) {
    switch (i) {
    case kRhoA: return p.material.rhoA;
    case kRhoM: return p.material.rhoM;
    case kRseries: return p.R_series_ohm;
    case kSigma0: return system == SystemKind::Beam && p.beam.initial ? p.beam.initial->sigma0 : p.initial.sigma0;
    case kTshift: return 0.0;
    case kLambda: return p.material.lambda;
    case kEpsL: return p.material.eps_l;
    default: return 1.0;  // the scales
    }
}

double valueOf(double start, int i, double x) { return kInfo[i].logScale ? start * std::exp(x) : start + x; }

// One run of the model over one recording: R at the terminals and the displacement from the start.
struct Trace {
    std::vector<double> R, delta;
    bool finite = true;
};

Trace simulate(const WireFitInput& in, const MaterialParams& set, SystemKind system, double substep,
               const CalibrationControl& control) {
    Trace tr;
    const std::size_t n = in.t_s.size();
    tr.R.assign(n, kNaN);
    tr.delta.assign(n, kNaN);
    try {
        PlantSimulator sim(SmaModel(set, system), substep);
        sim.advance(0.0, in.V_sma_V[0]);
        for (std::size_t k = 0; k < n; ++k) {
            if (k > 0) sim.advance(in.t_s[k] - in.t_s[0] - sim.time(), in.V_sma_V[k - 1], in.V_sma_V[k]);
            const PlantSample s = sim.sample();
            if (!std::isfinite(s.R_ohm) || !std::isfinite(s.delta_mm)) {
                tr.finite = false;
                return tr;
            }
            tr.R[k] = s.R_ohm;
            tr.delta[k] = s.delta_mm;
            if ((k & 1023) == 1023) control.throwIfCancelled();
        }
    } catch (const CalibrationCancelled&) {
        throw;
    } catch (const std::exception&) {
        tr.finite = false;  // a parameter vector the model cannot run (e.g. a sub-step blow-up)
    }
    return tr;
}

// The problem: records, set, free parameters, priors and the current noise levels.
class WireProblem {
public:
    WireProblem(const std::vector<WireFitInput>& in, const MaterialParams& p, const WireFitOptions& o,
                ResistivityModel model, const CalibrationControl& control)
        : in_(in), p_(p), o_(o), model_(model), control_(control) {
        const ParameterUncertainty& u = p.uncertainty;
        const double sd[kWireParams] = {o.rho_rel_sd,
                                        o.rho_rel_sd,
                                        o.Rs_sd_ohm >= 0 ? o.Rs_sd_ohm : u.R_series_sd_ohm,
                                        o.sigma0_sd_MPa,
                                        o.h_rel_sd >= 0 ? o.h_rel_sd : u.h_rel_sd,
                                        o.Cv_rel_sd >= 0 ? o.Cv_rel_sd : u.Cv_rel_sd,
                                        o.T_sd_C >= 0 ? o.T_sd_C : u.transformation_T_sd_C,
                                        o.stiffness_rel_sd >= 0 ? o.stiffness_rel_sd : u.stiffness_rel_sd,
                                        o.lambda_rel_sd,
                                        o.epsL_rel_sd};
        for (int i = 0; i < kWireParams; ++i) {
            priorSd_[i] = sd[i];
            const bool fixedByUser = std::find(o.fixed.begin(), o.fixed.end(), kInfo[i].key) != o.fixed.end();
            const bool unscalable = kInfo[i].logScale && !(startValue(p, o.system, i) > 0);
            if (!fixedByUser && !unscalable && sd[i] > 0) free_.push_back(i);
            fixed_[i] = fixedByUser || unscalable || !(sd[i] > 0);
        }
        for (const auto& r : in) {
            sR_ = std::max(sR_, r.noiseR_ohm);
            for (std::size_t k = 0; k < r.t_s.size(); ++k) {
                nR_ += std::isfinite(r.R_meas_ohm[k]);
                nD_ += std::isfinite(r.delta_meas_mm[k]);
            }
        }
    }

    int n() const { return int(free_.size()); }
    std::size_t m() const { return nR_ + nD_ + free_.size(); }
    const std::vector<int>& freeParams() const { return free_; }
    double priorSd(int i) const { return priorSd_[i]; }
    bool isFixed(int i) const { return fixed_[i]; }
    std::size_t samplesR() const { return nR_; }
    std::size_t samplesDelta() const { return nD_; }
    double sR() const { return sR_; }
    double sDelta() const { return sD_; }
    ResistivityModel model() const { return model_; }

    std::vector<double> full(const Eigen::VectorXd& z) const {
        std::vector<double> x(kWireParams, 0.0);
        for (int j = 0; j < n(); ++j) x[std::size_t(free_[j])] = z[j];
        return x;
    }

    // The whitened residuals [R / s_R; δ / s_δ; prior] at z; empty when the model did not run.
    Eigen::VectorXd residuals(const Eigen::VectorXd& z) const {
        const MaterialParams set = wireAt(p_, o_.system, full(z), model_);
        Eigen::VectorXd r(static_cast<Eigen::Index>(m()));
        Eigen::Index row = 0, rowD = Eigen::Index(nR_);
        for (const auto& rec : in_) {
            const Trace tr = simulate(rec, set, o_.system, o_.substep_s, control_);
            if (!tr.finite) return {};
            for (std::size_t k = 0; k < rec.t_s.size(); ++k) {
                if (std::isfinite(rec.R_meas_ohm[k])) r[row++] = (tr.R[k] - rec.R_meas_ohm[k]) / sR_;
                if (std::isfinite(rec.delta_meas_mm[k])) r[rowD++] = (tr.delta[k] - rec.delta_meas_mm[k]) / sD_;
            }
        }
        for (int j = 0; j < n(); ++j) r[rowD + j] = z[j] / priorSd_[free_[j]];
        return r;
    }

    // The noise levels that maximise the likelihood at z (the residuals' rms), floored.
    void reestimateNoise(const Eigen::VectorXd& r) {
        const double ssR = r.head(Eigen::Index(nR_)).squaredNorm() * sR_ * sR_;
        const double ssD = r.segment(Eigen::Index(nR_), Eigen::Index(nD_)).squaredNorm() * sD_ * sD_;
        if (nR_ > 0) sR_ = std::max(1e-4, std::sqrt(ssR / double(nR_)));
        if (nD_ > 0) sD_ = std::max(1e-4, std::sqrt(ssD / double(nD_)));
    }

    // Data rms in physical units at r (whitened with the current noise).
    double rmsR(const Eigen::VectorXd& r) const {
        return nR_ ? r.head(Eigen::Index(nR_)).norm() * sR_ / std::sqrt(double(nR_)) : kNaN;
    }
    double rmsDelta(const Eigen::VectorXd& r) const {
        return nD_ ? r.segment(Eigen::Index(nR_), Eigen::Index(nD_)).norm() * sD_ / std::sqrt(double(nD_)) : kNaN;
    }
    double maxDelta(const Eigen::VectorXd& r) const {
        return nD_ ? r.segment(Eigen::Index(nR_), Eigen::Index(nD_)).cwiseAbs().maxCoeff() * sD_ : kNaN;
    }

private:
    const std::vector<WireFitInput>& in_;
    const MaterialParams& p_;
    const WireFitOptions& o_;
    ResistivityModel model_;
    const CalibrationControl& control_;
    double priorSd_[kWireParams] = {};
    bool fixed_[kWireParams] = {};
    std::vector<int> free_;
    std::size_t nR_ = 0, nD_ = 0;
    double sR_ = 0, sD_ = 0.01;  // first pass: the recording's stated R noise and a laser's 0.01 mm
};

// Central-difference Jacobian of the residuals, its 2n runs spread over the workers. Steps of a
// tenth of each prior sd: wide enough to average over the sub-step's zone-entry jitter.
Eigen::MatrixXd jacobian(const WireProblem& pr, const Eigen::VectorXd& z, std::size_t m, int workers, int& runs) {
    const int n = pr.n();
    Eigen::MatrixXd J(Eigen::Index(m), n);
    std::atomic<int> next{0};
    std::atomic<bool> failed{false};
    std::exception_ptr error;
    std::mutex errorMutex;
    auto work = [&] {
        try {
            for (int j = next++; j < n; j = next++) {
                const double h = 0.1 * pr.priorSd(pr.freeParams()[std::size_t(j)]);
                Eigen::VectorXd zp = z, zm = z;
                zp[j] += h;
                zm[j] -= h;
                const Eigen::VectorXd rp = pr.residuals(zp), rm = pr.residuals(zm);
                if (rp.size() == 0 || rm.size() == 0) {
                    failed = true;
                    continue;
                }
                J.col(j) = (rp - rm) / (2.0 * h);
            }
        } catch (...) {
            std::lock_guard<std::mutex> lock(errorMutex);
            error = std::current_exception();
        }
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < std::max(1, std::min(workers, n)); ++w) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    runs += 2 * n;
    if (failed) throw std::runtime_error("calibrate wire: the model does not run next to the current parameters");
    return J;
}

struct LmOutcome {
    Eigen::VectorXd z, r;
    Eigen::MatrixXd J;
    int iterations = 0;
    bool converged = false;
};

// Levenberg-Marquardt (Marquardt's diagonal scaling) from z0 on the whitened residuals.
LmOutcome levenbergMarquardt(const WireProblem& pr, Eigen::VectorXd z, const WireFitOptions& o, int& runs,
                             const CalibrationControl& control, const std::function<void(int, double)>& progress) {
    LmOutcome out;
    Eigen::VectorXd r = pr.residuals(z);
    ++runs;
    if (r.size() == 0) throw std::runtime_error("calibrate wire: the model does not run at the parameter set's values");
    double cost = r.squaredNorm(), mu = 1e-3;
    Eigen::MatrixXd J = jacobian(pr, z, pr.m(), o.workers, runs);
    for (int it = 1; it <= o.maxIterations; ++it) {
        control.throwIfCancelled();
        out.iterations = it;
        const Eigen::MatrixXd A = J.transpose() * J;
        const Eigen::VectorXd g = J.transpose() * r;
        bool accepted = false;
        Eigen::VectorXd step;
        for (int tries = 0; tries < 8 && !accepted; ++tries) {
            Eigen::MatrixXd Ad = A;
            Ad.diagonal() += mu * A.diagonal().cwiseMax(1e-12);
            step = -Ad.ldlt().solve(g);
            const Eigen::VectorXd zt = z + step;
            const Eigen::VectorXd rt = pr.residuals(zt);
            ++runs;
            const double ct = rt.size() ? rt.squaredNorm() : INFINITY;
            if (ct < cost) {
                const double gain = (cost - ct) / cost;
                z = zt, r = rt, cost = ct;
                mu = std::max(1e-9, mu / 3.0);
                accepted = true;
                if (progress) progress(it, cost);
                // Converged: the step moved no parameter by more than 0.1 % of its prior sd, or the
                // cost gained less than 1e-6 of itself.
                bool small = true;
                for (int j = 0; j < pr.n(); ++j)
                    small = small && std::abs(step[j]) < 0.001 * pr.priorSd(pr.freeParams()[std::size_t(j)]);
                if (small || gain < 1e-6) {
                    out.converged = true;
                }
            } else {
                mu *= 4.0;
            }
        }
        if (!accepted) {
            out.converged = true;  // no direction lowers the cost: at the mode to within the jitter
            break;
        }
        J = jacobian(pr, z, pr.m(), o.workers, runs);
        if (out.converged) break;
    }
    out.z = z;
    out.r = r;
    out.J = J;
    return out;
}

// The two passes from the set: the first with the stated noise, the second with the noise the
// first one's residuals show.
LmOutcome fitFromTheSet(WireProblem& pr, const WireFitOptions& o, const CalibrationControl& control, int modelIndex,
                        int models, WireModelFit& f, int& runs) {
    LmOutcome lm;
    for (int pass = 0; pass < 2; ++pass) {
        auto progress = [&](int it, double cost) {
            CalibrationProgress cp;
            cp.stage = modelIndex * 2 + pass + 1;
            cp.stages = models * 2;
            cp.step = it;
            cp.evaluations = runs;
            cp.objective = cost;
            cp.fraction = std::min(1.0, (double(cp.stage - 1) + double(it) / o.maxIterations) / cp.stages);
            control.report(cp);
        };
        lm = levenbergMarquardt(pr, pass == 0 ? Eigen::VectorXd::Zero(pr.n()) : lm.z, o, runs, control, progress);
        f.iterations += lm.iterations;
        if (pass == 0) pr.reestimateNoise(lm.r);
    }
    return lm;
}

// Other starts, one prior sd away in a fixed pattern of directions: a full and a partial cycle
// leave ridges along which a resistivity trades against the series resistance, or h against Cv
// and the temperatures. The local curvature at one mode cannot show a second, equally good mode;
// the starts can. Returns every mode found, the first the one from the set.
std::vector<LmOutcome> otherStarts(const WireProblem& pr, LmOutcome fromSet, const WireFitOptions& o,
                                   const CalibrationControl& control, WireModelFit& f, int& runs) {
    std::vector<LmOutcome> modes{std::move(fromSet)};
    for (int s = 0; s < o.extraStarts; ++s) {
        Eigen::VectorXd zs(pr.n());
        for (int j = 0; j < pr.n(); ++j) {
            const double sign = (s & 1) ? ((j % 2) ? -1.0 : 1.0) : 1.0;
            zs[j] = ((s & 2) ? -1.0 : 1.0) * sign * pr.priorSd(pr.freeParams()[std::size_t(j)]);
        }
        LmOutcome m = levenbergMarquardt(pr, zs, o, runs, control, {});
        f.iterations += m.iterations;
        modes.push_back(std::move(m));
    }
    return modes;
}

// Σ = (JᵀJ)⁻¹ at the best mode (J is whitened and has the prior's rows, so it has full rank),
// widened on the diagonal by the spread of every mode whose cost is within kEqualCost of it.
Eigen::MatrixXd posteriorCovariance(const WireProblem& pr, const std::vector<LmOutcome>& modes, const LmOutcome& best,
                                    WireModelFit& f) {
    constexpr double kEqualCost = 9.0;
    const Eigen::MatrixXd A = best.J.transpose() * best.J;
    Eigen::MatrixXd cov = A.ldlt().solve(Eigen::MatrixXd::Identity(pr.n(), pr.n()));
    const double bestCost = best.r.squaredNorm();
    for (const LmOutcome& m : modes) {
        if (m.r.squaredNorm() > bestCost + kEqualCost) continue;
        ++f.equalModes;
        for (int j = 0; j < pr.n(); ++j) {
            const double d = m.z[j] - best.z[j];
            cov(j, j) += d * d;  // the modes' spread on top of the local sd
        }
    }
    return cov;
}

// Every parameter of the fit: value, interval, spreads, identified or not.
void describeParameters(const WireProblem& pr, const MaterialParams& p, const WireFitOptions& o, const LmOutcome& best,
                        const Eigen::MatrixXd& cov, WireModelFit& f) {
    const std::vector<double> x = pr.full(best.z);
    for (int i = 0; i < kWireParams; ++i) {
        WireParameter w;
        w.key = kInfo[i].key;
        w.unit = kInfo[i].unit;
        w.start = startValue(p, o.system, i);
        w.priorSd = pr.priorSd(i);
        w.fixed = pr.isFixed(i);
        w.posteriorSd = w.priorSd;
        const auto it = std::find(pr.freeParams().begin(), pr.freeParams().end(), i);
        if (it != pr.freeParams().end()) {
            const auto j = Eigen::Index(it - pr.freeParams().begin());
            w.posteriorSd = std::sqrt(std::max(0.0, cov(j, j)));
        }
        const double xi = x[std::size_t(i)];
        w.fitted = valueOf(w.start, i, xi);
        w.lo95 = valueOf(w.start, i, xi - 1.96 * w.posteriorSd);
        w.hi95 = valueOf(w.start, i, xi + 1.96 * w.posteriorSd);
        if (i == kRseries) {  // as wireAt applies it: leads cannot subtract
            w.fitted = std::max(0.0, w.fitted);
            w.lo95 = std::max(0.0, w.lo95);
            w.hi95 = std::max(0.0, w.hi95);
        }
        w.identified = !w.fixed && w.posteriorSd < 0.5 * w.priorSd;
        f.params.push_back(w);
    }
}

WireModelFit fitModel(const std::vector<WireFitInput>& in, const MaterialParams& p, const WireFitOptions& o,
                      ResistivityModel model, const CalibrationControl& control, int modelIndex, int models) {
    WireProblem pr(in, p, o, model, control);
    if (pr.n() == 0) throw std::invalid_argument("calibrate wire: every parameter is fixed: nothing to fit");
    WireModelFit f;
    f.model = model;
    int runs = 0;
    {
        const Eigen::VectorXd r0 = pr.residuals(Eigen::VectorXd::Zero(pr.n()));
        if (r0.size() == 0) throw std::runtime_error("calibrate wire: the model does not run at the set's values");
        f.rmseR_before_ohm = pr.rmsR(r0);
        f.rmseDelta_before_mm = pr.rmsDelta(r0);
    }
    const std::vector<LmOutcome> modes =
        otherStarts(pr, fitFromTheSet(pr, o, control, modelIndex, models, f, runs), o, control, f, runs);
    std::size_t bestMode = 0;
    for (std::size_t k = 1; k < modes.size(); ++k)
        if (modes[k].r.squaredNorm() < modes[bestMode].r.squaredNorm()) bestMode = k;
    const LmOutcome& lm = modes[bestMode];
    const Eigen::MatrixXd cov = posteriorCovariance(pr, modes, lm, f);
    f.sR_ohm = pr.sR();
    f.sDelta_mm = pr.sDelta();
    f.rmseR_after_ohm = pr.rmsR(lm.r);
    f.rmseDelta_after_mm = pr.rmsDelta(lm.r);
    f.maxDelta_after_mm = pr.maxDelta(lm.r);
    f.converged = lm.converged;
    f.runs = runs;
    f.samplesR = pr.samplesR();
    f.samplesDelta = pr.samplesDelta();
    // Laplace: ln Z = ln L(mode) + ln prior(mode) + ½ ln det(2π Σ) with the local Σ; the constants
    // common to both resistivity models (2π, the prior's normalisation) are left out.
    const Eigen::MatrixXd A = lm.J.transpose() * lm.J;
    const double logDetCov = -A.ldlt().vectorD().array().log().sum();
    f.logEvidence = -0.5 * lm.r.squaredNorm() - double(pr.samplesR()) * std::log(pr.sR()) -
                    double(pr.samplesDelta()) * std::log(pr.sDelta()) + 0.5 * logDetCov;
    describeParameters(pr, p, o, lm, cov, f);
    return f;
}

// The fitted coordinates of a fit's parameters (0 = the set).
std::vector<double> fittedVector(const WireModelFit& f) {
    std::vector<double> x(kWireParams, 0.0);
    for (int i = 0; i < kWireParams; ++i) {
        const WireParameter& w = f.params[std::size_t(i)];
        x[std::size_t(i)] = kInfo[i].logScale ? (w.start > 0 ? std::log(w.fitted / w.start) : 0.0) : w.fitted - w.start;
    }
    return x;
}

const char* modelName(ResistivityModel m) { return m == ResistivityModel::Mixture ? "mixture" : "modified"; }

} // namespace

const std::vector<std::string>& wireParamKeys() {
    static const std::vector<std::string> keys = [] {
        std::vector<std::string> k;
        for (const auto& i : kInfo) k.emplace_back(i.key);
        return k;
    }();
    return keys;
}

WireFitInput wireFitInputFromRecording(const Recording& rec) {
    WireFitInput in;
    in.source = rec.source;
    requireColumns(rec, {"t_s", "V_sma_V", "R_meas_ohm", "delta_meas_mm"}, rec.source);
    in.t_s = *rec.column("t_s");
    in.V_sma_V = *rec.column("V_sma_V");
    in.R_meas_ohm = *rec.column("R_meas_ohm");
    in.delta_meas_mm = *rec.column("delta_meas_mm");
    requireFinite(in.t_s, "t_s", rec.source);
    requireFinite(in.V_sma_V, "V_sma_V", rec.source);
    std::size_t nR = 0, nD = 0;
    std::vector<double> d;
    for (std::size_t k = 0; k < in.t_s.size(); ++k) {
        nR += std::isfinite(in.R_meas_ohm[k]);
        if (std::isfinite(in.delta_meas_mm[k])) ++nD, d.push_back(in.delta_meas_mm[k]);
    }
    requireAtLeast(nR, 10, "finite R_meas_ohm values", label(rec.source));
    requireAtLeast(nD, 10, "finite delta_meas_mm values (the laser)", label(rec.source));
    requireNotConstant(d, "delta_meas_mm", label(rec.source));
    // The stated R noise, read as every reader reads it (strict; an error names the file and key).
    in.noiseR_ohm = std::sqrt(measurementVarianceOfRecording(rec, in.noiseR_ohm * in.noiseR_ohm));
    return in;
}

MaterialParams wireAt(const MaterialParams& p, SystemKind system, const std::vector<double>& x, ResistivityModel model) {
    ModelAdjust a;
    a.hScale = std::exp(x[kHScale]);
    a.cvScale = std::exp(x[kCvScale]);
    a.dTtr_C = x[kTshift];
    a.Rseries_ohm = x[kRseries];
    a.stiffScale = std::exp(x[kStiffness]);
    MaterialParams q = deviated(p, system, a);
    // Leads and contacts cannot subtract resistance: the series resistance stops at 0 (the fit then
    // sees no gain below it and stays at the bound).
    q.R_series_ohm = std::max(0.0, q.R_series_ohm);
    q.resistivity = model;
    q.material.rhoA *= std::exp(x[kRhoA]);
    q.material.rhoM *= std::exp(x[kRhoM]);
    if (system == SystemKind::Beam && q.beam.initial) q.beam.initial->sigma0 += x[kSigma0];
    else q.initial.sigma0 += x[kSigma0];
    q.material.lambda *= std::exp(x[kLambda]);
    q.material.eps_l *= std::exp(x[kEpsL]);
    return q;
}

WireFitResult fitWire(const std::vector<WireFitInput>& in, const MaterialParams& p, const WireFitOptions& o,
                      const CalibrationControl& control) {
    const auto t0 = std::chrono::steady_clock::now();
    if (in.empty()) throw std::invalid_argument("calibrate wire: no recording given");
    for (const auto& r : in) {
        const std::size_t n = r.t_s.size();
        if (r.V_sma_V.size() != n || r.R_meas_ohm.size() != n || r.delta_meas_mm.size() != n || n < 10)
            throw std::invalid_argument(label(r.source) + ": the columns have different lengths or fewer than 10 rows");
    }
    if (!(o.substep_s > 0) || o.substep_s > 0.1) throw std::invalid_argument("calibrate wire: substep must be in (0, 0.1] s");
    WireFitResult res;
    res.system = o.system;
    for (const auto& r : in) res.sources.push_back(r.source);
    std::vector<ResistivityModel> models{p.resistivity};
    if (o.chooseModel)
        models.push_back(p.resistivity == ResistivityModel::Mixture ? ResistivityModel::Modified
                                                                    : ResistivityModel::Mixture);
    for (std::size_t k = 0; k < models.size(); ++k)
        res.candidates.push_back(fitModel(in, p, o, models[k], control, int(k), int(models.size())));
    std::size_t best = 0;
    for (std::size_t k = 1; k < res.candidates.size(); ++k)
        if (res.candidates[k].logEvidence > res.candidates[best].logEvidence) best = k;
    res.logEvidenceMargin = 0;
    for (std::size_t k = 0; k < res.candidates.size(); ++k)
        if (k != best)
            res.logEvidenceMargin = res.candidates[best].logEvidence - res.candidates[k].logEvidence;
    // Undecided (a Bayes factor below e^3 ~ 20): keep the set's model, whose fit is candidates[0].
    res.modelDecided = res.candidates.size() == 1 || res.logEvidenceMargin >= 3.0;
    res.chosen = res.modelDecided ? res.candidates[best] : res.candidates[0];
    for (const auto& w : res.chosen.params)
        if (!w.identified) res.notIdentified.push_back(w.key);
    res.samplesR = res.chosen.samplesR;
    res.samplesDelta = res.chosen.samplesDelta;
    {
        const WireFitInput& first = in.front();
        const Trace before = simulate(first, wireAt(p, o.system, std::vector<double>(kWireParams, 0.0), p.resistivity),
                                      o.system, o.substep_s, control);
        const Trace after = simulate(first, wireAt(p, o.system, fittedVector(res.chosen), res.chosen.model), o.system,
                                     o.substep_s, control);
        res.overlay = {first.t_s,      first.R_meas_ohm, before.R,    after.R,
                       first.delta_meas_mm, before.delta,  after.delta};
    }
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
}

MaterialParams applyWireFit(const MaterialParams& p, const WireFitResult& r, const std::vector<std::string>& from) {
    MaterialParams q = wireAt(p, r.system, fittedVector(r.chosen), r.chosen.model);
    // What is still unknown goes to the uncertainty section the estimators read: the posterior
    // spreads, in the section's own terms (ln scales as relative sds), but never below what a
    // calibration can promise for a later session (ambient, air flow and the mounting move h, T and
    // the contacts from day to day; WireFitOptions::floor*), so the estimator keeps learning.
    const auto& w = r.chosen.params;
    const WireFitOptions floors;
    q.uncertainty.h_rel_sd = std::max(floors.floorH_rel, w[kHScale].posteriorSd);
    q.uncertainty.Cv_rel_sd = std::max(floors.floorCv_rel, w[kCvScale].posteriorSd);
    q.uncertainty.transformation_T_sd_C = std::max(floors.floorT_C, w[kTshift].posteriorSd);
    q.uncertainty.R_series_sd_ohm = std::max(floors.floorRs_ohm, w[kRseries].posteriorSd);
    q.uncertainty.stiffness_rel_sd = std::max(p.uncertainty.stiffness_rel_sd, w[kStiffness].posteriorSd);
    // The constants selfsense takes as exact: their posterior spreads (the resistivities' ln sd,
    // the wider of the two; at least 0.2 % and 1 MPa, the wire's temperature coefficient and a
    // remounting), and whether the evidence decided the resistance model.
    q.uncertainty.rho_rel_sd = std::max({0.002, w[kRhoA].posteriorSd, w[kRhoM].posteriorSd});
    q.uncertainty.sigma0_sd_MPa = std::max(1.0, w[kSigma0].posteriorSd);
    q.uncertainty.resistance_model_known = r.modelDecided;
    std::string fromList;
    for (const auto& f : from) fromList += (fromList.empty() ? "" : ", ") + f;
    appendCalibrationRecord(q, "wire", fromList, toJson(r));
    return q;
}

json::Value toJson(const WireFitResult& r) {
    auto fitJson = [](const WireModelFit& f) {
        json::Value j;
        j.set("resistivity_model", modelName(f.model));
        j.set("log_evidence", f.logEvidence);
        j.set("noise_R_ohm", f.sR_ohm);
        j.set("noise_delta_mm", f.sDelta_mm);
        j.set("rmse_R_before_ohm", f.rmseR_before_ohm);
        j.set("rmse_R_after_ohm", f.rmseR_after_ohm);
        j.set("rmse_delta_before_mm", f.rmseDelta_before_mm);
        j.set("rmse_delta_after_mm", f.rmseDelta_after_mm);
        j.set("max_delta_after_mm", f.maxDelta_after_mm);
        j.set("iterations", double(f.iterations));
        j.set("model_runs", double(f.runs));
        j.set("converged", f.converged);
        j.set("equal_modes", double(f.equalModes));
        json::Value ps;
        for (const auto& w : f.params) {
            json::Value pj;
            pj.set("start", w.start);
            pj.set("fitted", w.fitted);
            pj.set("lo95", w.lo95);
            pj.set("hi95", w.hi95);
            pj.set("prior_sd", w.priorSd);
            pj.set("posterior_sd", w.posteriorSd);
            pj.set("identified", w.identified);
            pj.set("fixed", w.fixed);
            ps.set(w.key, pj);
        }
        j.set("parameters", ps);
        return j;
    };
    json::Value j = fitJson(r.chosen);
    j.set("system", toString(r.system));
    j.set("model_decided", r.modelDecided);
    j.set("log_evidence_margin", r.logEvidenceMargin);
    json::Array cands;
    for (const auto& c : r.candidates) cands.emplace_back(fitJson(c));
    j.set("candidates", cands);
    json::Array ni;
    for (const auto& k : r.notIdentified) ni.emplace_back(k);
    j.set("not_identified", ni);
    j.set("samples_R", double(r.samplesR));
    j.set("samples_delta", double(r.samplesDelta));
    j.set("seconds", r.seconds);
    return j;
}

} // namespace sma::cal
