#include "estimators/particle_filter.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "estimators/offline_run.h"

namespace sma::est {

namespace {
// The components of theta the particles sample (R_s is each particle's Kalman filter's).
constexpr int kSampled[] = {0, 1, 2, 4};
}  // namespace

ParticleFilter::ParticleFilter(const SmaModel& model, const EstimatorSettings& settings, const ParticleFilterOptions& o)
    : model_(model), settings_(settings), opt_(o) {
    if (opt_.particles < 2) throw std::invalid_argument("pf: at least 2 particles");
    if (opt_.moveSteps < 0 || !(opt_.moveBudget >= 0) || !(opt_.moveScale > 0))
        throw std::invalid_argument("pf: move steps and budget >= 0, move scale > 0");
    const ParameterUncertainty& u = model_.params().uncertainty;
    priorSd_ << u.h_rel_sd, u.Cv_rel_sd, u.transformation_T_sd_C, u.R_series_sd_ohm, u.stiffness_rel_sd;
    const std::size_t n = static_cast<std::size_t>(opt_.particles);
    particles_.resize(n);
    spare_.resize(n);
    logW_.resize(n);
    w_.resize(n);
    reset();
}

ModelAdjust ParticleFilter::adjustOf(const Theta& th) {
    ModelAdjust a;
    a.hScale = std::exp(th(0));
    a.cvScale = std::exp(th(1));
    a.dTtr_C = th(2);
    a.Rseries_ohm = th(3);
    a.stiffScale = std::exp(th(4));
    return a;
}

// A particle at the first sample under its theta: the set's initial state, R_s at its prior.
void ParticleFilter::start(Particle& p) const {
    p.theta(3) = 0.0;  // R_s: the prior mean, with the prior variance
    p.rsMean = 0.0;
    p.rsVar = priorSd_(3) * priorSd_(3);
    p.a = adjustOf(p.theta);
    p.s = model_.initialState();
    p.delta0 = model_.displacementAbs(p.s.sigma, p.a);
    p.logLik = 0.0;
    observe(p);
}

void ParticleFilter::reset() {
    rng_.seed(opt_.seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    for (auto& p : particles_) {
        for (int i = 0; i < kTheta; ++i) p.theta(i) = priorSd_(i) * n01(rng_);
        start(p);
    }
    std::fill(logW_.begin(), logW_.end(), 0.0);
    std::fill(w_.begin(), w_.end(), 1.0 / double(particles_.size()));
    ess_ = double(particles_.size());
    estimate_ = Estimate{};
    estimate_.nParams = kTheta;
    started_ = false;
    history_.clear();
    rerun_ = 0;
    moves_ = proposed_ = accepted_ = 0;
}

void ParticleFilter::prepare(const EstimationInput& in) { history_.reserve(in.t.size()); }

// One RK4 sub-step with the status and memory frozen at its start: the plant's own scheme
// (sim/plant_simulator.cpp), so a particle is the simulated wire under its theta.
void ParticleFilter::substep(Particle& p, double h, double Va, double Vb) const {
    model_.beginStep(p.s, Va, p.a);
    const Transformation st = p.s.status;
    const PhaseMemory mem = p.s.mem;
    const double Vm = 0.5 * (Va + Vb);
    const double T0 = p.s.T, S0 = p.s.sigma;
    const ModelRates k1 = model_.rates(T0, S0, st, mem, Va, p.a);
    const ModelRates k2 = model_.rates(T0 + 0.5 * h * k1.dT, S0 + 0.5 * h * k1.dsigma, st, mem, Vm, p.a);
    const ModelRates k3 = model_.rates(T0 + 0.5 * h * k2.dT, S0 + 0.5 * h * k2.dsigma, st, mem, Vm, p.a);
    const ModelRates k4 = model_.rates(T0 + h * k3.dT, S0 + h * k3.dsigma, st, mem, Vb, p.a);
    p.s.T = T0 + h / 6.0 * (k1.dT + 2 * k2.dT + 2 * k3.dT + k4.dT);
    p.s.sigma = S0 + h / 6.0 * (k1.dsigma + 2 * k2.dsigma + 2 * k3.dsigma + k4.dsigma);
    model_.commitFractions(p.s, p.a);
}

// Through dt with the voltage linear from V0 to V1 (as the plant), then its R and displacement.
void ParticleFilter::advance(Particle& p, double dt, double V0, double V1) const {
    const double nd = std::ceil(dt / opt_.substep_s - 1e-9);
    const int n = nd >= 1.0 && nd <= 1e5 ? static_cast<int>(nd) : nd > 1e5 ? 100000 : 1;
    const double h = dt / n;
    for (int i = 0; i < n; ++i)
        substep(p, h, V0 + (V1 - V0) * (double(i) / n), V0 + (V1 - V0) * (double(i + 1) / n));
    observe(p);
}

void ParticleFilter::observe(Particle& p) const {
    p.R = model_.measuredResistance(p.s, p.a);
    p.delta = model_.displacementAbs(p.s.sigma, p.a) - p.delta0;
}

// The measurement of s: the log marginal likelihood over R_s (its increment of the particle's
// log-likelihood, returned), then R_s's Kalman update (R depends on it with slope 1).
double ParticleFilter::measure(Particle& p, const Sample& s) const {
    const double r = measurementVariance(s, settings_);
    const double e = s.R_meas_ohm - p.R, S = p.rsVar + r;
    if (!std::isfinite(e)) {
        p.logLik = -1e300;  // a wire the model could not integrate: never kept by a move
        return -1e300;
    }
    const double l = -0.5 * (std::log(S) + e * e / S);
    const double K = p.rsVar / S;
    p.rsMean += K * e;
    p.rsVar *= 1.0 - K;
    p.R += K * e;
    p.theta(3) = p.rsMean;
    p.a.Rseries_ohm = p.rsMean;
    p.logLik += l;
    return l;
}

// The particle under its theta through every sample filtered so far, as step() took them.
void ParticleFilter::rerun(Particle& p) const {
    start(p);
    for (std::size_t j = 0; j < history_.size(); ++j) {
        const Sample& s = history_[j];
        if (j > 0 && s.t_s - history_[j - 1].t_s > 0)
            advance(p, s.t_s - history_[j - 1].t_s, history_[j - 1].V_sma_V, s.V_sma_V);
        if (std::isfinite(s.R_meas_ohm)) measure(p, s);
    }
}

double ParticleFilter::logPrior(const Theta& th) const {
    double l = 0;
    for (int i : kSampled)
        if (priorSd_(i) > 0) l -= 0.5 * (th(i) / priorSd_(i)) * (th(i) / priorSd_(i));
    return l;
}

// A move at this sample costs moveSteps re-runs of the history per particle; taken while the
// re-runs stay within the budget.
bool ParticleFilter::moveAffordable() const {
    const double k = double(history_.size());
    return opt_.moveSteps > 0 && rerun_ + opt_.moveSteps * k <= opt_.moveBudget * k;
}

// Systematic resampling, then (moveSteps > 0) the Metropolis-Hastings move. The proposal's
// scale is the weighted cloud's covariance before resampling (the copies would understate it).
void ParticleFilter::resampleAndMove() {
    const std::size_t n = particles_.size();
    Theta mean = Theta::Zero();
    for (std::size_t i = 0; i < n; ++i) mean += w_[i] * particles_[i].theta;
    Eigen::Matrix<double, kTheta, kTheta> cov = Eigen::Matrix<double, kTheta, kTheta>::Zero();
    for (std::size_t i = 0; i < n; ++i) {
        const Theta d = particles_[i].theta - mean;
        cov += w_[i] * d * d.transpose();
    }
    cov.row(3).setZero();
    cov.col(3).setZero();
    // A floor of 1e-3 of the prior's spread keeps a cloud of a few distinct particles moving.
    cov.diagonal() += (1e-3 * priorSd_).cwiseAbs2();
    for (int i = 0; i < kTheta; ++i)
        if (!(priorSd_(i) > 0)) cov(i, i) = 1.0;  // stated as known (sd 0): never proposed (move())
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const double u0 = u01(rng_) / double(n);
    double c = w_[0];
    std::size_t j = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double u = u0 + double(i) / double(n);
        while (u > c && j + 1 < n) c += w_[++j];
        spare_[i] = particles_[j];
    }
    particles_.swap(spare_);
    std::fill(logW_.begin(), logW_.end(), 0.0);
    std::fill(w_.begin(), w_.end(), 1.0 / double(n));
    if (moveAffordable()) {
        const Eigen::Matrix<double, kTheta, kTheta> L = cov.llt().matrixL();
        for (int k = 0; k < opt_.moveSteps; ++k) move(L);
        ++moves_;
    }
}

// One Metropolis-Hastings step of every particle on prior x likelihood of the samples so far:
// a symmetric random walk over the sampled components, each proposal re-run from the start.
void ParticleFilter::move(const Eigen::Matrix<double, kTheta, kTheta>& L) {
    std::normal_distribution<double> n01(0.0, 1.0);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    Particle& q = spare_[0];
    for (auto& p : particles_) {
        Theta z = Theta::Zero();
        for (int i : kSampled) z(i) = priorSd_(i) > 0 ? n01(rng_) : 0.0;
        q.theta = p.theta + opt_.moveScale * (L * z);
        rerun(q);
        ++proposed_;
        const double logA = q.logLik + logPrior(q.theta) - p.logLik - logPrior(p.theta);
        if (std::log(u01(rng_)) < logA) {
            p = q;
            ++accepted_;
        }
    }
    rerun_ += double(history_.size());
}

const Estimate& ParticleFilter::step(const Sample& s) {
    const double dt = started_ ? s.t_s - lastT_ : 0.0;
    if (dt > 0)
        for (auto& p : particles_) advance(p, dt, lastV_, s.V_sma_V);
    started_ = true;
    lastT_ = s.t_s;
    lastV_ = s.V_sma_V;
    history_.push_back(s);
    estimate_.health = kf::Health::Skipped;
    // The prior predictive of R (the weights before this sample): innovation and NIS.
    double Rp = 0, vRp = 0;
    for (std::size_t i = 0; i < particles_.size(); ++i) Rp += w_[i] * particles_[i].R;
    for (std::size_t i = 0; i < particles_.size(); ++i) vRp += w_[i] * (particles_[i].R - Rp) * (particles_[i].R - Rp);
    estimate_.R_pred_ohm = Rp;
    estimate_.innov_ohm = std::isfinite(s.R_meas_ohm) ? s.R_meas_ohm - Rp : 0.0;
    estimate_.nis = std::isfinite(s.R_meas_ohm)
                        ? estimate_.innov_ohm * estimate_.innov_ohm / (vRp + measurementVariance(s, settings_))
                        : 0.0;
    if (std::isfinite(s.R_meas_ohm)) {
        double m = -std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < particles_.size(); ++i) {
            logW_[i] += measure(particles_[i], s);
            m = std::max(m, logW_[i]);
        }
        double sum = 0;
        for (std::size_t i = 0; i < particles_.size(); ++i) sum += w_[i] = std::exp(logW_[i] - m);
        double sum2 = 0;
        for (double& x : w_) {
            x /= sum;
            sum2 += x * x;
        }
        for (double& l : logW_) l -= m;
        ess_ = 1.0 / sum2;
        estimate_.health = kf::Health::Ok;
    }
    return publish(s);
}

