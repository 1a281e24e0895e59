#pragma once
// Closed-loop displacement control as a session setting (issue 23, docs/control.md):
// `smasense-cli run --control displacement --setpoint W [--feedback F] [--gains FILE]` and the
// GUI's Control tab fill it; the session builds the loop (core/control/closed_loop.h) from it and
// the rig runs it where the samples arrive.
#include <memory>
#include <string>
#include <vector>

#include "control/closed_loop.h"
#include "control/control_gains.h"
#include "control/setpoint_profile.h"
#include "control/steady_state_map.h"
#include "json/json_value.h"
#include "model/material_params.h"
#include "model/sma_model.h"

namespace sma::app {

struct ControlChoice {
    bool enabled = false;             // --control displacement
    std::string setpointSpec;         // what the operator gave (a builtin or a file)
    ctrl::SetpointProfile setpoint;
    std::string feedback = "selfsense";  // a filter name (est::estimatorNames()), "laser" or "none"
    std::string gainsFile;            // empty: the defaults (or gains edited in the GUI)
    ctrl::ControlGains gains;

    std::vector<std::string> problems() const;  // each naming the field
    json::Value toJson() const;
    static ControlChoice fromJson(const json::Value& v, const std::string& where);  // throws invalid_argument
};

// The feedback names: every filter, "laser", "none".
std::vector<std::string> feedbackNames();
ctrl::Feedback feedbackKind(const std::string& name);

// The rig's range for the loop (BuiltRig's limits): the most it can give across the wire.
struct ControlRange {
    double maxVoltage_V = 10.0;   // across wire + R0
    double R0_ohm = 5.0;
    double maxCurrent_A = 1.5;
    double maxWireTemperature_C = 150.0;
};
// The steady-state inverse of the filter's set inside the rig's range.
std::shared_ptr<const ctrl::SteadyStateMap> controlMap(const MaterialParams& p, SystemKind system, const ControlRange& r);
// The loop for a run; throws std::invalid_argument naming the set-point when it leaves the stroke.
std::shared_ptr<ctrl::ClosedLoop> makeControlLoop(const ControlChoice& c, const MaterialParams& p, SystemKind system,
                                                  const est::EstimatorSettings& filterSettings,
                                                  std::shared_ptr<const ctrl::SteadyStateMap> map);

} // namespace sma::app
