#pragma once
// Saves what a chart view shows as PNG (at the screen's device pixel ratio) or SVG (vector,
// QSvgGenerator). Errors come back as a message naming the file.
#include <QString>

class QChartView;
class QWidget;

namespace sma::ui {

// Returns an empty string on success, else what went wrong.
QString exportWidgetPng(QWidget* w, const QString& path);
QString exportWidgetSvg(QWidget* w, const QString& path, const QString& title);
// By extension (.png / .svg).
QString exportWidget(QWidget* w, const QString& path, const QString& title);

} // namespace sma::ui
