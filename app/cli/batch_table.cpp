#include "cli/batch_table.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "io/number_format.h"

namespace sma::cli {
namespace {
std::string quoted(const std::string& cell) {
    if (cell.find_first_of(",\"\r\n") == std::string::npos) return cell;
    std::string q = "\"";
    for (char c : cell) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}
} // namespace

void BatchTable::addRow(const std::vector<std::pair<std::string, std::string>>& cells) {
    std::vector<std::string> row(columns_.size());
    for (const auto& [name, value] : cells) {
        std::size_t c = 0;
        while (c < columns_.size() && columns_[c] != name) ++c;
        if (c == columns_.size()) throw std::logic_error("batch table: no column '" + name + "'");
        row[c] = value;
    }
    rows_.push_back(std::move(row));
}

std::string BatchTable::number(double v) { return std::isnan(v) ? std::string() : formatShortest(v); }

void BatchTable::write(const std::string& path) const {
    std::ofstream f(path);
    if (!f) throw std::runtime_error(path + ": cannot write");
    for (std::size_t c = 0; c < columns_.size(); ++c) f << (c ? "," : "") << quoted(columns_[c]);
    f << "\n";
    for (const auto& row : rows_) {
        for (std::size_t c = 0; c < row.size(); ++c) f << (c ? "," : "") << quoted(row[c]);
        f << "\n";
    }
    if (!f.flush()) throw std::runtime_error(path + ": write failed");
}

} // namespace sma::cli
