#include "calibration/calibration_input.h"

#include <algorithm>
#include <cmath>
#include <locale>
#include <sstream>
#include <stdexcept>

#include "io/number_format.h"

namespace sma::cal {
namespace {
std::string label(const std::string& source) { return source.empty() ? std::string("<data>") : source; }
std::string num(double v) { return formatBrief(v); }
} // namespace

const std::vector<double>& requireColumn(const Recording& rec, std::string_view name) {
    requireColumns(rec, {name}, rec.source);
    return *rec.column(name);
}

std::string_view firstPresentColumn(const Recording& rec, std::initializer_list<std::string_view> candidates,
                                    const std::string& purpose) {
    for (std::string_view c : candidates)
        if (rec.column(c)) return c;
    std::string want, has;
    for (std::string_view c : candidates) want += (want.empty() ? "" : " or ") + std::string(c);
    for (const auto& c : rec.columns) has += (has.empty() ? "" : ", ") + c;
    throw RecordingError(label(rec.source), 0, 0, 0,
                         "missing column " + want + " (" + purpose + "; the file has: " +
                             (has.empty() ? "none" : has) + ")");
}

void requireFinite(const std::vector<double>& v, std::string_view column, const std::string& source) {
    for (std::size_t i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i]))
            throw std::invalid_argument(label(source) + ": column " + std::string(column) + ", data row " +
                                        std::to_string(i + 1) + ": empty or not a finite number");
}

void requireAtLeast(std::size_t have, std::size_t n, std::string_view what, const std::string& source) {
    if (have < n)
        throw std::invalid_argument(label(source) + ": " + std::string(what) + " needs at least " + std::to_string(n) +
                                    " data points, the file has " + std::to_string(have));
}

void requireNotConstant(const std::vector<double>& v, std::string_view column, const std::string& source) {
    if (v.empty()) return;
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    if (*lo == *hi)
        throw std::invalid_argument(label(source) + ": column " + std::string(column) +
                                    " is constant (every value is " + num(*lo) +
                                    "): a fit needs values that vary");
}

} // namespace sma::cal