const Estimate& ParticleFilter::publish(const Sample& s) {
    // The posterior moments of this sample (before the weights are used to resample).
    double d = 0, T = 0, sig = 0, xi = 0, xiS = 0;
    Theta th = Theta::Zero();
    for (std::size_t i = 0; i < particles_.size(); ++i) {
        const Particle& p = particles_[i];
        d += w_[i] * p.delta;
        T += w_[i] * p.s.T;
        sig += w_[i] * p.s.sigma;
        xi += w_[i] * p.s.xi;
        xiS += w_[i] * p.s.xiS;
        th += w_[i] * p.theta;
    }
    double vd = 0, vT = 0, vs = 0;
    Theta vth = Theta::Zero();
    for (std::size_t i = 0; i < particles_.size(); ++i) {
        const Particle& p = particles_[i];
        vd += w_[i] * (p.delta - d) * (p.delta - d);
        vT += w_[i] * (p.s.T - T) * (p.s.T - T);
        vs += w_[i] * (p.s.sigma - sig) * (p.s.sigma - sig);
        vth += w_[i] * (p.theta - th).cwiseAbs2();
        vth(3) += w_[i] * p.rsVar;  // R_s: each particle's own variance too
    }
    estimate_.t_s = s.t_s;
    estimate_.T_C = T;
    estimate_.sigma_MPa = sig;
    estimate_.xi = xi;
    estimate_.xiS = xiS;
    estimate_.delta_mm = d;
    estimate_.delta_sd_mm = std::sqrt(vd + opt_.deltaFloor_mm * opt_.deltaFloor_mm);
    estimate_.P_T = vT;
    estimate_.P_sigma = vs;
    const ModelAdjust a = adjustOf(th);
    estimate_.params = {a.hScale, a.cvScale, a.dTtr_C, a.Rseries_ohm, a.stiffScale, 0.0};
    estimate_.paramsSd = {a.hScale * std::sqrt(vth(0)), a.cvScale * std::sqrt(vth(1)), std::sqrt(vth(2)),
                          std::sqrt(vth(3)), a.stiffScale * std::sqrt(vth(4)), std::numeric_limits<double>::quiet_NaN()};
    estimate_.diverged = !std::isfinite(d);
    // Without a move, resampling only copies (the filter's old form, moveSteps = 0); with one, a
    // degenerate cloud waits for the budget rather than being copied.
    if (ess_ < opt_.essResample * double(particles_.size()) && (opt_.moveSteps == 0 || moveAffordable())) {
        resampleAndMove();
        ess_ = double(particles_.size());
    }
    return estimate_;
}

} // namespace sma::est
