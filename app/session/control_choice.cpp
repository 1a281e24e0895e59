#include "app/session/control_choice.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sma::app {

std::vector<std::string> feedbackNames() {
    std::vector<std::string> n = est::estimatorNames();
    n.push_back("laser");
    n.push_back("none");
    return n;
}

ctrl::Feedback feedbackKind(const std::string& name) {
    if (name == "laser") return ctrl::Feedback::Laser;
    if (name == "none") return ctrl::Feedback::None;
    return ctrl::Feedback::Estimate;
}

std::vector<std::string> ControlChoice::problems() const {
    std::vector<std::string> out;
    if (!enabled) return out;
    if (setpoint.empty()) out.push_back("control.setpoint: no set-point profile (--setpoint)");
    const auto names = feedbackNames();
    if (std::find(names.begin(), names.end(), feedback) == names.end()) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        out.push_back("control.feedback: '" + feedback + "' is not one of " + list);
    }
    for (const auto& p : gains.problems()) out.push_back("control.gains." + p);
    return out;
}

json::Value ControlChoice::toJson() const {
    json::Value v;
    v.set("mode", "displacement");
    v.set("setpoint_spec", setpointSpec);
    v.set("setpoint", setpoint.toJson());
    v.set("feedback", feedback);
    if (!gainsFile.empty()) v.set("gains_file", gainsFile);
    v.set("gains", gains.toJson());
    return v;
}

ControlChoice ControlChoice::fromJson(const json::Value& v, const std::string& where) {
    if (!v.isObject()) throw std::invalid_argument(where + ": must be an object");
    ControlChoice c;
    c.enabled = true;
    auto str = [&](const char* key, const std::string& dflt) {
        const json::Value* m = v.find(key);
        if (!m) return dflt;
        if (!m->isString()) throw std::invalid_argument(where + "." + key + ": must be a string");
        return m->asString();
    };
    if (str("mode", "displacement") != "displacement")
        throw std::invalid_argument(where + ".mode: must be \"displacement\"");
    c.setpointSpec = str("setpoint_spec", "");
    c.feedback = str("feedback", "selfsense");
    c.gainsFile = str("gains_file", "");
    const json::Value* sp = v.find("setpoint");
    if (!sp) throw std::invalid_argument(where + ".setpoint: missing");
    try {
        c.setpoint = ctrl::SetpointProfile::fromJson(*sp);
    } catch (const std::exception& e) {
        throw std::invalid_argument(where + ".setpoint: " + e.what());
    }
    if (const json::Value* g = v.find("gains")) c.gains = ctrl::ControlGains::fromJson(*g, where + ".gains");
    return c;
}

std::shared_ptr<const ctrl::SteadyStateMap> controlMap(const MaterialParams& p, SystemKind system, const ControlRange& r) {
    const SmaModel model(p, system);
    // The most across the wire: the voltage limit through the divider and the current limit,
    // at the wire's cold R (the highest it has, so the real ceiling is at most this).
    const double R = model.measuredResistance(model.initialState());
    ctrl::SteadyStateOptions o;
    o.maxVoltage_V = std::min(r.maxVoltage_V * R / (R + r.R0_ohm), r.maxCurrent_A * R);
    o.maxTemperature_C = r.maxWireTemperature_C;
    return std::make_shared<const ctrl::SteadyStateMap>(model, o);
}

std::shared_ptr<ctrl::ClosedLoop> makeControlLoop(const ControlChoice& c, const MaterialParams& p, SystemKind system,
                                                  const est::EstimatorSettings& filterSettings,
                                                  std::shared_ptr<const ctrl::SteadyStateMap> map) {
    if (const auto pr = c.setpoint.problems(map->stroke_mm()); !pr.empty())
        throw std::invalid_argument("control: " + pr.front() + " (" + toString(system) + ", " + p.name + ")");
    const ctrl::Feedback fb = feedbackKind(c.feedback);
    std::unique_ptr<est::Estimator> e;
    if (fb == ctrl::Feedback::Estimate) e = est::makeEstimator(c.feedback, p, system, filterSettings);
    // An adaptive feed-forward learns the wire from selfsense beside the laser as well.
    else if (fb == ctrl::Feedback::Laser && c.gains.feedForwardAdapt > 0)
        e = est::makeEstimator("selfsense", p, system, filterSettings);
    return std::make_shared<ctrl::ClosedLoop>(c.setpoint.resolve(map->stroke_mm()), map, c.gains, fb, std::move(e));
}

} // namespace sma::app
