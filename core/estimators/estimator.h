#pragma once
// The common face of every state estimator: fed one sample at a time (the measured wire
// voltage drives the heat balance, the measured resistance is the measurement), it returns
// the estimated state, the displacement it implies and its own health. The same object
// serves offline (recordings) and live (the worker thread); step() never allocates.
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "filters/kalman_types.h"
#include "model/material_params.h"
#include "model/sma_model.h"

namespace sma::est {

struct Sample {
    double t_s = 0;        // elapsed time; steps use the actual spacing (irregular is fine)
    double V_sma_V = 0;    // voltage across the wire terminals
    double R_meas_ohm = 0; // measured resistance (NaN: no measurement, time update only)
    // Variance of this R_meas_ohm, ohm^2, when the rig knows it (NaN: use EstimatorSettings::r).
    // The divider of 4.2 makes it strongly level-dependent: sd(R) ~ 1/V_T (docs/devices.md).
    double R_var_ohm2 = std::numeric_limits<double>::quiet_NaN();
};

inline constexpr int kMaxParams = 7;

// A parameter array that holds no values (all NaN), e.g. the sds of an estimator that has none.
inline std::array<double, kMaxParams> noParamValues() {
    std::array<double, kMaxParams> a;
    a.fill(std::numeric_limits<double>::quiet_NaN());
    return a;
}

struct Estimate {
    double t_s = 0;
    double T_C = 0, sigma_MPa = 0, xi = 0, xiS = 0;
    double delta_mm = 0;       // displacement from the start (the laser is zeroed there, 4.1)
    double delta_sd_mm = 0;    // 1-sigma of delta from the state covariance
    double R_pred_ohm = 0;     // predicted measurement (prior)
    double innov_ohm = 0, nis = 0;
    double P_T = 0, P_sigma = 0;
    int zone = 0;              // 0 passive, 1 reverse, 2 forward
    int nParams = 0;
    std::array<double, kMaxParams> params{};  // estimated parameters, named by parameterNames()
    // Their standard deviations, in the same units (NaN where the estimator has none, e.g. for
    // a probability): how sure the filter is of what it has learned.
    std::array<double, kMaxParams> paramsSd = noParamValues();
    kf::Health health = kf::Health::Ok;
    bool diverged = false;
};

struct EstimatorSettings {
    double q = 1e-6;           // process noise (Q = q I on [T, sigma], thesis 4.3.3)
    double r = 0.0025;         // measurement variance, ohm^2 (0.05 ohm sd of the rig: README)
    bool regenerateSigmaPoints = false;  // ukf: standard form instead of the thesis's reuse
};

// The measurement variance the update uses for s: the sample's own when it carries one, else r.
inline double measurementVariance(const Sample& s, const EstimatorSettings& settings) {
    return std::isfinite(s.R_var_ohm2) && s.R_var_ohm2 > 0 ? s.R_var_ohm2 : settings.r;
}

struct EstimationInput;  // offline_run.h

class Estimator {
public:
    virtual ~Estimator() = default;
    virtual std::string name() const = 0;
    virtual void reset() = 0;
    // Offline only, called by runEstimator after reset() with the whole record: an estimator
    // that uses every sample for each estimate (the "smoother") computes them here, and step()
    // then hands them out in order. The causal filters need nothing.
    virtual void prepare(const EstimationInput&) {}
    // Threads prepare() may use (the smoother's; a batch that runs several records side by side
    // sets 1). Causal filters use one whatever this says.
    virtual void setWorkerThreads(std::size_t) {}
    virtual const Estimate& step(const Sample& s) = 0;
    virtual std::vector<std::string> parameterNames() const { return {}; }
    // Last diagnostics (recoveries, divergence) of the Kalman machinery.
    virtual const kf::FilterDiagnostics& diagnostics() const { return diag_; }

protected:
    kf::FilterDiagnostics diag_;
};

// "selfsense" (recommended), "ekf-implicit", "ekf-explicit", "ukf", "ekf-varq", "ekf-aug", "openloop".
std::vector<std::string> estimatorNames();
// The estimators over a whole record, for offline analysis: "smoother" (the RTS smoother of
// selfsense; live it is selfsense) and "pf" (a resample-move particle filter over the same
// unknowns; causal, but 1-2 ms of CPU per sample).
std::vector<std::string> offlineEstimatorNames();
// makeEstimator also takes "ann:<net.json>": a network trained by `calibrate ann` (thesis 6.3).
inline constexpr const char* kAnnPrefix = "ann:";
std::unique_ptr<Estimator> makeEstimator(const std::string& name, const MaterialParams& params, SystemKind system,
                                         const EstimatorSettings& settings = {});
// The host's double-precision filter of the on-board form (issue 22's agreement, the firmware's
// fw_ekf.cpp): "ekf-explicit" as makeEstimator builds it, "ekf-aug" with the curvature term the
// board's S takes at a zone's first steps (AugPrior::zoneCurvature; docs/decisions.md 80).
std::unique_ptr<Estimator> makeOnboardFormEstimator(const std::string& name, const MaterialParams& params,
                                                    SystemKind system, const EstimatorSettings& settings = {});

} // namespace sma::est
