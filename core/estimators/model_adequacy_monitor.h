#pragma once
// Says when the model does not fit the wire (issue: "a band or a warning when the model does not
// fit"). A self-sensing estimator explains whatever the resistance shows with what it may learn; when
// the wire differs in something it may not learn (a resistivity, the resistance model, the leads),
// it either walks its learned parameters far outside what the parameter set states, or its
// innovations stay too large for its own predicted spread. Either is evidence against the model
// itself, and neither shows in the displacement band. Two rules, each reported once per cause:
//  * drift beyond the priors: a learned parameter (h, Cv scale, the temperature shift, the series
//    resistance, the stiffness) more than kPriorSds of the set's stated sd ("uncertainty") from
//    the set's value (the stiffness: of at least selfsense's stiffness split, 3 %);
//  * innovations: the mean NIS over the last kNisWindow measured samples above kNisLimit (a
//    consistent filter gives 1, with an sd of sqrt(2/100) = 0.14 over 100 samples);
//  * innovations at the levels: the mean NIS over the last kLevelWindow measured samples in the
//    passive zones (rest, hot hold) above kLevelLimit. A wire whose resistivities are both off
//    (by a common factor) is fitted through a transformation by the learned parameters, but its
//    rest and hot levels then differ from the prediction by a share of the noise that no series
//    resistance removes from both (docs/decisions.md, 51).
// The likely cause is named from where the wire was when the rule fired: at the hot (austenite)
// level the austenite resistivity or the series resistance, at rest the martensite resistivity or
// the pre-stress, during a transformation the resistance model (3.43 vs 6.35) or the temperatures.
// Pure and cheap (a few comparisons per step); used by `estimate`, `evaluate` and the live worker.
#include <optional>
#include <string>
#include <vector>

#include "estimators/estimator.h"
#include "estimators/window_mean.h"
#include "model/material_params.h"

namespace sma::est {

struct AdequacyWarning {
    double t_s = 0;
    std::string cause;  // "drift:dTtr_C", "nis"
    std::string text;   // one line, naming the parameter, its value, the set's spread and the likely cause
};

class ModelAdequacyMonitor {
public:
    static constexpr double kPriorSds = 3.0;
    static constexpr int kNisWindow = 100;
    static constexpr double kNisLimit = 2.2;
    static constexpr int kLevelWindow = 500;
    static constexpr double kLevelLimit = 1.24;

    // parameterNames: the estimator's (Estimator::parameterNames()); unknown names are not watched.
    ModelAdequacyMonitor(const MaterialParams& set, const std::vector<std::string>& parameterNames);

    // What the rules see at one step, without the warnings' texts (no allocation: selfsense's
    // pre-stress gate runs a monitor inside its step, prestress_gate.h).
    struct Statistics {
        double worstDrift = 0;   // the largest |deviation| of a watched parameter, in stated sds
        double nisMean = 0;      // the NIS window's mean (0 until full or without a measurement)
        double levelMean = 0;    // the passive zones' window mean (0 likewise, and while transforming)
        bool any() const { return worstDrift > kPriorSds || nisMean > kNisLimit || levelMean > kLevelLimit; }
    };
    // One estimator step: pushes the windows and says what the rules see (update() does this too).
    Statistics observe(const Estimate& e, bool measured);
    // One estimator step at t; measured: the sample had a finite R. A new warning, if one fired now.
    std::optional<AdequacyWarning> update(double t_s, const Estimate& e, bool measured);
    const std::vector<AdequacyWarning>& warnings() const { return warnings_; }
    void reset();

private:
    enum class Where { Hot, Cold, Transforming };
    Where where(const Estimate& e) const;
    struct Watched;
    double deviation(const Watched& w, const Estimate& e) const;  // in stated sds; 0 when unusable
    std::optional<AdequacyWarning> fire(double t, const std::string& cause, const std::string& text);

    struct Watched {
        int index;           // into Estimate::params
        std::string name;
        bool logScale;       // the prior is on ln(value)
        double sd;           // the set's stated spread
    };
    std::vector<Watched> watched_;
    double Af_C_ = 0, Mf_C_ = 0;
    WindowMean nis_;       // every measured sample (kNisWindow)
    WindowMean levelNis_;  // the measured samples in the passive zones (kLevelWindow)
    std::vector<AdequacyWarning> warnings_;
};

} // namespace sma::est
