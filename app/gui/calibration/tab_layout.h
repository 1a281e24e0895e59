#pragma once
// The pieces every calibration tab lays out the same way: a selectable, top-aligned result text
// of a few lines, and the left-hand controls column headed by "Open…" and the file it opened.
#include <QLabel>
#include <QVBoxLayout>
#include <QWidget>

namespace sma::gui {

// A word-wrapped, selectable result label at least `lines` text lines tall.
QLabel* makeResultLabel(QWidget* parent, int lines, const QString& text = {});

// The controls column (no margins) with `open` and `file` as its first rows.
QVBoxLayout* makeControlsColumn(QWidget* column, QWidget* open, QWidget* file);

} // namespace sma::gui
