#include "app/gui/calibration/tab_layout.h"

namespace sma::gui {

QLabel* makeResultLabel(QWidget* parent, int lines, const QString& text) {
    auto* l = new QLabel(text, parent);
    l->setWordWrap(true);
    l->setTextInteractionFlags(Qt::TextSelectableByMouse);
    l->setAlignment(Qt::AlignLeft | Qt::AlignTop);
    l->setMinimumHeight(l->fontMetrics().height() * lines);
    return l;
}

QVBoxLayout* makeControlsColumn(QWidget* column, QWidget* open, QWidget* file) {
    auto* c = new QVBoxLayout(column);
    c->setContentsMargins(0, 0, 0, 0);
    if (open) c->addWidget(open);
    if (file) c->addWidget(file);
    return c;
}

} // namespace sma::gui
