#include "widgets/plot/phase_diagram_view.h"

#include <QAreaSeries>
#include <QLegendMarker>
#include <QLineSeries>
#include <QScatterSeries>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

#include "model/phase_diagram.h"
#include "widgets/plot/chart_export.h"
#include "widgets/plot/chart_style.h"

namespace sma::ui {

namespace {
constexpr int kMaxHistoryPoints = 2000;
constexpr int kMaxTrailPoints = 200; // per segment

QLineSeries* makeLine(QChart* c, QValueAxis* x, QValueAxis* y, const QString& name) {
    auto* s = new QLineSeries;
    s->setName(name);
    s->setUseOpenGL(false);
    c->addSeries(s);
    s->attachAxis(x);
    s->attachAxis(y);
    return s;
}

void hideFromLegend(QChart* c, QAbstractSeries* s) {
    for (QLegendMarker* m : c->legend()->markers(s)) m->setVisible(false);
}
} // namespace

PhaseDiagramView::PhaseDiagramView(QWidget* parent)
    : QChartView(new QChart, parent), x_(new QValueAxis), y_(new QValueAxis) {
    prepareChartView(this);
    QChart* c = chart();
    c->setTitle(tr("Phase diagram"));
    x_->setTitleText(tr("T (°C)"));
    y_->setTitleText(tr("σ (MPa)"));
    c->addAxis(x_, Qt::AlignBottom);
    c->addAxis(y_, Qt::AlignLeft);

    fwdUp_ = new QLineSeries(this);
    fwdDn_ = new QLineSeries(this);
    revUp_ = new QLineSeries(this);
    revDn_ = new QLineSeries(this);
    forward_ = new QAreaSeries(fwdUp_, fwdDn_);
    forward_->setName(tr("A→M"));
    reverse_ = new QAreaSeries(revUp_, revDn_);
    reverse_->setName(tr("M→A"));
    for (QAreaSeries* a : {forward_, reverse_}) {
        a->setUseOpenGL(false);
        c->addSeries(a);
        a->attachAxis(x_);
        a->attachAxis(y_);
    }
    const char* names[4] = {"Mf", "Ms", "As", "Af"};
    for (int i = 0; i < 4; ++i) lines_[i] = makeLine(c, x_, y_, QString::fromLatin1(names[i]));
    history_ = makeLine(c, x_, y_, tr("path"));
    hideFromLegend(c, history_);
    for (int k = 0; k < kTrailSegments; ++k) {
        trail_.push_back(makeLine(c, x_, y_, QString()));
        hideFromLegend(c, trail_.back());
    }
    current_ = new QScatterSeries;
    current_->setName(tr("now"));
    current_->setUseOpenGL(false);
    current_->setMarkerSize(11);
    c->addSeries(current_);
    current_->attachAxis(x_);
    current_->attachAxis(y_);
    hideFromLegend(c, current_);
    c->legend()->setAlignment(Qt::AlignBottom);
    setAppearance(look_);
}

void PhaseDiagramView::setMaterial(const SmaMaterial& m, double sigmaMax_MPa) {
    m_ = m;
    haveMaterial_ = m.CM > 0 && m.CA > 0;
    sigmaMax_ = sigmaMax_MPa > 0 ? sigmaMax_MPa : 300.0;
    buildStrips();
    dirty_ = true;
    refresh();
}

void PhaseDiagramView::buildStrips() {
    if (!haveMaterial_) return;
    const double S = sigmaMax_;
    // A strip between the lines through T = a and T = b (a < b) at zero stress with slope
    // C, clipped to 0 <= sigma <= S, as the area between two polylines over T.
    auto strip = [S](double a, double b, double C, QLineSeries* up, QLineSeries* dn) {
        up->replace({QPointF(a, 0), QPointF(a + S / C, S), QPointF(b + S / C, S)});
        dn->replace({QPointF(a, 0), QPointF(b, 0), QPointF(b + S / C, S)});
    };
    strip(m_.Mf, m_.Ms, m_.CM, fwdUp_, fwdDn_);
    strip(m_.As, m_.Af, m_.CA, revUp_, revDn_);
    const double T0[4] = {m_.Mf, m_.Ms, m_.As, m_.Af};
    const double C[4] = {m_.CM, m_.CM, m_.CA, m_.CA};
    for (int i = 0; i < 4; ++i) lines_[i]->replace({QPointF(T0[i], 0), QPointF(T0[i] + S / C[i], S)});

    PhaseDiagram d(m_);
    const auto ov = d.overlapStressRange(S);
    overlapped_ = ov.has_value();
    overlapText_ = ov ? tr("strips overlap for σ %1–%2 MPa").arg(ov->first, 0, 'f', 0).arg(ov->second, 0, 'f', 0)
                      : tr("strips separated");
    chart()->setToolTip(overlapText_);
    const double lo = std::min(m_.Mf, m_.As) - 15.0;
    const double hi = std::max(m_.Af + S / m_.CA, m_.Ms + S / m_.CM) + 5.0;
    x0_ = std::floor(lo / 10) * 10;
    x1_ = std::ceil(hi / 10) * 10;
    setNiceRange(x_, x0_, x1_, 5);
    setNiceRange(y_, 0, S, 5);
}

void PhaseDiagramView::fitTrajectory(const QList<QPointF>& pts, double& x0, double& x1, double& y1) const {
    // Grow the material's window to hold the trail (not the old path: one wild estimate
    // long ago must not keep the diagram squeezed), within sane physical bounds.
    for (const QPointF& p : pts) {
        if (p.x() < -50 || p.x() > 400 || p.y() < 0 || p.y() > 2000) continue;
        x0 = std::min(x0, std::floor((p.x() - 5) / 10) * 10);
        x1 = std::max(x1, std::ceil((p.x() + 5) / 10) * 10);
        y1 = std::max(y1, std::ceil(p.y() * 1.1 / 50) * 50);
    }
}

void PhaseDiagramView::setTrajectory(const SampleTable* table, int Tcolumn, int sigmaColumn) {
    table_ = table;
    Tc_ = Tcolumn;
    Sc_ = sigmaColumn;
    dirty_ = true;
}

void PhaseDiagramView::setTrailSeconds(double s) {
    trail_s_ = s > 0 && std::isfinite(s) ? s : 10.0;
    dirty_ = true;
}

void PhaseDiagramView::followLive() {
    live_ = true;
    dirty_ = true;
}

void PhaseDiagramView::setTimeRange(double t0, double t1) {
    live_ = false;
    r0_ = std::min(t0, t1);
    r1_ = std::max(t0, t1);
    dirty_ = true;
    refresh();
}

void PhaseDiagramView::setAppearance(const PlotAppearance& a) {
    look_ = a;
    styleChart(chart(), a);
    applyRenderHints(this, a);
    applyPens();
    dirty_ = true;
}

void PhaseDiagramView::applyPens() {
    const bool dk = look_.dark;
    QColor fwd = seriesColor(colors::blue, dk), rev = seriesColor(colors::vermillion, dk);
    QColor f = fwd, r = rev;
    f.setAlpha(55);
    r.setAlpha(55);
    forward_->setBrush(f);
    forward_->setPen(Qt::NoPen);
    reverse_->setBrush(r);
    reverse_->setPen(Qt::NoPen);
    const double w = look_.lineWidth;
    lines_[0]->setPen(QPen(fwd, w, Qt::DashLine));
    lines_[1]->setPen(QPen(fwd, w, Qt::SolidLine));
    lines_[2]->setPen(QPen(rev, w, Qt::SolidLine));
    lines_[3]->setPen(QPen(rev, w, Qt::DashLine));
    history_->setPen(QPen(dk ? QColor(120, 120, 120) : QColor(170, 170, 170), std::max(1.0, w * 0.7)));
    for (int k = 0; k < kTrailSegments; ++k) {
        const double u = (k + 1.0) / kTrailSegments;
        QColor c = timeColor(u);
        c.setAlphaF(0.25 + 0.75 * u); // the trail fades with age
        trail_[std::size_t(k)]->setPen(QPen(c, w * (1.0 + u)));
    }
    current_->setColor(seriesColor(colors::vermillion, dk));
    current_->setBorderColor(dk ? Qt::white : Qt::black);
}

void PhaseDiagramView::refresh() {
    if (!table_ || Tc_ < 0 || Sc_ < 0) return;
    if (!isVisible() && !dirty_) return; // a hidden tab draws when it is shown
    if (!dirty_ && table_->version() == lastVersion_ && live_) return;
    dirty_ = false;
    lastVersion_ = table_->version();
    points_ = 0;
    if (table_->empty()) {
        history_->clear();
        for (auto* s : trail_) s->clear();
        current_->clear();
        return;
    }
    const double tEnd = live_ ? table_->lastTime() : r1_;
    const double tStart = live_ ? table_->firstTime() : r0_;
    const double trailStart = std::max(tStart, tEnd - trail_s_);
    auto collect = [&](double a, double b, int maxPts) {
        QList<QPointF> pts;
        const std::size_t i0 = table_->lowerBound(a), i1 = table_->lowerBound(std::nextafter(b, INFINITY));
        if (i1 <= i0) return pts;
        const std::size_t stride = std::max<std::size_t>(1, (i1 - i0) / std::size_t(maxPts));
        for (std::size_t i = i0; i < i1; i += stride) {
            const float T = table_->value(i, Tc_), s = table_->value(i, Sc_);
            if (std::isfinite(T) && std::isfinite(s)) pts.append(QPointF(T, s));
        }
        const float T = table_->value(i1 - 1, Tc_), s = table_->value(i1 - 1, Sc_);
        if ((i1 - 1 - i0) % stride != 0 && std::isfinite(T) && std::isfinite(s)) pts.append(QPointF(T, s));
        return pts;
    };
    QList<QPointF> hist = collect(tStart, trailStart, kMaxHistoryPoints);
    points_ += hist.size();
    double x0 = x0_, x1 = x1_, y1 = sigmaMax_;
    history_->replace(hist);
    const double seg = (tEnd - trailStart) / kTrailSegments;
    for (int k = 0; k < kTrailSegments; ++k) {
        // Segments share their end points so the trail is continuous.
        QList<QPointF> pts = seg > 0 ? collect(trailStart + k * seg, trailStart + (k + 1) * seg, kMaxTrailPoints)
                                     : QList<QPointF>{};
        if (k > 0 && seg > 0 && !pts.isEmpty()) {
            const std::size_t j = table_->lowerBound(trailStart + k * seg);
            if (j > 0) {
                const float T = table_->value(j - 1, Tc_), s = table_->value(j - 1, Sc_);
                if (std::isfinite(T) && std::isfinite(s)) pts.prepend(QPointF(T, s));
            }
        }
        fitTrajectory(pts, x0, x1, y1);
        points_ += pts.size();
        trail_[std::size_t(k)]->replace(pts);
    }
    if (x0 != x_->min() || x1 != x_->max()) setNiceRange(x_, x0, x1, 5);
    if (y1 != y_->max()) setNiceRange(y_, 0, y1, 5);
    const std::size_t now = std::min(table_->size() - 1, table_->nearest(tEnd));
    const float T = table_->value(now, Tc_), s = table_->value(now, Sc_);
    if (std::isfinite(T) && std::isfinite(s)) current_->replace({QPointF(T, s)});
    else current_->clear();
    points_ += current_->count();
}

QString PhaseDiagramView::exportTo(const QString& path) {
    dirty_ = true;
    refresh();
    return exportWidget(this, path, chart()->title());
}

} // namespace sma::ui
