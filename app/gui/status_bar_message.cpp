#include "app/gui/status_bar_message.h"

#include <QResizeEvent>
#include <QSizePolicy>

#include <algorithm>

namespace sma::gui {

StatusBarMessage::StatusBarMessage(QWidget* parent) : QLabel(parent) {
    // Ignored: the label never asks for the message's width, so the permanent labels keep
    // theirs and the message gets what is left.
    setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    setMinimumWidth(0);
    setContentsMargins(4, 0, 4, 0);
    expiry_.setSingleShot(true);
    connect(&expiry_, &QTimer::timeout, this, &StatusBarMessage::clearMessage);
}

void StatusBarMessage::showMessage(const QString& text, int timeoutMs) {
    full_ = text;
    setToolTip(text);
    elide();
    if (timeoutMs > 0)
        expiry_.start(timeoutMs);
    else
        expiry_.stop();
}

void StatusBarMessage::clearMessage() {
    full_.clear();
    setToolTip(QString());
    setText(QString());
    expiry_.stop();
}

void StatusBarMessage::resizeEvent(QResizeEvent* e) {
    QLabel::resizeEvent(e);
    elide();
}

void StatusBarMessage::elide() {
    const QMargins m = contentsMargins();
    const int room = std::max(0, width() - m.left() - m.right());
    setText(fontMetrics().elidedText(full_, Qt::ElideRight, room));
}

} // namespace sma::gui
