#include "control/setpoint_profile.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "io/input_file.h"
#include "resources/builtin_resources.h"

namespace sma::ctrl {

namespace {
std::string number(double x) {
    std::ostringstream os;
    os.imbue(std::locale::classic());
    os.precision(4);
    os << x;
    return os.str();
}

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The scale of "unit": mm per value.
double unitScale(const json::Value& v, double stroke_mm) {
    const json::Value* u = v.find("unit");
    if (!u) return 1.0;
    if (!u->isString() || (u->asString() != "mm" && u->asString() != "stroke"))
        throw WaveformError("setpoint.unit: must be \"mm\" or \"stroke\"");
    return u->asString() == "stroke" ? stroke_mm : 1.0;
}

// The waveform JSON of the profile in mm: `<f>_mm` and `<f>_stroke` become the waveform's `<f>_V`.
json::Value waveformJson(const json::Value& v, double stroke_mm) {
    const double k = unitScale(v, stroke_mm);
    json::Value out;
    for (const auto& [key, val] : v.asObject()) {
        if (key == "unit") continue;
        if (key == "Vmax_V" || key == "across" || endsWith(key, "_V"))
            throw WaveformError("setpoint." + key + ": a set-point is in displacement units (spell it <field>_mm or "
                                "<field>_stroke)");
        if (endsWith(key, "_mm") || endsWith(key, "_stroke")) {
            const bool mm = endsWith(key, "_mm");
            const std::string base = key.substr(0, key.size() - (mm ? 3 : 7));
            if (!val.isNumber()) throw WaveformError("setpoint." + key + ": must be a number");
            out.set(base + "_V", val.asNumber() * (mm ? 1.0 : stroke_mm));
        } else if (key == "points" && val.isArray()) {
            json::Array pts;
            for (const json::Value& p : val.asArray()) {
                if (p.isArray() && p.size() == 2 && p.asArray()[1].isNumber())
                    pts.push_back(json::Array{p.asArray()[0], p.asArray()[1].asNumber() * k});
                else
                    pts.push_back(p);  // the waveform reader names what is wrong with it
            }
            out.set(key, json::Value(pts));
        } else {
            out.set(key, val);
        }
    }
    out.set("Vmax_V", kSupplyMax_V);
    return out;
}
} // namespace

SetpointProfile SetpointProfile::fromJson(const json::Value& v, const std::string& baseDir) {
    if (!v.isObject()) throw WaveformError("a set-point profile must be a JSON object");
    SetpointProfile p;
    p.json_ = v;
    p.baseDir_ = baseDir;
    const Waveform w = p.resolve(1.0);  // validates every field
    p.name_ = w.name();
    p.duration_s_ = w.duration_s();
    if (const json::Value* u = v.find("unit"); u && u->asString() == "stroke" && w.kind() == Waveform::Kind::Csv)
        throw WaveformError("setpoint.unit: a csv table is read in mm");
    return p;
}

Waveform SetpointProfile::resolve(double stroke_mm) const {
    if (json_.isNull()) return {};
    return Waveform::fromJson(waveformJson(json_, stroke_mm), baseDir_);
}

std::vector<std::string> SetpointProfile::problems(double stroke_mm) const {
    std::vector<std::string> out;
    if (json_.isNull()) return {"no set-point profile"};
    if (!(stroke_mm > 0)) return {"set-point '" + name_ + "': the system has no reachable stroke"};
    const Waveform w = resolve(stroke_mm);
    if (!(w.duration_s() > 0)) out.push_back("set-point '" + name_ + "': its duration is 0 s");
    double worst = 0.0, at = 0.0;
    for (const auto& [t, d] : w.sample(std::max(0.01, w.duration_s() / 20000.0)))
        if (d > worst) worst = d, at = t;
    if (worst > stroke_mm)
        out.push_back("set-point '" + name_ + "': " + number(worst) + " mm at t = " + number(at) +
                      " s is beyond the reachable stroke of " + number(stroke_mm) + " mm");
    return out;
}

std::vector<std::string> builtinSetpointNames() {
    std::vector<std::string> out = resources::builtinNames("setpoints");
    std::sort(out.begin(), out.end());
    return out;
}

SetpointProfile loadSetpoint(const std::string& spec) {
    std::string names;
    for (const auto& n : builtinSetpointNames()) names += (names.empty() ? "" : ", ") + n;
    if (spec.empty()) throw WaveformError("no set-point given (a builtin name, a .json or a .csv file; builtins: " + names + ")");
    if (auto text = resources::builtin("setpoints", spec)) {
        try {
            return SetpointProfile::fromJson(json::parse(*text));
        } catch (const WaveformError& e) {
            throw WaveformError("builtin set-point '" + spec + "': " + e.what());
        }
    }
    const std::filesystem::path p(spec);
    if (p.extension() == ".csv" || p.extension() == ".CSV") {
        json::Value v;
        v.set("type", "csv");
        v.set("file", spec);
        return SetpointProfile::fromJson(v);
    }
    std::error_code ec;
    if (p.extension() == ".json" || std::filesystem::exists(p, ec)) {
        const json::Value v = json::parseFile(spec, InputKind::Waveform);
        try {
            SetpointProfile s = SetpointProfile::fromJson(v, p.parent_path().string());
            if (!v.contains("name")) {
                json::Value named = v;
                named.set("name", p.stem().string());
                s = SetpointProfile::fromJson(named, p.parent_path().string());
            }
            return s;
        } catch (const WaveformError& e) {
            throw WaveformError(spec + ": " + e.what());
        }
    }
    throw WaveformError("unknown set-point '" + spec + "': not a builtin and no such file (builtins: " + names +
                        "; or give a .json or .csv file)");
}

} // namespace sma::ctrl
