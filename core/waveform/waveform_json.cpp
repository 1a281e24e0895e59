// Waveform <-> JSON (format in docs/waveforms.md). Every field is checked by
// name: unknown fields are rejected too, so a typo never silently falls back to
// a default.
#include "waveform/waveform.h"

#include "io/input_file.h"
#include "waveform/waveform_csv.h"
#include "waveform/waveform_kinds.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace sma {

using namespace waveform_detail;

namespace {

const char* jsonTypeName(const json::Value& v) {
    switch (v.type()) {
    case json::Type::Null: return "null";
    case json::Type::Bool: return "a bool";
    case json::Type::Number: return "a number";
    case json::Type::String: return "a string";
    case json::Type::Array: return "an array";
    case json::Type::Object: return "an object";
    }
    return "?";
}

double numberField(const json::Value& v, const std::string& what) {
    if (!v.isNumber()) throw WaveformError(what + " must be a number, got " + jsonTypeName(v));
    return v.asNumber();
}

std::string stringField(const json::Value& v, const std::string& what) {
    if (!v.isString()) throw WaveformError(what + " must be a string, got " + jsonTypeName(v));
    return v.asString();
}

const char* const kCommonFields[] = {"type", "name", "description", "duration_s", "Vmax_V", "across"};

std::string allowedFields(const KindSpec& s) {
    std::string out;
    for (int i = 0; i < s.fieldCount; ++i) out += std::string(out.empty() ? "" : ", ") + s.fields[i].name;
    if (s.kind == Waveform::Kind::Pwl) out = "points";
    if (s.kind == Waveform::Kind::Csv) out = "file";
    std::string common;
    for (const char* c : kCommonFields) {
        if (s.kind == Waveform::Kind::Csv && std::string_view(c) == "duration_s") continue;
        common += std::string(common.empty() ? "" : ", ") + c;
    }
    return out + "; common: " + common;
}

bool isField(const KindSpec& s, std::string_view key) {
    for (const char* c : kCommonFields)
        if (key == c) return !(s.kind == Waveform::Kind::Csv && key == "duration_s");
    for (int i = 0; i < s.fieldCount; ++i)
        if (key == s.fields[i].name) return true;
    return (s.kind == Waveform::Kind::Pwl && key == "points") || (s.kind == Waveform::Kind::Csv && key == "file");
}

std::vector<Waveform::Point> pwlPoints(const json::Value& v) {
    if (!v.isArray()) throw WaveformError(std::string("pwl.points must be an array of [t_s, V], got ") + jsonTypeName(v));
    std::vector<Waveform::Point> pts;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const json::Value& p = v.asArray()[i];
        const std::string where = "pwl.points[" + std::to_string(i) + "]";
        if (!p.isArray() || p.size() != 2 || !p.asArray()[0].isNumber() || !p.asArray()[1].isNumber())
            throw WaveformError(where + " must be [t_s, V] (two numbers), got " + json::dump(p, -1));
        pts.emplace_back(p.asArray()[0].asNumber(), p.asArray()[1].asNumber());
    }
    return pts;
}

} // namespace

const char* toString(Waveform::Across a) { return a == Waveform::Across::Wire ? "wire" : "wire+R0"; }

Waveform::Across parseAcross(const std::string& s) {
    if (s == "wire") return Waveform::Across::Wire;
    if (s == "wire+R0") return Waveform::Across::WireR0;
    throw WaveformError("must be \"wire\" or \"wire+R0\", got \"" + s.substr(0, 40) + "\"");
}

