#pragma once
// The CSV of a batch (`estimate` and `calibrate` over several recordings): a header of column
// names and one row per recording (and filter), cells quoted when they hold a comma, a quote or
// a line break (RFC 4180), numbers in the shortest round-trip form, NaN as an empty cell.
#include <string>
#include <vector>

namespace sma::cli {

class BatchTable {
public:
    explicit BatchTable(std::vector<std::string> columns) : columns_(std::move(columns)) {}
    // A row: cells by column name; columns not given are empty. Unknown names are a logic error.
    void addRow(const std::vector<std::pair<std::string, std::string>>& cells);
    static std::string number(double v);  // shortest round-trip; "" for NaN
    // Writes the table; throws std::runtime_error naming the path when it cannot.
    void write(const std::string& path) const;
    std::size_t rows() const { return rows_.size(); }

private:
    std::vector<std::string> columns_;
    std::vector<std::vector<std::string>> rows_;
};

} // namespace sma::cli
