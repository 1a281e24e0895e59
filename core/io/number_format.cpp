#include "io/number_format.h"

namespace sma {

std::string formatShortest(double v) {
    char buf[32];
    return std::string(buf, formatShortest(buf, buf + sizeof buf, v));
}

std::string formatBrief(double v) {
    char buf[32];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6).ptr);
}

} // namespace sma