Waveform Waveform::fromJson(const json::Value& v, const std::string& baseDir) {
    if (!v.isObject()) throw WaveformError(std::string("a waveform must be a JSON object, got ") + jsonTypeName(v));
    const json::Value* typeV = v.find("type");
    if (!typeV) throw WaveformError("waveform: missing field 'type' (one of: " + kindNames() + ")");
    const std::string typeName = stringField(*typeV, "type");
    const KindSpec* s = findSpec(typeName);
    if (!s) throw WaveformError("type: unknown waveform type '" + excerpt(typeName) + "' (one of: " + kindNames() + ")");
    const std::string prefix = std::string(s->name) + ".";

    for (const auto& [key, val] : v.asObject())
        if (!isField(*s, key))
            throw WaveformError(prefix + key + ": unknown field (fields of " + s->name + ": " + allowedFields(*s) + ")");

    Waveform w;
    w.kind_ = s->kind;
    w.name_ = s->name;
    if (const auto* n = v.find("name")) w.name_ = stringField(*n, prefix + "name");
    if (const auto* d = v.find("description")) w.description_ = stringField(*d, prefix + "description");
    if (const auto* m = v.find("Vmax_V")) w.vmax_V_ = numberField(*m, prefix + "Vmax_V");
    if (const auto* a = v.find("across")) {
        try {
            w.across_ = parseAcross(stringField(*a, prefix + "across"));
        } catch (const WaveformError& e) {
            throw WaveformError(prefix + "across: " + e.what());
        }
    }

    for (int i = 0; i < s->fieldCount; ++i) {
        const FieldSpec& f = s->fields[i];
        const json::Value* fv = v.find(f.name);
        if (!fv && f.required) throw WaveformError(prefix + f.name + ": missing required field");
        w.p_[i] = fv ? numberField(*fv, prefix + f.name) : f.defaultValue;
    }

    const json::Value* dur = v.find("duration_s");
    if (s->kind == Kind::Pwl) {
        const json::Value* pts = v.find("points");
        if (!pts) throw WaveformError("pwl.points: missing required field");
        w.table_ = std::make_shared<const std::vector<Point>>(pwlPoints(*pts));
        // Without duration_s a pwl ends at its last point.
        w.duration_s_ = dur ? numberField(*dur, prefix + "duration_s")
                            : (w.table_->empty() ? 0.0 : w.table_->back().first);
    } else if (s->kind == Kind::Csv) {
        const json::Value* file = v.find("file");
        if (!file) throw WaveformError("csv.file: missing required field");
        std::filesystem::path p(stringField(*file, "csv.file"));
        if (p.is_relative() && !baseDir.empty()) p = std::filesystem::path(baseDir) / p;
        w.file_ = p.lexically_normal().string();
        w.table_ = std::make_shared<const std::vector<Point>>(readWaveformCsv(w.file_));
        w.duration_s_ = w.table_->back().first; // a csv waveform ends at its last time
        if (!v.contains("name")) w.name_ = p.stem().string();
    } else {
        if (!dur) throw WaveformError(prefix + "duration_s: missing required field");
        w.duration_s_ = numberField(*dur, prefix + "duration_s");
    }
    w.validate();
    return w;
}

json::Value Waveform::toJson() const {
    const KindSpec& s = spec(kind_);
    json::Value v;
    v.set("type", s.name);
    if (!name_.empty()) v.set("name", name_);
    if (!description_.empty()) v.set("description", description_);
    if (kind_ != Kind::Csv) v.set("duration_s", duration_s_);
    v.set("Vmax_V", vmax_V_);
    v.set("across", toString(across_));
    for (int i = 0; i < s.fieldCount; ++i) v.set(s.fields[i].name, p_[i]);
    if (kind_ == Kind::Pwl) {
        json::Array pts;
        for (const auto& [t, V] : points()) pts.push_back(json::Array{t, V});
        v.set("points", std::move(pts));
    }
    if (kind_ == Kind::Csv) v.set("file", file_);
    return v;
}

Waveform scaled(const Waveform& w, double factor) {
    if (!(factor > 0) || !std::isfinite(factor)) throw WaveformError("scale factor must be > 0, got " + formatNumber(factor));
    json::Value v = w.toJson();
    if (w.kind() == Waveform::Kind::Csv) {
        // The table itself, as a pwl: a scaled copy no longer is the file.
        json::Value p;
        p.set("type", "pwl");
        p.set("name", w.name());
        if (!w.description().empty()) p.set("description", w.description());
        p.set("duration_s", w.duration_s());
        p.set("Vmax_V", w.vmax_V());
        p.set("across", toString(w.across()));
        json::Array pts;
        for (const auto& [t, V] : w.points()) pts.push_back(json::Array{t, V});
        p.set("points", json::Value(pts));
        v = p;
    }
    json::Value out;
    for (const auto& [key, val] : v.asObject()) {
        const bool volts = key.size() > 2 && key.compare(key.size() - 2, 2, "_V") == 0 && val.isNumber();
        if (key == "Vmax_V") {
            out.set(key, std::min(kSupplyMax_V, val.asNumber() * factor));
        } else if (volts) {
            out.set(key, val.asNumber() * factor);
        } else if (key == "points") {
            json::Array pts;
            for (const json::Value& pt : val.asArray())
                pts.push_back(json::Array{pt.asArray()[0], pt.asArray()[1].asNumber() * factor});
            out.set(key, json::Value(pts));
        } else {
            out.set(key, val);
        }
    }
    return Waveform::fromJson(out);
}

} // namespace sma
