#include "app/gui/state_views.h"

#include <QDir>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QVBoxLayout>

#include "app/gui/live_data.h"
#include "widgets/plot/phase_diagram_view.h"
#include "widgets/plot/xy_plot.h"

namespace sma::gui {

namespace c = ui::colors;

StateViews::StateViews(LiveData* liveData, QWidget* parent) : QTabWidget(parent) {
    auto* phasePage = new QWidget(this);
    phase_ = new ui::PhaseDiagramView(phasePage);
    phase_->setTrajectory(&liveData->estimates(), ecol::T, ecol::sigma);
    trail_ = new QDoubleSpinBox(phasePage);
    trail_->setRange(1, 3600);
    trail_->setValue(10);
    trail_->setSuffix(tr(" s"));
    trail_->setToolTip(tr("Length of the fading trail (the older path is drawn in grey)"));
    auto* pl = new QVBoxLayout(phasePage);
    pl->setContentsMargins(0, 0, 0, 0);
    auto* row = new QHBoxLayout;
    row->addWidget(new QLabel(tr("Trail"), phasePage));
    row->addWidget(trail_);
    row->addSpacing(12);
    overlap_ = new QLabel(phasePage);
    overlap_->setStyleSheet(QStringLiteral("color: gray"));
    row->addWidget(overlap_, 1);
    pl->addLayout(row);
    pl->addWidget(phase_, 1);
    addTab(phasePage, tr("Phase diagram"));

    deltaVsVoltage_ = new ui::XyPlot(tr("Displacement vs voltage"), tr("V_sma (V)"), tr("δ (mm)"), this);
    // The measured loops are noisy (R, δ): points; the estimates are smooth: lines.
    deltaVsVoltage_->addSeries({tr("measured"), &liveData->measured(), mcol::Vsma, mcol::delta, c::orange, ui::XyStyle::Points});
    deltaVsVoltage_->addSeries({tr("estimated"), &liveData->estimates(), ecol::Vsma, ecol::delta, c::blue});
    deltaVsResistance_ = new ui::XyPlot(tr("Displacement vs resistance"), tr("R (Ω)"), tr("δ (mm)"), this);
    deltaVsResistance_->addSeries({tr("measured"), &liveData->measured(), mcol::R, mcol::delta, c::orange, ui::XyStyle::Points});
    deltaVsResistance_->addSeries({tr("estimated (R predicted)"), &liveData->estimates(), ecol::Rpred, ecol::delta, c::blue});
    auto* loops = new QWidget(this);
    loopWindow_ = new QDoubleSpinBox(loops);
    loopWindow_->setRange(0, 86400);
    loopWindow_->setValue(0);
    loopWindow_->setSpecialValueText(tr("all"));
    loopWindow_->setSuffix(tr(" s"));
    loopWindow_->setToolTip(tr("Show the last N seconds of the loops (0: everything)"));
    auto* ll = new QVBoxLayout(loops);
    ll->setContentsMargins(0, 0, 0, 0);
    auto* lrow = new QHBoxLayout;
    lrow->addWidget(new QLabel(tr("Window"), loops));
    lrow->addWidget(loopWindow_);
    lrow->addStretch();
    ll->addLayout(lrow);
    ll->addWidget(deltaVsVoltage_, 1);
    ll->addWidget(deltaVsResistance_, 1);
    addTab(loops, tr("Hysteresis"));

    connect(trail_, &QDoubleSpinBox::valueChanged, this, [this](double s) {
        phase_->setTrailSeconds(s);
        phase_->refresh();
    });
    connect(loopWindow_, &QDoubleSpinBox::valueChanged, this, [this](double s) {
        deltaVsVoltage_->setWindow(s);
        deltaVsResistance_->setWindow(s);
        refresh();
    });
}

void StateViews::setMaterial(const SmaMaterial& m) {
    phase_->setMaterial(m, 250.0);
    overlap_->setText(phase_->overlapText());
}

void StateViews::setAppearance(const ui::PlotAppearance& a) {
    phase_->setAppearance(a);
    deltaVsVoltage_->setAppearance(a);
    deltaVsResistance_->setAppearance(a);
}

void StateViews::setTimeRange(double t0, double t1) {
    phase_->setTimeRange(t0, t1);
    deltaVsVoltage_->setTimeRange(t0, t1);
    deltaVsResistance_->setTimeRange(t0, t1);
}

void StateViews::followLive() {
    phase_->followLive();
    deltaVsVoltage_->followLive();
    deltaVsResistance_->followLive();
}

void StateViews::refresh() {
    phase_->refresh();
    deltaVsVoltage_->refresh();
    deltaVsResistance_->refresh();
}

QStringList StateViews::exportAll(const QString& dir, const QString& ext) {
    QStringList errors;
    const QString e1 = phase_->exportTo(QDir(dir).filePath(QStringLiteral("phase-diagram.") + ext));
    const QString e2 = deltaVsVoltage_->exportTo(QDir(dir).filePath(QStringLiteral("displacement-vs-voltage.") + ext));
    const QString e3 = deltaVsResistance_->exportTo(QDir(dir).filePath(QStringLiteral("displacement-vs-resistance.") + ext));
    for (const QString& e : {e1, e2, e3})
        if (!e.isEmpty()) errors << e;
    return errors;
}

QJsonObject StateViews::saveState() const {
    QJsonObject o;
    o[QStringLiteral("trail_s")] = trail_->value();
    o[QStringLiteral("loop_window_s")] = loopWindow_->value();
    o[QStringLiteral("tab")] = currentIndex();
    return o;
}

void StateViews::restoreState(const QJsonObject& o) {
    trail_->setValue(o.value(QStringLiteral("trail_s")).toDouble(10));
    loopWindow_->setValue(o.value(QStringLiteral("loop_window_s")).toDouble(0));
    setCurrentIndex(o.value(QStringLiteral("tab")).toInt(0));
}

} // namespace sma::gui
