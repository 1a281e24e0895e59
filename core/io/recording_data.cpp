#include "io/recording_data.h"

#include <utility>

namespace sma {
namespace {

std::string prefixed(const std::string& file, std::size_t line, const std::string& message) {
    std::string s = file.empty() ? std::string("<recording>") : file;
    if (line > 0) {
        s += ':';
        s += std::to_string(line);
    }
    s += ": ";
    s += message;
    return s;
}

template <class Names>
void requireColumnsImpl(const Recording& rec, const Names& names, const std::string& path) {
    std::string missing;
    for (const auto& n : names) {
        if (rec.column(n)) continue;
        if (!missing.empty()) missing += ", ";
        missing += n;
    }
    if (missing.empty()) return;
    std::string has;
    for (const std::string& c : rec.columns) has += (has.empty() ? "" : ", ") + c;
    throw RecordingError(path.empty() ? rec.source : path, 0, 0, 0,
                         "missing column(s) " + missing + " (the file has: " + (has.empty() ? "none" : has) + ")");
}

} // namespace

RecordingError::RecordingError(std::string file, std::size_t line, std::size_t column, std::size_t character,
                               const std::string& message)
    : std::runtime_error(prefixed(file, line, message)), file_(std::move(file)), line_(line), column_(column),
      character_(character), message_(message) {}

const std::vector<double>* Recording::column(std::string_view name) const {
    for (std::size_t i = 0; i < columns.size() && i < data.size(); ++i)
        if (columns[i] == name) return &data[i];
    return nullptr;
}

std::optional<std::string> Recording::meta(std::string_view key) const {
    for (const auto& [k, v] : metadata)
        if (k == key) return v;
    return std::nullopt;
}

void requireColumns(const Recording& rec, std::initializer_list<std::string_view> names, const std::string& path) {
    requireColumnsImpl(rec, names, path);
}

void requireColumns(const Recording& rec, const std::vector<std::string>& names, const std::string& path) {
    requireColumnsImpl(rec, names, path);
}

} // namespace sma
