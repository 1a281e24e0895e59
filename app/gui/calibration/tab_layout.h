#pragma once
// The pieces every calibration tab lays out the same way: a selectable, top-aligned result text
// of a few lines, the left-hand controls column headed by "Open…" and the file it opened, beside
// the tab's plot (or two plots one above the other).
#include <QLabel>
#include <QPushButton>
#include <QSplitter>
#include <QVBoxLayout>
#include <QWidget>

#include <functional>

namespace sma::gui {

// A word-wrapped, selectable result label at least `lines` text lines tall.
QLabel* makeResultLabel(QWidget* parent, int lines, const QString& text = {});

// The controls column (no margins) with `open` and `file` as its first rows.
QVBoxLayout* makeControlsColumn(QWidget* column, QWidget* open, QWidget* file);

// The tab's layout: the controls column, minWidth to maxWidth wide, and beside it `view`, which
// takes the rest of the width.
void placeBesideControls(QWidget* tab, QWidget* controls, int minWidth, int maxWidth, QWidget* view);

// Two plots one above the other, the divider movable.
QSplitter* stackPlots(QWidget* parent, QWidget* top, QWidget* bottom);

// Where the file dialogs start before a file was opened (the main window: the session folder).
void setCalibrationStartFolder(const QString& dir);
QString calibrationStartFolder();

// Clicking `button` asks for a file (dialog `title`, name `filter`, starting in the folder of
// *lastPath as it is then, or in the calibration start folder while it is empty) and hands a
// chosen one to `open`.
void onOpenFile(QPushButton* button, QWidget* owner, const QString& title, const QString& filter,
                const QString* lastPath, std::function<void(const QString&)> open);

} // namespace sma::gui
