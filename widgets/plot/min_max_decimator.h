#pragma once
// Reduces one column of a SampleTable over a time range to about two points per pixel
// column: in each column the minimum and the maximum, in the order they occurred. Peaks,
// spikes and the envelope of dense noise survive at any zoom, and a frame of an hour-long
// session costs as much as a frame of a minute (the table's per-group min/max summaries are
// used once a pixel column covers several groups).
#include <QList>
#include <QPointF>

#include "widgets/plot/sample_table.h"

namespace sma::ui {

// Points of table column col with t0 <= t <= t1 plus the nearest sample outside each end
// (so the line reaches the edges), NaN samples skipped. At most 2 per pixel column + 2;
// if the range has fewer samples than that, all of them. pixelColumns < 1 counts as 1.
// A gap - kGapSamples or more missing samples in a row, or a pixel column with no number - is
// one point with y = NaN, where Qt Charts breaks the line (never first or last).
inline constexpr int kGapSamples = 3;
QList<QPointF> decimateMinMax(const SampleTable& table, int col, double t0, double t1, int pixelColumns);

// Same for a derived value f(row) (e.g. the estimate ± 2 sd of a band): scans every row.
template <class F>
QList<QPointF> decimateMinMaxBy(const SampleTable& table, double t0, double t1, int pixelColumns, F&& f);

} // namespace sma::ui

#include "widgets/plot/min_max_decimator_impl.h"
