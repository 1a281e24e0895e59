#include "app/gui/calibration/tab_layout.h"

#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>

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

void placeBesideControls(QWidget* tab, QWidget* controls, int minWidth, int maxWidth, QWidget* view) {
    controls->setMinimumWidth(minWidth);
    controls->setMaximumWidth(maxWidth);
    auto* lay = new QHBoxLayout(tab);
    lay->addWidget(controls);
    lay->addWidget(view, 1);
}

QSplitter* stackPlots(QWidget* parent, QWidget* top, QWidget* bottom) {
    auto* plots = new QSplitter(Qt::Vertical, parent);
    plots->addWidget(top);
    plots->addWidget(bottom);
    return plots;
}

namespace {
QString& startFolder() {
    static QString dir;
    return dir;
}
} // namespace

void setCalibrationStartFolder(const QString& dir) { startFolder() = dir; }
QString calibrationStartFolder() { return startFolder(); }

void onOpenFile(QPushButton* button, QWidget* owner, const QString& title, const QString& filter,
                const QString* lastPath, std::function<void(const QString&)> open) {
    QObject::connect(button, &QPushButton::clicked, owner, [=] {
        const QString start = lastPath->isEmpty() ? startFolder() : QFileInfo(*lastPath).absolutePath();
        const QString p = QFileDialog::getOpenFileName(owner, title, start, filter);
        if (!p.isEmpty()) open(p);
    });
}

} // namespace sma::gui
