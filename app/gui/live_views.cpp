#include "app/gui/live_views.h"

#include <QComboBox>
#include <QDir>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QJsonArray>
#include <QLabel>
#include <QPushButton>
#include <QSplitter>
#include <QVBoxLayout>

#include "app/gui/live_data.h"
#include "widgets/plot/time_series_plot.h"

namespace sma::gui {

using ui::AxisSide;
using ui::TimeSeriesPlot;
namespace c = ui::colors;

LiveViews::LiveViews(LiveData* liveData, QWidget* parent) : QWidget(parent) {
    ui::SampleTable* m = &liveData->measured();
    ui::SampleTable* e = &liveData->estimates();
    auto make = [&](const QString& title, const QString& left, const QString& right = {}) {
        auto* p = new TimeSeriesPlot(title, left, right, this);
        p->setObjectName(title);
        p->setEvents(&liveData->events());
        plots_.push_back(p);
        return p;
    };
    TimeSeriesPlot* v = make(tr("Voltage"), tr("V (V)"));
    v->addSeries({tr("V_cmd"), m, mcol::Vcmd, c::black, AxisSide::Left, Qt::DashLine});
    v->addSeries({tr("V_T"), m, mcol::VT, c::orange});
    v->addSeries({tr("V_sma"), m, mcol::Vsma, c::blue});
    TimeSeriesPlot* r = make(tr("Resistance"), tr("R (Ω)"));
    r->addSeries({tr("R measured"), m, mcol::R, c::skyBlue});
    r->addSeries({tr("R predicted"), e, ecol::Rpred, c::vermillion});
    TimeSeriesPlot* d = make(tr("Displacement"), tr("δ (mm)"));
    d->addBand({tr("±2σ"), e, ecol::delta, ecol::deltaSd, 2.0, c::blue});
    d->addSeries({tr("δ measured"), m, mcol::delta, c::orange});
    d->addSeries({tr("δ estimated"), e, ecol::delta, c::blue});
    // The DAQ board's own EKF (issue 22): drawn when the board sends it; a legend click hides it.
    d->addSeries({tr("δ on-board"), e, ecol::deltaOnboard, c::purple, AxisSide::Left, Qt::DashLine});
    TimeSeriesPlot* ts = make(tr("Temperature and stress"), tr("T (°C)"), tr("σ (MPa)"));
    ts->addSeries({tr("T"), e, ecol::T, c::vermillion});
    ts->addSeries({tr("σ"), e, ecol::sigma, c::green, AxisSide::Right});
    ts->addSeries({tr("T on-board"), e, ecol::Tonboard, c::vermillion, AxisSide::Left, Qt::DashLine});
    ts->addSeries({tr("σ on-board"), e, ecol::sigmaOnboard, c::green, AxisSide::Right, Qt::DashLine});
    TimeSeriesPlot* x = make(tr("Martensite fractions"), tr("fraction"));
    x->addSeries({tr("ξ"), e, ecol::xi, c::purple});
    x->addSeries({tr("ξs"), e, ecol::xiS, c::green});
    x->axis(AxisSide::Left).setFixed(-0.05, 1.05);
    TimeSeriesPlot* n = make(tr("Innovation and NIS"), tr("ν (Ω)"), tr("NIS"));
    n->addSeries({tr("innovation"), e, ecol::innov, c::skyBlue});
    n->addSeries({tr("NIS"), e, ecol::nis, c::orange, AxisSide::Right});
    // NIS is chi-square(1) for a consistent filter (99.9 % below 10.8); its outliers would
    // squash the trace, so the axis starts fixed (right-click: autoscale).
    n->axis(AxisSide::Right).setFixed(0, 20);

    auto* bar = new QHBoxLayout;
    bar->addWidget(new QLabel(tr("Time window"), this));
    window_ = new QComboBox(this);
    for (double s : {5.0, 10.0, 30.0, 60.0, 120.0, 300.0, 600.0}) window_->addItem(tr("%1 s").arg(s), s);
    window_->addItem(tr("all"), 0.0);
    window_->setCurrentIndex(2);
    bar->addWidget(window_);
    auto* follow = new QPushButton(tr("Follow all"), this);
    follow->setToolTip(tr("Return every view to the live edge (double-click a view does the same for it)"));
    bar->addWidget(follow);
    hint_ = new QLabel(tr("wheel: zoom time · Ctrl+wheel: zoom value · drag: pan · click: cursor A · Shift+click: cursor B · right-click: axes, export"), this);
    hint_->setStyleSheet(QStringLiteral("color: gray"));
    hint_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred); // never widens the window
    hint_->setToolTip(hint_->text());
    bar->addWidget(hint_, 1);

