#include "json/json_fields.h"

#include "io/input_file.h"

namespace sma::json {

std::string FieldReader::join(const std::string& path, const std::string& key) {
    return path.empty() ? excerpt(key) : path + "." + excerpt(key);
}

const Value* FieldReader::object(const Value* obj, const std::string& path, const std::string& key) {
    const Value* v = member(obj, key);
    if (v && !v->isObject()) {
        report(join(path, key), "must be an object");
        return nullptr;
    }
    return v;
}

std::optional<double> FieldReader::number(const Value* obj, const std::string& path, const std::string& key) {
    const Value* v = member(obj, key);
    if (!v) return std::nullopt;
    if (!v->isNumber()) {
        report(join(path, key), "must be a number");
        return std::nullopt;
    }
    return v->asNumber();
}

std::optional<std::string> FieldReader::string(const Value* obj, const std::string& path, const std::string& key) {
    const Value* v = member(obj, key);
    if (!v) return std::nullopt;
    if (!v->isString()) {
        report(join(path, key), "must be a string");
        return std::nullopt;
    }
    return v->asString();
}

std::optional<bool> FieldReader::boolean(const Value* obj, const std::string& path, const std::string& key) {
    const Value* v = member(obj, key);
    if (!v) return std::nullopt;
    if (!v->isBool()) {
        report(join(path, key), "must be true or false");
        return std::nullopt;
    }
    return v->asBool();
}

} // namespace sma::json
