#include <stdexcept>

#include "estimators/estimator.h"
#include "estimators/open_loop_estimator.h"
#include "estimators/selfsense_estimator.h"
#include "estimators/thesis_ekf_aug.h"
#include "estimators/thesis_ekf_explicit.h"
#include "estimators/thesis_ekf_implicit.h"
#include "estimators/thesis_ekf_varq.h"
#include "estimators/thesis_ukf.h"
#include "estimators/time_gap_guard.h"

namespace sma::est {

std::vector<std::string> estimatorNames() {
    return {"selfsense", "ekf-implicit", "ekf-explicit", "ukf", "ekf-varq", "ekf-aug", "openloop"};
}

namespace {
std::unique_ptr<Estimator> makeBare(const std::string& name, const MaterialParams& params, SystemKind system,
                                    const EstimatorSettings& settings) {
    SmaModel model(params, system);
    if (name == "selfsense")
        return std::make_unique<SelfsenseEstimator>(model, settings, SelfsenseOptions(params.uncertainty));
    if (name == "openloop") return std::make_unique<OpenLoopEstimator>(model);
    if (name == "ekf-implicit") return std::make_unique<ThesisEkfImplicit>(model, settings);
    if (name == "ekf-explicit") return std::make_unique<ThesisEkfExplicit>(model, settings);
    if (name == "ukf") return std::make_unique<ThesisUkf>(model, settings);
    if (name == "ekf-varq") return std::make_unique<ThesisEkfVarq>(model, settings);
    if (name == "ekf-aug") return std::make_unique<ThesisEkfAug>(model, settings);
    std::string names;
    for (const auto& n : estimatorNames()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown filter '" + name + "' (available: " + names + ")");
}
} // namespace

std::unique_ptr<Estimator> makeEstimator(const std::string& name, const MaterialParams& params, SystemKind system,
                                         const EstimatorSettings& settings) {
    // Time gaps restart the filter and runaways are flagged (time_gap_guard.h).
    return std::make_unique<TimeGapGuard>(makeBare(name, params, system, settings));
}

} // namespace sma::est
