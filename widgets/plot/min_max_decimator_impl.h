#pragma once
// Template part of min_max_decimator.h.
#include <algorithm>
#include <cmath>

namespace sma::ui::detail {

// Calls push(t, v) for the decimated points of rows [a, b) with value(row), one pixel
// column per bucket of the time range. With gap(t), a pixel column without a single number
// calls gap(t) (the line breaks there).
template <class V, class Emit, class Gap>
void decimateRows(const SampleTable& tab, std::size_t a, std::size_t b, double t0, double t1, int px, V&& value,
                  Emit&& push, Gap&& gap) {
    const double span = t1 - t0;
    std::size_t i = a;
    for (int p = 0; p < px && i < b; ++p) {
        const double edge = p + 1 == px ? INFINITY : t0 + span * (p + 1) / px;
        std::size_t end = i;
        // Rows of this column: advance until the edge (linear scan; rows are visited once).
        while (end < b && tab.time(end) < edge) ++end;
        if (end == i) continue;
        std::size_t iMin = b, iMax = b;
        double vMin = 0, vMax = 0;
        for (std::size_t k = i; k < end; ++k) {
            const double v = value(k);
            if (std::isnan(v)) continue;
            if (iMin == b || v < vMin) { vMin = v; iMin = k; }
            if (iMax == b || v > vMax) { vMax = v; iMax = k; }
        }
        if (iMin != b) {
            if (iMin == iMax) push(tab.time(iMin), vMin);
            else if (iMin < iMax) { push(tab.time(iMin), vMin); push(tab.time(iMax), vMax); }
            else { push(tab.time(iMax), vMax); push(tab.time(iMin), vMin); }
        } else {
            gap(tab.time(i));
        }
        i = end;
    }
}

} // namespace sma::ui::detail

namespace sma::ui {

template <class F>
QList<QPointF> decimateMinMaxBy(const SampleTable& table, double t0, double t1, int pixelColumns, F&& f) {
    QList<QPointF> out;
    if (table.empty() || !(t1 >= t0)) return out;
    const int px = std::max(1, pixelColumns);
    std::size_t a = table.lowerBound(t0);
    std::size_t b = table.lowerBound(std::nextafter(t1, INFINITY));
    if (a > 0) --a;               // one before the range
    if (b < table.size()) ++b;    // one after
    out.reserve(qsizetype(std::min<std::size_t>(b - a, 2 * std::size_t(px) + 4)));
    auto push = [&](double t, double v) { out.append(QPointF(t, v)); };
    if (b - a <= 2 * std::size_t(px) + 2) {
        for (std::size_t k = a; k < b; ++k) {
            const double v = f(k);
            if (!std::isnan(v)) push(table.time(k), v);
        }
        return out;
    }
    detail::decimateRows(table, a, b, table.time(a), table.time(b - 1), px, f, push, [](double) {});
    return out;
}

} // namespace sma::ui
