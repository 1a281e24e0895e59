#include "cli/cli_output.h"

#include <stdexcept>

#include "cli/arg_parser.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <locale>
#include <sstream>

namespace sma::cli {

std::string fixed(double v, int decimals) {
    std::ostringstream os;
    os.imbue(std::locale::classic());
    os.setf(std::ios::fixed);
    os.precision(decimals);
    os << v;
    return os.str();
}

std::string cell(double v, int decimals, int width) {
    std::string s = std::isfinite(v) ? fixed(v, decimals) : "-";
    if (static_cast<int>(s.size()) < width) s.insert(0, std::size_t(width) - s.size(), ' ');
    return s;
}

void printJson(const json::Value& v) { std::cout << json::dump(v, -1) << "\n" << std::flush; }

SystemKind systemOption(const ArgParser& ap, const std::string& command) {
    try {
        return parseSystemKind(ap.get("system"));
    } catch (const std::invalid_argument& e) {
        throw UsageError(command + ": --system: " + e.what());
    }
}

} // namespace sma::cli
