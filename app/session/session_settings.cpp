#include "app/session/session_settings.h"

#include "app/session/onboard_estimator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "waveform/waveform_loader.h"

namespace sma::app {

namespace {

const json::Value& member(const json::Value& o, const char* key, const std::string& path) {
    const json::Value* v = o.find(key);
    if (!v) throw std::invalid_argument(path + "." + key + ": missing");
    return *v;
}

double number(const json::Value& o, const char* key, const std::string& path, double def) {
    const json::Value* v = o.find(key);
    if (!v) return def;
    if (!v->isNumber()) throw std::invalid_argument(path + "." + key + ": must be a number");
    return v->asNumber();
}

std::string string(const json::Value& o, const char* key, const std::string& path, const std::string& def) {
    const json::Value* v = o.find(key);
    if (!v) return def;
    if (!v->isString()) throw std::invalid_argument(path + "." + key + ": must be a string");
    return v->asString();
}

bool boolean(const json::Value& o, const char* key, const std::string& path, bool def) {
    const json::Value* v = o.find(key);
    if (!v) return def;
    if (!v->isBool()) throw std::invalid_argument(path + "." + key + ": must be true or false");
    return v->asBool();
}

} // namespace

const char* toString(RigChoice::Kind k) {
    switch (k) {
    case RigChoice::Kind::Simulated: return "simulated";
    case RigChoice::Kind::RigFile: return "rig-file";
    case RigChoice::Kind::Replay: return "replay";
    }
    return "simulated";
}

RigChoice::Kind rigKindFromString(const std::string& s) {
    if (s == "simulated") return RigChoice::Kind::Simulated;
    if (s == "rig-file") return RigChoice::Kind::RigFile;
    if (s == "replay") return RigChoice::Kind::Replay;
    throw std::invalid_argument("'" + s + "' is not one of simulated, rig-file, replay");
}

SessionSettings SessionSettings::defaults() {
    SessionSettings s;
    s.waveform = builtinWaveform("thesis-full");
    s.params = loadParams(s.paramsSpec);
    return s;
}

bool SessionSettings::paramsEdited() const {
    try {
        return json::dump(loadParams(paramsSpec).toJson(), -1) != json::dump(params.toJson(), -1);
    } catch (const std::exception&) {
        return true;
    }
}

std::vector<std::string> SessionSettings::problems() const {
    std::vector<std::string> out;
    // Named by where it came from (a --params file), as the readers name their files.
    const std::string set = paramsSpec.empty() || paramsSpec == params.name ? "parameter set" : "parameter set " + paramsSpec;
    for (const auto& e : params.validate()) out.push_back(set + ": " + e);
    const auto names = sessionFilterNames();  // or a trained network (ann:net.json)
    if (std::find(names.begin(), names.end(), filter.name) == names.end() && filter.name.rfind(est::kAnnPrefix, 0) != 0) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        list += " or ann:<net.json>";
        out.push_back("filter: '" + filter.name + "' is not one of " + list);
    }
    if (!(filter.settings.q >= 0) || !std::isfinite(filter.settings.q)) out.push_back("filter.q: must be >= 0");
    if (!(filter.settings.r > 0) || !std::isfinite(filter.settings.r)) out.push_back("filter.r: must be > 0 (ohm^2)");
    if (rig.kind != RigChoice::Kind::Replay && !(waveform.duration_s() > 0))
        out.push_back("waveform: duration must be > 0 s");
    if (!(rig.speed > 0) || !std::isfinite(rig.speed)) out.push_back("rig.speed: must be > 0");
    if (!(rig.rateHz >= 0) || rig.rateHz > 10000) out.push_back("rig.rate_Hz: must be in [0, 10000] (0: the rig file's)");
    for (const auto& e : validateDeviation(rig.plantDeviation)) out.push_back("rig.simulated_wire." + e);
    if (rig.kind == RigChoice::Kind::RigFile && rig.rigFile.empty()) out.push_back("rig.file: no rig file chosen");
    if (rig.kind == RigChoice::Kind::Replay && rig.replayFile.empty())
        out.push_back("rig.replay: no recording chosen");
    if (sessionDir.empty() && outPath.empty()) out.push_back("session_dir: no folder to record into");
    for (const auto& e : control.problems()) out.push_back(e);
    if (control.enabled && rig.kind == RigChoice::Kind::Replay)
        out.push_back("control: a replayed recording cannot be controlled (choose a rig)");
    return out;
}

