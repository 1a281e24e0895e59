#pragma once
// How much the resistance record can tell about the wire's uncertain parameters, and the
// displacement accuracy that information allows: the Cramér–Rao bound of the `selfsense`
// estimation problem (design note docs/selfsense-estimator.md, "Identifiability and the
// Cramér–Rao bound").
//
// The parameters are those `selfsense` learns, in its own parametrisation (ModelAdjust,
// model/sma_model.h):
//   theta = [ln h-scale, ln Cv-scale, dTtr (°C, common shift of As/Af/Ms/Mf), R_s (Ω), ln Ks-scale],
// and three constants of the wire it takes from the set (issue 19: what a wire gets wrong):
//   [ln ρA-scale, ln ρM-scale (3.43), σ0 (MPa, the mounting pre-stress of the initial state)].
// selfsense's own prior cases hold the last three known; the "wire" cases say what the record
// could tell if they were unknown too.
// The plant is deterministic given theta, the known initial state and the known input
// voltage, and the resistance is measured with white Gaussian noise of variance r. So the
// Fisher information of the record R_0..R_{n-1} is
//     J = S_R^T S_R / r,      S_R(k, j) = dR_k / dtheta_j,
// with the sensitivities taken by central differences of the noiseless plant. Adding the
// estimator's Gaussian priors P0 gives the Bayesian (van Trees) information J_B = J + P0^-1,
// evaluated at the plant's true theta. The displacement delta_k is a function of theta too,
// so any estimator of it that uses the record has (linearised)
//     E[(delta_hat_k - delta_k)^2] >= g_k^T J_B^-1 g_k,   g_k = d delta_k / d theta,
// and sqrt(mean_k g_k^T J_B^-1 g_k) is a lower bound on the displacement RMSE that the
// parameter uncertainty causes (the batch bound: a smoother that has seen the whole record).
// A causal filter at sample k has only seen R_0..R_k: the causal bound applies the running
// J_B(k) = P0^-1 + sum_{j<=k} s_j s_j^T / r at sample k (the posterior CRB of a deterministic
// system), which is the fair yardstick for a filter.
//
// Not a hot path: a few plant runs per parameter (the plant runs ~4600x real time).
#include <Eigen/Dense>

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "model/material_params.h"
#include "model/parameter_uncertainty.h"
#include "model/sma_model.h"
#include "waveform/waveform.h"

