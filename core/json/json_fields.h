#pragma once
// Typed reads of the members of a JSON object, each problem named with the field's dotted path
// ("material.Ms_C: must be a number"), for the file formats that check every field: parameter
// sets (model/material_params.cpp, which lists every problem at once) and rig files
// (devices/rig/rig_config.cpp, which stops at the first). The reader finds and words the
// problem; what happens to it is the caller's Report.
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>

#include "json/json_value.h"

namespace sma::json {

class FieldReader {
public:
    // Called with the dotted field and the problem ("must be a string"); may throw.
    using Report = std::function<void(const std::string& field, const std::string& problem)>;

    explicit FieldReader(Report report) : report_(std::move(report)) {}

    // "path.key" ("key" at the top); the key excerpted, since a key in a file can be megabytes.
    static std::string join(const std::string& path, const std::string& key);

    // The member, or nullptr when obj is null or has none (not a problem: the caller decides
    // whether the field is required).
    static const Value* member(const Value* obj, const std::string& key) { return obj ? obj->find(key) : nullptr; }

    // The member when it has the type; absent: nullptr / nullopt; of another type: reported
    // ("must be an object", "must be a number", "must be a string", "must be true or false")
    // and nullptr / nullopt.
    const Value* object(const Value* obj, const std::string& path, const std::string& key);
    std::optional<double> number(const Value* obj, const std::string& path, const std::string& key);
    std::optional<std::string> string(const Value* obj, const std::string& path, const std::string& key);
    std::optional<bool> boolean(const Value* obj, const std::string& path, const std::string& key);

    // Reports each member whose key is not `known` as "<path.key>: <problem>" ("unknown key"):
    // a typo ("Ms" for "Ms_C") must not pass silently.
    template <class Known>
    void rejectUnknown(const Value* obj, const std::string& path, const Known& known, const char* problem) {
        if (!obj || !obj->isObject()) return;
        for (const auto& [key, _] : obj->asObject()) {
            bool found = false;
            for (const auto& k : known) found = found || key == k;
            if (!found) report(join(path, key), problem);
        }
    }

    void report(const std::string& field, const std::string& problem) const { report_(field, problem); }

private:
    Report report_;
};

} // namespace sma::json
