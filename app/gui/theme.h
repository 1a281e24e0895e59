#pragma once
// Light and dark application palettes (Fusion style, so they look the same on every
// desktop). The plots take their own colours from widgets/plot/plot_palette.h.
namespace sma::gui {
void applyTheme(bool dark);
}
