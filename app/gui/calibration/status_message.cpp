#include "app/gui/calibration/status_message.h"

#include "widgets/plot/plot_palette.h"

namespace sma::gui {

StatusMessage::StatusMessage(QWidget* parent) : QLabel(parent) {
    setWordWrap(true);
    setTextInteractionFlags(Qt::TextSelectableByMouse);
    setTextFormat(Qt::PlainText);
    setMinimumHeight(fontMetrics().height() + 4);
}

void StatusMessage::showError(const QString& text) {
    error_ = true;
    // Vermillion of the plot palette: readable on the light and the dark theme.
    setStyleSheet(QStringLiteral("QLabel { color: %1; font-weight: bold; }")
                      .arg(ui::seriesColor(ui::colors::vermillion, false).name()));
    setText(text);
}

void StatusMessage::showInfo(const QString& text) {
    error_ = false;
    setStyleSheet(QString());
    setText(text);
}

} // namespace sma::gui
