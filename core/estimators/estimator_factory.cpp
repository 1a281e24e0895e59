#include <stdexcept>

#include "estimators/estimator.h"
#include "estimators/open_loop_estimator.h"
#include "estimators/selfsense_estimator.h"

namespace sma::est {

std::vector<std::string> estimatorNames() {
    return {"selfsense", "ekf-implicit", "ekf-explicit", "ukf", "ekf-varq", "ekf-aug", "openloop"};
}

std::unique_ptr<Estimator> makeEstimator(const std::string& name, const MaterialParams& params, SystemKind system,
                                         const EstimatorSettings& settings) {
    SmaModel model(params, system);
    if (name == "selfsense") return std::make_unique<SelfsenseEstimator>(model, settings);
    if (name == "openloop") return std::make_unique<OpenLoopEstimator>(model);
    std::string names;
    for (const auto& n : estimatorNames()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown filter '" + name + "' (available: " + names + ")");
}

} // namespace sma::est
