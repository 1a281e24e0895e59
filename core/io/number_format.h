#pragma once
// The program's locale-independent number formatting, one copy: std::to_chars never looks at
// the locale (a German desktop must not write "2,5" into a file or a message) and never
// allocates. Files, JSON, recordings and editors use the shortest round-trip form; messages
// the six significant digits of printf's %g.
#include <charconv>
#include <string>

namespace sma {

// Room formatShortest needs at most ("-2.2250738585072014e-308").
inline constexpr int kMaxShortestChars = 24;

// The shortest text that reads back to the same double ("0.1", "1e-07", "3", "inf", "nan").
// Returns one past the last character written.
inline char* formatShortest(char* first, char* last, double v) { return std::to_chars(first, last, v).ptr; }
std::string formatShortest(double v);

// Six significant digits, as printf's %g in the C locale ("0.333333", "1e+06", "-0"): for
// messages, where all seventeen digits would be noise.
std::string formatBrief(double v);

} // namespace sma
