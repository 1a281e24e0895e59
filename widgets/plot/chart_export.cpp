#include "widgets/plot/chart_export.h"

#include <QFileInfo>
#include <QGraphicsView>
#include <QPainter>
#include <QPixmap>
#include <QSvgGenerator>
#include <QWidget>

namespace sma::ui {

namespace {
// Exports are antialiased whatever the live view does.
struct SmoothWhileExporting {
    explicit SmoothWhileExporting(QWidget* w) : view(qobject_cast<QGraphicsView*>(w)) {
        if (view) {
            was = view->renderHints().testFlag(QPainter::Antialiasing);
            view->setRenderHint(QPainter::Antialiasing, true);
        }
    }
    ~SmoothWhileExporting() {
        if (view) view->setRenderHint(QPainter::Antialiasing, was);
    }
    QGraphicsView* view;
    bool was = false;
};
} // namespace

QString exportWidgetPng(QWidget* w, const QString& path) {
    SmoothWhileExporting smooth(w);
    const QPixmap pm = w->grab();
    if (pm.isNull()) return QStringLiteral("%1: nothing to draw (the view has no size)").arg(path);
    if (!pm.save(path, "PNG")) return QStringLiteral("%1: cannot write the PNG file").arg(path);
    return {};
}

QString exportWidgetSvg(QWidget* w, const QString& path, const QString& title) {
    QSvgGenerator gen;
    gen.setFileName(path);
    gen.setSize(w->size());
    gen.setViewBox(QRect(QPoint(0, 0), w->size()));
    gen.setTitle(title);
    gen.setDescription(QStringLiteral("SMA SelfSense"));
    SmoothWhileExporting smooth(w);
    QPainter painter;
    if (!painter.begin(&gen)) return QStringLiteral("%1: cannot write the SVG file").arg(path);
    w->render(&painter);
    painter.end();
    if (!QFileInfo(path).exists() || QFileInfo(path).size() == 0)
        return QStringLiteral("%1: the SVG file is empty").arg(path);
    return {};
}

QString exportWidget(QWidget* w, const QString& path, const QString& title) {
    if (path.endsWith(QStringLiteral(".svg"), Qt::CaseInsensitive)) return exportWidgetSvg(w, path, title);
    return exportWidgetPng(w, path);
}

} // namespace sma::ui