    auto* grid = new QGridLayout;
    grid->setSpacing(2);
    for (int i = 0; i < int(plots_.size()); ++i) grid->addWidget(plots_[std::size_t(i)], i / 2, i % 2);
    auto* lay = new QVBoxLayout(this);
    lay->setContentsMargins(2, 2, 2, 2);
    lay->addLayout(bar);
    lay->addLayout(grid, 1);

    connect(window_, &QComboBox::currentIndexChanged, this, [this] { setTimeWindow(window_->currentData().toDouble()); });
    connect(follow, &QPushButton::clicked, this, &LiveViews::followAll);
    for (TimeSeriesPlot* p : plots_)
        connect(p, &TimeSeriesPlot::viewRangeChanged, this, [this, p](double a, double b) { syncRange(p, a, b); });
    setTimeWindow(30.0);
}

TimeSeriesPlot* LiveViews::plot(const QString& title) const {
    for (auto* p : plots_)
        if (p->title() == title) return p;
    return nullptr;
}

void LiveViews::syncRange(TimeSeriesPlot* from, double t0, double t1) {
    if (syncing_) return;
    syncing_ = true;
    for (auto* p : plots_)
        if (p != from) p->setViewRange(t0, t1);
    syncing_ = false;
}

void LiveViews::setTimeWindow(double seconds) {
    for (auto* p : plots_) p->setTimeWindow(seconds);
    const int i = window_->findData(seconds > 0 ? seconds : 0.0);
    if (i >= 0 && i != window_->currentIndex()) {
        QSignalBlocker b(window_);
        window_->setCurrentIndex(i);
    }
    refresh();
}

double LiveViews::timeWindow() const { return plots_.front()->timeWindow(); }

void LiveViews::setAppearance(const ui::PlotAppearance& a) {
    for (auto* p : plots_) p->setAppearance(a);
}

void LiveViews::followAll() {
    for (auto* p : plots_) p->setFollow(true);
}

void LiveViews::resetExpand() {
    for (auto* p : plots_) p->resetExpand();
}

void LiveViews::refresh() {
    for (auto* p : plots_) p->refresh();
}

QStringList LiveViews::exportAll(const QString& dir, const QString& ext) {
    QStringList errors;
    for (auto* p : plots_) {
        QString name = p->title().toLower();
        name.replace(QLatin1Char(' '), QLatin1Char('-'));
        const QString err = p->exportTo(QDir(dir).filePath(name + QLatin1Char('.') + ext));
        if (!err.isEmpty()) errors << err;
    }
    return errors;
}

QPair<double, double> LiveViews::visibleRange() const { return plots_.front()->viewRange(); }

QJsonObject LiveViews::saveState() const {
    QJsonObject o;
    o[QStringLiteral("window_s")] = timeWindow();
    QJsonObject views;
    for (auto* p : plots_) views[p->title()] = p->saveState();
    o[QStringLiteral("views")] = views;
    return o;
}

void LiveViews::restoreState(const QJsonObject& o) {
    if (o.contains(QStringLiteral("window_s"))) setTimeWindow(o.value(QStringLiteral("window_s")).toDouble(30));
    const QJsonObject views = o.value(QStringLiteral("views")).toObject();
    for (auto* p : plots_)
        if (views.contains(p->title())) p->restoreState(views.value(p->title()).toObject());
}

} // namespace sma::gui