namespace sma::analysis {

inline constexpr int kThetaSize = 8;
using ThetaVec = Eigen::Matrix<double, kThetaSize, 1>;
using ThetaMat = Eigen::Matrix<double, kThetaSize, kThetaSize>;
enum ThetaIndex { kLnH = 0, kLnCv = 1, kDTtr = 2, kRs = 3, kLnKs = 4, kLnRhoA = 5, kLnRhoM = 6, kSigma0 = 7 };
inline constexpr int kLearnedSize = 5;  // the first five: what selfsense learns

// Names of the theta components ("ln_h_scale", "ln_cv_scale", "dTtr_C", "Rs_ohm", "ln_Ks_scale",
// "ln_rhoA_scale", "ln_rhoM_scale", "sigma0_MPa").
const std::array<const char*, kThetaSize>& thetaNames();

// The parameter set moved by theta, exactly as ModelAdjust moves the model: h of the
// system's convection model times e^theta0, Cv times e^theta1, As/Af/Ms/Mf + theta2,
// R_series + theta3, the bias stiffness (spring Ks, beam EI) times e^theta4; ρA, ρM times e^theta5,
// e^theta6; the initial state's σ0 (the beam's own initial state where it has one) + theta7.
MaterialParams applyTheta(const MaterialParams& p, SystemKind system, const ThetaVec& theta);

// theta of `plant` relative to `nominal` (what a filter on `nominal` would have to learn): the
// ratio of the system's h at the ambient temperature, of Cv (austenite, with the set's Cv scale),
// the mean shift of As/Af/Ms/Mf, the difference of R_series, the ratio of the stiffness, the ratios
// of ρA and ρM and the difference of σ0.
ThetaVec thetaBetween(const MaterialParams& nominal, const MaterialParams& plant, SystemKind system);

// The simulated experiment whose information is measured (sim/simulated_experiment.h).
struct RecordSettings {
    double noiseR_ohm = 0.05;   // sd of the measured resistance
    double rate_Hz = 100.0;     // sampling rate
    double substep_s = 1e-3;    // plant integration sub-step
};

// Central-difference steps per theta component (0.01, 0.01, 0.1 °C, 0.01 Ω, 0.01, 0.005, 0.005,
// 0.5 MPa): small against
// the priors and the plant errors of interest, large against the plant's integration error. The
// zone switches at 1 ms sub-steps make the record slightly rough in theta, so halving or
// doubling the steps moves the displacement bounds by 1-3 % (the tests pin < 3 %).
ThetaVec defaultDifferenceSteps();

// The noiseless record and its sensitivities, one row per sample.
struct Sensitivities {
    std::vector<double> t_s, R_ohm, delta_mm;  // the noiseless plant at theta = 0
    Eigen::MatrixXd dR;      // n x kThetaSize, dR_k/dtheta_j, Ω per unit of theta_j
    Eigen::MatrixXd dDelta;  // n x kThetaSize, d delta_k/dtheta_j, mm per unit of theta_j
};

// 2 x 5 + 1 plant runs. Throws std::invalid_argument for a non-positive rate, noise or step.
Sensitivities computeSensitivities(const MaterialParams& plant, SystemKind system, const Waveform& wave,
                                   const RecordSettings& rec = {},
                                   const ThetaVec& step = defaultDifferenceSteps());

inline constexpr double kNoPrior = std::numeric_limits<double>::infinity();

// What is assumed known about theta before the record: per component a prior sd > 0 (a
// Gaussian prior), kNoPrior (flat: only the data inform it), or 0 (known exactly, not
// estimated).
struct PriorCase {
    std::string name;
    std::string description;
    ThetaVec sd;
};

// The cases of the design note, with the priors the selfsense estimator takes from a parameter
// set's "uncertainty" (est::SelfsenseOptions): "A" its learned hypothesis (Ks 0.5 % by
// default), "B" the same with the stiffness off by up to 3 %, no prior on Ks, Ks known, no
// priors at all, and ln Ks the only unknown (3 % prior; flat). selfsense's hypotheses N and S
// (the heat balance and dTtr nearly fixed) are not among these cases; they matter only when
// the nominal heat balance is right. All of these hold ρA, ρM and σ0 known.
std::vector<PriorCase> selfsensePriorCases(const ParameterUncertainty& u = {});

// The spreads of a wire's constants that selfsense takes as exact (by default the set's
// uncertainty section's: resistivities 2 % within a wire's tolerance, a mounting pre-stress
// known to 10 MPa).
struct WireSpread {
    double rho_rel_sd = ParameterUncertainty{}.rho_rel_sd;
    double sigma0_sd_MPa = ParameterUncertainty{}.sigma0_sd_MPa;
};

// What the record could tell with those constants unknown too: "A+wire" (hypothesis A's priors
// and the spreads), "A+rho" (the resistivities only), "A+sigma0" (σ0 only).
std::vector<PriorCase> wirePriorCases(const ParameterUncertainty& u = {}, const WireSpread& w = {});

struct Bound {
    std::string prior;
    ThetaVec crbSd;                 // sqrt(diag J_B^-1); 0 for known components, inf if unidentifiable
    double deltaBatch_mm = 0;       // sqrt(mean_k g_k^T J_B^-1 g_k), whole record
    double deltaCausal_mm = 0;      // sqrt(mean_k g_k^T J_B(k)^-1 g_k), running information
    double deltaBatchMax_mm = 0;    // max_k sqrt(g_k^T J_B^-1 g_k)
    std::vector<double> causalSd_mm;  // sqrt(g_k^T J_B(k)^-1 g_k) per sample
};

// The bound from sensitivities (any linear-Gaussian problem: rows of dR are the measurement
// sensitivities, rows of dDelta those of the quantity of interest). Throws
// std::invalid_argument for mismatched sizes, a non-positive noise or a negative prior sd.
Bound cramerRaoBound(const Eigen::MatrixXd& dR, const Eigen::MatrixXd& dDelta, double noiseR_ohm,
                     const PriorCase& prior);

// The displacement error of the linearised Bayes estimator for this prior (the Kalman smoother,
// batch, or filter, causal, of the problem linearised at the truth) when the truth deviates
// from the prior mean by `deviation` (theta units). Components the prior calls known (sd 0) are
// held at the prior mean, so their deviation is model error: the estimator attributes its
// resistance signature to the unknown components. Per sample
//     bias_k = g_u^T J_B^-1 (S_u^T S_k dev_k / r - P0^-1 dev_u) - g_k^T dev_k,
//     var_k  = g_u^T J_B^-1 J_uu J_B^-1 g_u,
// and the RMS over samples of sqrt(bias^2 + var). Averaged over deviations drawn from the prior
// this is the Bayesian bound above; at one deviation it is what an estimator with these priors
// can be expected to achieve there (with every prior "known", the open-loop model's error).
struct LinearisedError {
    double batch_mm = 0, causal_mm = 0;        // RMS of sqrt(bias^2 + var) over the record
    double batchBias_mm = 0, causalBias_mm = 0; // RMS of the bias part alone
};
LinearisedError linearisedError(const Eigen::MatrixXd& dR, const Eigen::MatrixXd& dDelta, double noiseR_ohm,
                                const PriorCase& prior, const ThetaVec& deviation);

// Per component, the sd the record alone gives when every other component is known:
// sqrt(r / sum_k dR_k,j^2) (inf when the resistance does not depend on it).
ThetaVec dataOnlySd(const Eigen::MatrixXd& dR, double noiseR_ohm);

} // namespace sma::analysis
