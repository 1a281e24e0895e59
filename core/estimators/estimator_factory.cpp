#include <algorithm>
#include <stdexcept>

#include "estimators/ann_estimator.h"
#include "estimators/estimator.h"
#include "estimators/open_loop_estimator.h"
#include "estimators/particle_filter.h"
#include "estimators/selfsense_estimator.h"
#include "estimators/smoother_estimator.h"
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

std::vector<std::string> offlineEstimatorNames() { return {"smoother", "pf"}; }

namespace {
std::unique_ptr<Estimator> makeBare(const std::string& name, const MaterialParams& params, SystemKind system,
                                    const EstimatorSettings& settings);

// "ann:net.json" (thesis 6.3): the network of the file, on its base filter for ANN-I.
std::unique_ptr<Estimator> makeAnnEstimator(const std::string& name, const MaterialParams& params, SystemKind system,
                                            const EstimatorSettings& settings) {
    const std::string path = name.substr(std::string(kAnnPrefix).size());
    if (path.empty()) throw std::invalid_argument("filter 'ann:' names no network file (ann:net.json)");
    AnnNetwork net = AnnNetwork::load(path);
    std::unique_ptr<Estimator> base;
    if (net.kind == AnnKind::Ekf) {
        const auto names = estimatorNames();
        if (std::find(names.begin(), names.end(), net.baseFilter) == names.end())
            throw std::invalid_argument(path + ": base_filter: '" + net.baseFilter.substr(0, 40) +
                                        "' is not a filter (one of: selfsense, ekf-implicit, ekf-explicit, ukf, "
                                        "ekf-varq, ekf-aug, openloop)");
        base = makeBare(net.baseFilter, params, system, settings);
    }
    return std::make_unique<AnnEstimator>(std::move(net), std::move(base), name);
}

std::unique_ptr<Estimator> makeBare(const std::string& name, const MaterialParams& params, SystemKind system,
                                    const EstimatorSettings& settings) {
    SmaModel model(params, system);
    if (name == "selfsense")
        return std::make_unique<SelfsenseEstimator>(model, settings, SelfsenseOptions(params.uncertainty));
    if (name == "openloop") return std::make_unique<OpenLoopEstimator>(model);
    if (name == "pf") return std::make_unique<ParticleFilter>(model, settings);
    if (name == "smoother")
        return std::make_unique<SmootherEstimator>(model, settings, SelfsenseOptions(params.uncertainty));
    if (name == "ekf-implicit") return std::make_unique<ThesisEkfImplicit>(model, settings);
    if (name == "ekf-explicit") return std::make_unique<ThesisEkfExplicit>(model, settings);
    if (name == "ukf") return std::make_unique<ThesisUkf>(model, settings);
    if (name == "ekf-varq") return std::make_unique<ThesisEkfVarq>(model, settings);
    if (name == "ekf-aug") return std::make_unique<ThesisEkfAug>(model, settings);
    if (name.rfind(kAnnPrefix, 0) == 0) return makeAnnEstimator(name, params, system, settings);
    std::string names;
    for (const auto& n : estimatorNames()) names += (names.empty() ? "" : ", ") + n;
    for (const auto& n : offlineEstimatorNames()) names += ", " + n;
    names += ", ann:net.json";
    throw std::invalid_argument("unknown filter '" + name + "' (available: " + names + ")");
}
} // namespace

std::unique_ptr<Estimator> makeEstimator(const std::string& name, const MaterialParams& params, SystemKind system,
                                         const EstimatorSettings& settings) {
    // Time gaps restart the filter and runaways are flagged (time_gap_guard.h).
    return std::make_unique<TimeGapGuard>(makeBare(name, params, system, settings));
}

std::unique_ptr<Estimator> makeOnboardFormEstimator(const std::string& name, const MaterialParams& params,
                                                    SystemKind system, const EstimatorSettings& settings) {
    if (name != "ekf-aug") return makeEstimator(name, params, system, settings);
    AugPrior prior;
    prior.zoneCurvature = true;
    return std::make_unique<TimeGapGuard>(std::make_unique<ThesisEkfAug>(SmaModel(params, system), settings, prior));
}

} // namespace sma::est
