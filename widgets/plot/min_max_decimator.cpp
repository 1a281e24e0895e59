#include "widgets/plot/min_max_decimator.h"

#include <algorithm>
#include <cmath>

namespace sma::ui {

QList<QPointF> decimateMinMax(const SampleTable& table, int col, double t0, double t1, int pixelColumns) {
    QList<QPointF> out;
    if (table.empty() || col < 0 || col >= table.columnCount() || !(t1 >= t0)) return out;
    const int px = std::max(1, pixelColumns);
    std::size_t a = table.lowerBound(t0);
    std::size_t b = table.lowerBound(std::nextafter(t1, INFINITY));
    if (a > 0) --a;
    if (b < table.size()) ++b;
    const std::size_t n = b - a;
    auto push = [&](double t, double v) { out.append(QPointF(t, v)); };
    // A gap in the data (R is unknown at 0 V) is a NaN point: Qt Charts breaks the line there
    // instead of drawing a straight segment across. Isolated missing samples are just skipped.
    auto gap = [&](double t) {
        if (!out.isEmpty() && !std::isnan(out.back().y())) out.append(QPointF(t, NAN));
    };
    if (n <= 2 * std::size_t(px) + 2) {
        out.reserve(qsizetype(n));
        int nanRun = 0;
        for (std::size_t k = a; k < b; ++k) {
            const float v = table.value(k, col);
            if (!std::isnan(v)) {
                push(table.time(k), v);
                nanRun = 0;
            } else if (++nanRun == kGapSamples) {
                gap(table.time(k));
            }
        }
        if (!out.isEmpty() && std::isnan(out.back().y())) out.removeLast();
        return out;
    }
    out.reserve(2 * px + 4);
    const double tA = table.time(a), tB = table.time(b - 1);
    const double span = tB - tA;
    // Rows per pixel column: with many groups per column, read the summaries (exact min/max
    // values; the points sit at the column's first and last sample times, min first when
    // the data fell, which is invisible at one pixel).
    if (n / std::size_t(px) >= 4 * SampleTable::kSummaryRows) {
        std::size_t i = a;
        for (int p = 0; p < px && i < b; ++p) {
            const double edge = p + 1 == px ? INFINITY : tA + span * (p + 1) / px;
            std::size_t end = p + 1 == px ? b : std::min(b, table.lowerBound(edge));
            if (end <= i) continue;
            float mn, mx;
            table.minMax(col, i, end, mn, mx);
            if (!std::isnan(mn)) {
                const float first = table.value(i, col), last = table.value(end - 1, col);
                const bool falling = !std::isnan(first) && !std::isnan(last) && last < first;
                const double ta = table.time(i), tb = table.time(end - 1);
                if (mn == mx) push(ta, mn);
                else if (falling) { push(ta, mx); push(tb, mn); }
                else { push(ta, mn); push(tb, mx); }
            } else {
                gap(table.time(i));
            }
            i = end;
        }
        if (!out.isEmpty() && std::isnan(out.back().y())) out.removeLast();
        return out;
    }
    detail::decimateRows(table, a, b, tA, tB, px, [&](std::size_t k) { return double(table.value(k, col)); }, push, gap);
    if (!out.isEmpty() && std::isnan(out.back().y())) out.removeLast();
    return out;
}

} // namespace sma::ui
