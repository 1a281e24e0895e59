#include "app/gui/calibration/q_sweep_tab.h"
#include "app/gui/recording_warnings.h"

#include "io/recording_params.h"

#include <QComboBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLegendMarker>
#include <QPushButton>
#include <QScatterSeries>
#include <QSpinBox>
#include <QVBoxLayout>

#include <cmath>
#include <stdexcept>

#include "app/gui/calibration/calibration_chart.h"
#include "app/gui/calibration/params_picker.h"
#include "app/gui/calibration/status_message.h"
#include "app/gui/calibration/tab_layout.h"
#include "app/gui/calibration/system_choice.h"
#include "estimators/estimator.h"
#include "io/recording_reader.h"
#include "widgets/editors/number_edit.h"

namespace sma::gui {

QSweepTab::QSweepTab(QWidget* parent) : CalibrationJobTab(tr("sweep cancelled"), parent) {
    auto* open = new QPushButton(tr("Open recording…"), this);
    file_ = new QLabel(tr("no recording (needs t_s, V_sma_V, R_meas_ohm and delta_meas_mm)"), this);
    file_->setWordWrap(true);
    filter_ = new QComboBox(this);
    for (const auto& n : est::estimatorNames()) filter_->addItem(QString::fromStdString(n));
    filter_->setCurrentText(QStringLiteral("ekf-implicit"));
    filter_->setToolTip(tr("selfsense and openloop do not use q: their curve is flat"));
    params_ = new ParamsPicker(true, this);
    system_ = new SystemChoice(this);
    r_ = new ui::NumberEdit(this);
    r_->setPlaceholderText(tr("recording's noise_R_ohm², else 0.0025"));
    r_->setToolTip(tr("measurement variance r, Ω² (the Noise tab measures it)"));
    qMin_ = new ui::NumberEdit(1e-8, this);
    qMax_ = new ui::NumberEdit(1.0, this);
    perDecade_ = new QSpinBox(this);
    perDecade_->setRange(1, 20);
    perDecade_->setValue(3);
    makeRunControls(tr("Run sweep"), false, 4);
    use_ = new QPushButton(tr("Use the best q in the filter"), this);
    setResultAction(use_);
    msg_ = new StatusMessage(this);

    auto* controls = new QWidget(this);
    QVBoxLayout* c = makeControlsColumn(controls, open, file_);
    auto* form = new QFormLayout;
    form->addRow(tr("Filter"), filter_);
    form->addRow(tr("Parameter set"), params_);
    form->addRow(tr("System"), system_);
    form->addRow(tr("r (Ω²)"), r_);
    auto* grid = new QHBoxLayout;
    grid->addWidget(qMin_);
    grid->addWidget(new QLabel(QStringLiteral("…"), this));
    grid->addWidget(qMax_);
    form->addRow(tr("q from"), grid);
    form->addRow(tr("Points a decade"), perDecade_);
    c->addLayout(form);
    addRunControls(c);
    c->addWidget(summary_);
    c->addWidget(use_);
    c->addWidget(msg_);
    c->addStretch(1);
    chart_ = new CalibrationChart(tr("Displacement RMSE vs process noise"), tr("q"), tr("RMSE (mm)"), true, true, this);
    placeBesideControls(this, controls, 340, 440, chart_);

    onOpenFile(open, this, tr("Recording with measured displacement"), tr("Recordings (*.csv);;All files (*)"), &path_,
               [this](const QString& p) { openRecording(p); });
    connect(use_, &QPushButton::clicked, this, &QSweepTab::useBestQ);
}

void QSweepTab::setFilter(const QString& name) { filter_->setCurrentText(name); }

void QSweepTab::setGrid(double qMin, double qMax, int perDecade) {
    qMin_->setValue(qMin);
    qMax_->setValue(qMax);
    perDecade_->setValue(perDecade);
}

bool QSweepTab::openRecording(const QString& path) {
    if (!readyForNewInput(tr("a %1 is running: cancel it before opening another recording").arg(tr("sweep")))) return false;
    path_ = path;
    file_->setText(path);
    rec_.reset();
    result_.reset();
    chart_->clear();
    try {
        auto rec = std::make_shared<Recording>(readRecording(path.toStdString()));
        showWithWarnings(file_, path, rec->warnings);
        (void)est::estimationInput(*rec);  // fail now, naming the missing column
        if (!rec->column("delta_meas_mm"))
            throw RecordingError(rec->source, 0, 0, 0,
                                 "missing column delta_meas_mm: the sweep scores the filter against the measured displacement");
        rec_ = std::move(rec);
    } catch (const std::exception& e) {
        msg_->showError(QString::fromStdString(e.what()));
        return false;
    }
    msg_->showInfo(tr("%1 samples; choose the filter and Run").arg(rec_->rows()));
    return true;
}

CalibrationJobTab::Job QSweepTab::prepare() {
    if (!rec_) throw std::invalid_argument(tr("open a recording with measured displacement first").toStdString());
    std::string label;
    const MaterialParams p = params_->load(rec_.get(), &label);
    const SystemKind system = system_->system(rec_.get());
    est::EstimatorSettings settings;
    if (!r_->text().trimmed().isEmpty()) {
        if (!r_->isNumber() || !(r_->value() > 0)) throw std::invalid_argument("r: give the measurement variance in ohm^2 (> 0)");
        settings.r = r_->value();
    } else {
        settings.r = measurementVarianceOfRecording(*rec_, settings.r);
    }
    cal::QSweepOptions o;
    o.qMin = qMin_->value();
    o.qMax = qMax_->value();
    o.perDecade = perDecade_->value();
    (void)cal::logGrid(o.qMin, o.qMax, o.perDecade);  // a bad grid fails now
    const std::string filter = filter_->currentText().toStdString();
    (void)est::makeEstimator(filter, p, system, settings);
    auto rec = rec_;
    auto out = std::make_shared<cal::QSweepResult>();
    const std::string source = rec_->source;
    return {[rec, out, filter, p, system, settings, o, source](const cal::CalibrationControl& control) {
                const est::EstimationInput input = est::estimationInput(*rec);
                *out = cal::sweepQ(input, filter, p, system, settings, o, control, source);
            },
            [this, out] {
                result_ = *out;
                showSweep();
            },
            tr("sweeping %1 (params %2, %3, r %4 Ω²)…")
                .arg(filter_->currentText(), QString::fromStdString(label), QString::fromLatin1(toString(system)))
                .arg(settings.r, 0, 'g', 3)};
}

void QSweepTab::clearResult() {
    livePoints_.clear();
    chart_->clear();
    live_ = chart_->addPoints(tr("finished"), {}, ui::colors::blue, 7);
    result_.reset();
}

void QSweepTab::onProgress(const cal::CalibrationProgress& p) {
    if (std::isfinite(p.q) && std::isfinite(p.objective) && live_) {
        livePoints_ << QPointF(p.q, p.objective);
        chart_->setPoints(live_, livePoints_);
        chart_->rescale();
    }
}

void QSweepTab::showSweep() {
    msg_->showInfo(tr("%1 filter runs in %2 s").arg(result_->grid.size()).arg(result_->seconds, 0, 'f', 1));
    use_->setEnabled(!result_->qInsensitive);
    use_->setText(tr("Use q = %1 in the filter").arg(result_->best_q, 0, 'g', 3));
    plot();
}

QString QSweepTab::resultText() const {
    if (!result_) return {};
    const auto& r = *result_;
    QString s = tr("best q = %1, RMSE %2 mm\n(thesis formula, slip 14: %3 mm)")
                    .arg(r.best_q, 0, 'g', 3)
                    .arg(r.best_rmse_mm, 0, 'f', 5)
                    .arg(r.grid[r.bestIndex].rmse_thesis_mm, 0, 'f', 5);
    int diverged = 0;
    for (const auto& g : r.grid) diverged += g.diverged;
    if (diverged) s += tr("\n%1 of %2 runs diverged (not picked)").arg(diverged).arg(r.grid.size());
    if (r.qInsensitive) s += tr("\nthe RMSE does not depend on q: %1 does not use q").arg(QString::fromStdString(r.filter));
    return s;
}

void QSweepTab::plot() {
    chart_->clear();
    live_ = nullptr;
    if (!result_) return;
    QList<QPointF> line;
    for (const auto& g : result_->grid) {
        if (g.diverged) continue;
        line << QPointF(g.q, g.rmse_mm);
    }
    chart_->addLine(QString::fromStdString(result_->filter), line, ui::colors::blue);
    chart_->addPoints(QString(), line, ui::colors::blue, 6);
    chart_->addPoints(tr("best q %1").arg(result_->best_q, 0, 'g', 3), {QPointF(result_->best_q, result_->best_rmse_mm)},
                      ui::colors::vermillion, 13);
    const auto markers = chart_->chart()->legend()->markers();
    if (markers.size() >= 2) markers[1]->setVisible(false);
    chart_->rescale();
}

void QSweepTab::useBestQ() {
    if (!result_) return;
    emit processNoiseChosen(result_->best_q);
    msg_->showInfo(tr("filter process noise q set to %1").arg(result_->best_q, 0, 'g', 3));
}

void QSweepTab::setAppearance(const ui::PlotAppearance& a) { chart_->setAppearance(a); }

} // namespace sma::gui
