#pragma once
// Colours and line styles shared by every view. The series colours are the Okabe-Ito
// palette (Okabe & Ito 2008), distinguishable with every common colour-vision deficiency;
// in the dark theme black is replaced by a light grey.
#include <QColor>

namespace sma::ui {

struct PlotAppearance {
    bool dark = false;
    double lineWidth = 1.0; // px; wider for teaching and screen capture (1 px draws fastest)
    // Smooth (antialiased) lines cost most of a frame's painting at 1 kHz, so live views
    // draw without; exports (PNG, SVG) are always antialiased.
    bool antialias = false;
    bool operator==(const PlotAppearance&) const = default;
};

// i-th series colour (cycles through 8).
QColor seriesColor(int i, bool dark);
// Sequential colour for a trajectory coloured by time, u in [0, 1] (old -> new): an
// approximation of viridis, which stays readable in grey and for colour-blind viewers.
QColor timeColor(double u);
QColor textColor(bool dark);
QColor gridColor(bool dark);
QColor backgroundColor(bool dark);

// Indices into the palette with a fixed meaning across views.
namespace colors {
inline constexpr int black = 0, orange = 1, skyBlue = 2, green = 3, yellow = 4, blue = 5, vermillion = 6,
                     purple = 7;
}

} // namespace sma::ui