json::Value SessionSettings::toJson() const {
    json::Value r;
    r.set("kind", toString(rig.kind));
    if (!rig.rigFile.empty()) r.set("file", rig.rigFile);
    if (!rig.replayFile.empty()) r.set("replay", rig.replayFile);
    if (!rig.daqPort.empty()) r.set("daq_port", rig.daqPort);
    if (!rig.psuPort.empty()) r.set("psu_port", rig.psuPort);
    if (rig.daqBaud) r.set("daq_baud", rig.daqBaud);
    r.set("speed", rig.speed);
    if (rig.rateHz > 0) r.set("rate_Hz", rig.rateHz);
    if (rig.asFastAsPossible) r.set("as_fast_as_possible", true);
    if (rig.recordTruth) r.set("record_truth", true);
    if (!isNoDeviation(rig.plantDeviation)) r.set("simulated_wire", deviationJson(rig.plantDeviation));
    json::Value f;
    f.set("name", filter.name);
    f.set("q", filter.settings.q);
    f.set("r_ohm2", filter.settings.r);
    if (filter.settings.regenerateSigmaPoints) f.set("regenerate_sigma_points", true);
    json::Value o;
    o.set("rig", r);
    o.set("waveform", waveform.toJson());
    o.set("filter", f);
    o.set("params_spec", paramsSpec);
    o.set("params", params.toJson());
    o.set("system", sma::toString(system));
    o.set("session_dir", sessionDir);
    if (!outPath.empty()) o.set("out", outPath);
    if (control.enabled) o.set("control", control.toJson());
    return o;
}

SessionSettings SessionSettings::fromJson(const json::Value& v) {
    const std::string p = "session";
    if (!v.isObject()) throw std::invalid_argument(p + ": must be a JSON object");
    SessionSettings s;
    const json::Value& r = member(v, "rig", p);
    if (!r.isObject()) throw std::invalid_argument(p + ".rig: must be an object");
    try {
        s.rig.kind = rigKindFromString(string(r, "kind", p + ".rig", "simulated"));
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(p + ".rig.kind: " + e.what());
    }
    s.rig.rigFile = string(r, "file", p + ".rig", "");
    s.rig.replayFile = string(r, "replay", p + ".rig", "");
    s.rig.daqPort = string(r, "daq_port", p + ".rig", "");
    s.rig.psuPort = string(r, "psu_port", p + ".rig", "");
    s.rig.daqBaud = int(number(r, "daq_baud", p + ".rig", 0));
    s.rig.speed = number(r, "speed", p + ".rig", 1.0);
    s.rig.rateHz = number(r, "rate_Hz", p + ".rig", 0.0);
    s.rig.asFastAsPossible = boolean(r, "as_fast_as_possible", p + ".rig", false);
    s.rig.recordTruth = boolean(r, "record_truth", p + ".rig", false);
    if (const json::Value* w = r.find("simulated_wire")) {
        const std::string wp = p + ".rig.simulated_wire";
        if (!w->isObject()) throw std::invalid_argument(wp + ": must be an object");
        ModelAdjust& d = s.rig.plantDeviation;
        d.hScale = number(*w, "h_scale", wp, 1.0);
        d.cvScale = number(*w, "cv_scale", wp, 1.0);
        d.dTtr_C = number(*w, "T_shift_C", wp, 0.0);
        d.Rseries_ohm = number(*w, "R_series_ohm", wp, 0.0);
        d.stiffScale = number(*w, "stiffness_scale", wp, 1.0);
        if (const auto e = validateDeviation(d); !e.empty()) throw std::invalid_argument(wp + "." + e.front());
    }
    try {
        s.waveform = Waveform::fromJson(member(v, "waveform", p));
    } catch (const std::exception& e) {
        throw std::invalid_argument(p + ".waveform: " + e.what());
    }
    const json::Value& f = member(v, "filter", p);
    s.filter.name = string(f, "name", p + ".filter", "selfsense");
    s.filter.settings.q = number(f, "q", p + ".filter", s.filter.settings.q);
    s.filter.settings.r = number(f, "r_ohm2", p + ".filter", s.filter.settings.r);
    s.filter.settings.regenerateSigmaPoints = boolean(f, "regenerate_sigma_points", p + ".filter", false);
    s.paramsSpec = string(v, "params_spec", p, s.paramsSpec);
    try {
        s.params = MaterialParams::fromJson(member(v, "params", p));
    } catch (const std::exception& e) {
        throw std::invalid_argument(p + ".params: " + e.what());
    }
    try {
        s.system = parseSystemKind(string(v, "system", p, "spring"));
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(p + ".system: " + e.what());
    }
    s.sessionDir = string(v, "session_dir", p, s.sessionDir);
    s.outPath = string(v, "out", p, "");
    if (const json::Value* c = v.find("control")) s.control = ControlChoice::fromJson(*c, p + ".control");
    return s;
}

} // namespace sma::app
