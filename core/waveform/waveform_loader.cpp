// Builtin lookup and the spec dispatch of waveform_loader.h.
#include "waveform/waveform_loader.h"

#include "resources/builtin_resources.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <optional>

namespace sma {

namespace {

bool endsWithNoCase(const std::string& s, std::string_view suffix) {
    if (s.size() < suffix.size()) return false;
    return std::equal(suffix.begin(), suffix.end(), s.end() - static_cast<std::ptrdiff_t>(suffix.size()),
                      [](char a, char b) { return std::tolower(static_cast<unsigned char>(a)) == b; });
}

struct Builtin {
    std::string name;
    std::string_view text;
};

// A builtin's name is its "name" field, falling back to the resource name. The
// embedding script names resources by file stem, which a name containing a dot
// ("sine-0.1Hz") would confuse; reading the field keeps the lookup correct
// either way.
std::vector<Builtin> builtins() {
    std::vector<Builtin> out;
    for (const auto& res : resources::builtinNames("waveforms")) {
        auto text = resources::builtin("waveforms", res);
        if (!text) continue;
        std::string name = res;
        try {
            const json::Value doc = json::parse(*text);
            if (const auto* n = doc.find("name"); n && n->isString()) name = n->asString();
        } catch (const json::ParseError&) {
            // reported when it is loaded
        }
        out.push_back({name, *text});
    }
    std::sort(out.begin(), out.end(), [](const Builtin& a, const Builtin& b) { return a.name < b.name; });
    return out;
}

std::string namesList() {
    std::string out;
    for (const auto& n : builtinWaveformNames()) out += (out.empty() ? "" : ", ") + n;
    return out;
}

Waveform fromJsonFile(const std::string& path) {
    const json::Value v = json::parseFile(path, InputKind::Waveform);
    try {
        Waveform w = Waveform::fromJson(v, std::filesystem::path(path).parent_path().string());
        if (!v.contains("name")) w.setName(std::filesystem::path(path).stem().string());
        return w;
    } catch (const WaveformError& e) {
        throw WaveformError(path + ": " + e.what());
    }
}

} // namespace

std::vector<std::string> builtinWaveformNames() {
    std::vector<std::string> out;
    for (const auto& b : builtins()) out.push_back(b.name);
    return out;
}

Waveform builtinWaveform(const std::string& name) {
    for (const auto& b : builtins()) {
        if (b.name != name) continue;
        const std::string where = "builtin waveform '" + name + "'";
        json::Value v;
        try {
            v = json::parse(b.text);
        } catch (const json::ParseError& e) {
            throw json::ParseError(where + ":" + e.what(), e.line, e.column);
        }
        try {
            Waveform w = Waveform::fromJson(v);
            w.setName(name);
            return w;
        } catch (const WaveformError& e) {
            throw WaveformError(where + ": " + e.what());
        }
    }
    throw WaveformError("unknown builtin waveform '" + name + "' (builtins: " + namesList() + ")");
}

Waveform loadWaveform(const std::string& spec) {
    if (spec.empty()) throw WaveformError("no waveform given (a builtin name, a .json or a .csv file; builtins: " +
                                          namesList() + ")");
    if (endsWithNoCase(spec, ".csv")) {
        json::Value v;
        v.set("type", "csv");
        v.set("file", spec);
        return Waveform::fromJson(v); // errors name the file and line already
    }
    if (endsWithNoCase(spec, ".json")) return fromJsonFile(spec);
    for (const auto& n : builtinWaveformNames())
        if (n == spec) return builtinWaveform(spec);
    std::error_code ec;
    // Anything that exists is read as a file, so a device or a directory gets the file rule's message.
    if (std::filesystem::exists(spec, ec)) return fromJsonFile(spec);
    throw WaveformError("unknown waveform '" + spec + "': not a builtin and no such file (builtins: " +
                        namesList() + "; or give a .json or .csv file)");
}

} // namespace sma
