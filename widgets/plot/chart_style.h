#pragma once
// Applies the light/dark appearance to a chart and its axes (no Qt Charts theme: the themes
// change the series colours too, and ours are the colour-blind-safe palette).
#include "widgets/plot/plot_palette.h"

class QChart;
class QChartView;
class QValueAxis;

namespace sma::ui {

void styleChart(QChart* chart, const PlotAppearance& a);
void applyRenderHints(QChartView* view, const PlotAppearance& a);
// A chart view set up for streaming: no animations, no antialiasing (PlotAppearance), no OpenGL (it crashes
// under the offscreen platform and gains nothing at ~2 points per pixel column).
void prepareChartView(QChartView* view);
// Sets the range with ticks at 1, 2 or 5 x 10^n (about `target` of them) and as many
// decimals as the step needs. Use instead of QValueAxis::setRange.
void setNiceRange(QValueAxis* axis, double lo, double hi, int target = 5);

} // namespace sma::ui
