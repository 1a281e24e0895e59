#include "widgets/plot/plot_palette.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace sma::ui {

QColor seriesColor(int i, bool dark) {
    static const std::array<QColor, 8> okabeIto{QColor(0, 0, 0),       QColor(230, 159, 0), QColor(86, 180, 233),
                                                QColor(0, 158, 115),   QColor(240, 228, 66), QColor(0, 114, 178),
                                                QColor(213, 94, 0),    QColor(204, 121, 167)};
    const int k = ((i % 8) + 8) % 8;
    if (k == 0 && dark) return QColor(230, 230, 230);
    if (k == 5 && dark) return QColor(60, 150, 230); // the blue is too dark on a dark background
    return okabeIto[std::size_t(k)];
}

QColor timeColor(double u) {
    // Five viridis stops, linearly interpolated.
    static const std::array<std::array<double, 3>, 5> stops{{{68, 1, 84}, {59, 82, 139}, {33, 145, 140},
                                                            {94, 201, 98}, {253, 231, 37}}};
    u = std::clamp(std::isfinite(u) ? u : 0.0, 0.0, 1.0) * 4.0;
    const int k = std::min(3, int(u));
    const double f = u - k;
    auto mix = [&](int c) { return int(std::lround(stops[k][c] + f * (stops[k + 1][c] - stops[k][c]))); };
    return QColor(mix(0), mix(1), mix(2));
}

QColor textColor(bool dark) { return dark ? QColor(225, 225, 225) : QColor(30, 30, 30); }
QColor gridColor(bool dark) { return dark ? QColor(70, 70, 70) : QColor(215, 215, 215); }
QColor backgroundColor(bool dark) { return dark ? QColor(32, 33, 36) : QColor(255, 255, 255); }

} // namespace sma::ui
