#pragma once
// A displacement set-point profile delta_ref(t) (mm from the start, seconds): the waveform
// designer's shapes (constant, square, sine, triangle, ramp, pwl, csv; docs/waveforms.md) with
// displacements instead of volts (docs/control.md, "Set-point profiles"). Each displacement field
// is spelled with its unit: `<field>_mm`, or `<field>_stroke` as a fraction of the reachable
// stroke of the system it runs on (so `setpoint-steps` means 1/4, 1/2, 3/4 of the stroke on the
// spring and on the beam alike); pwl points and csv values are in "unit" ("mm" or "stroke").
// resolve() turns it into a Waveform whose values are millimetres, for one stroke.
#include <string>
#include <vector>

#include "json/json_value.h"
#include "waveform/waveform.h"

namespace sma::ctrl {

class SetpointProfile {
public:
    SetpointProfile() = default;
    // Throws WaveformError naming the field ("setpoint.offset_V: unknown field ...").
    static SetpointProfile fromJson(const json::Value& v, const std::string& baseDir = "");
    const json::Value& toJson() const { return json_; }
    const std::string& name() const { return name_; }
    double duration_s() const { return duration_s_; }
    bool empty() const { return json_.isNull(); }

    // delta_ref(t) in mm for a system whose reachable stroke is stroke_mm.
    Waveform resolve(double stroke_mm) const;
    // Problems with running it on that stroke (beyond the stroke, below 0), each naming the
    // profile, the time and the value; empty when it can be followed.
    std::vector<std::string> problems(double stroke_mm) const;

private:
    json::Value json_;
    std::string name_, baseDir_;
    double duration_s_ = 0.0;
};

// The builtins (resources/setpoints/*.json): setpoint-steps, setpoint-sine-0.05Hz, setpoint-staircase.
std::vector<std::string> builtinSetpointNames();
// spec: a builtin name, a .json file, or a .csv table (t_s, mm). Errors name the file and field.
SetpointProfile loadSetpoint(const std::string& spec);

} // namespace sma::ctrl
