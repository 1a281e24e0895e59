#pragma once
// Applies the light/dark appearance to a chart and its axes (no Qt Charts theme: the themes
// change the series colours too, and ours are the colour-blind-safe palette).
#include "widgets/plot/plot_palette.h"

class QChart;
class QChartView;

namespace sma::ui {

void styleChart(QChart* chart, const PlotAppearance& a);
// A chart view set up for streaming: no animations, antialiasing, no OpenGL (it crashes
// under the offscreen platform and gains nothing at ~2 points per pixel column).
void prepareChartView(QChartView* view);

} // namespace sma::ui
