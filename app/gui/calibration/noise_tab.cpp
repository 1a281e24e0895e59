#include "app/gui/calibration/noise_tab.h"
#include "app/gui/recording_warnings.h"

#include <QComboBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "app/gui/calibration/calibration_chart.h"
#include "app/gui/calibration/status_message.h"
#include "app/gui/calibration/tab_layout.h"
#include "io/recording_reader.h"
#include "widgets/editors/number_edit.h"

namespace sma::gui {

NoiseTab::NoiseTab(QWidget* parent) : QWidget(parent) {
    auto* open = new QPushButton(tr("Open recording…"), this);
    file_ = new QLabel(tr("no recording (a known resistor in place of the wire, constant voltage)"), this);
    file_->setWordWrap(true);
    nominal_ = new ui::NumberEdit(20.0, this);
    nominal_->setToolTip(tr("the resistor's known value (the thesis: R1 = 20 Ω)"));
    channel_ = new QComboBox(this);
    channel_->addItem(tr("auto (R_meas_ohm if present)"), int(cal::NoiseChannel::Auto));
    channel_->addItem(tr("R_meas_ohm column"), int(cal::NoiseChannel::ResistanceColumn));
    channel_->addItem(tr("voltages, Eq. 4.2"), int(cal::NoiseChannel::Voltages));
    r0_ = new ui::NumberEdit(5.0, this);
    r0_->setToolTip(tr("the divider's reference resistor R0 (voltages channel)"));
    bins_ = new QSpinBox(this);
    bins_->setRange(1, 200);
    bins_->setValue(20);
    calc_ = new QPushButton(tr("Calculate"), this);
    summary_ = makeResultLabel(this, 5);
    use_ = new QPushButton(tr("Use as filter r"), this);
    use_->setEnabled(false);
    use_->setToolTip(tr("sets the filter's measurement variance r to the variance found here"));
    msg_ = new StatusMessage(this);

    auto* controls = new QWidget(this);
    QVBoxLayout* c = makeControlsColumn(controls, open, file_);
    auto* form = new QFormLayout;
    form->addRow(tr("Nominal (Ω)"), nominal_);
    form->addRow(tr("Resistance from"), channel_);
    form->addRow(tr("R0 (Ω)"), r0_);
    form->addRow(tr("Histogram bins"), bins_);
    c->addLayout(form);
    c->addWidget(calc_);
    c->addWidget(summary_);
    c->addWidget(use_);
    c->addWidget(msg_);
    c->addStretch(1);
    chart_ = new CalibrationChart(tr("Measured resistance"), tr("R (Ω)"), tr("samples"), false, false, this);
    chart_->setYMinimum(0.0);
    placeBesideControls(this, controls, 320, 420, chart_);

    onOpenFile(open, this, tr("Noise recording"), tr("Recordings (*.csv);;All files (*)"), &path_,
               [this](const QString& p) { openRecording(p); });
    connect(calc_, &QPushButton::clicked, this, &NoiseTab::calculate);
    connect(use_, &QPushButton::clicked, this, &NoiseTab::useAsFilterR);
}

void NoiseTab::setNominal(double ohm) { nominal_->setValue(ohm); }

bool NoiseTab::openRecording(const QString& path) {
    path_ = path;
    file_->setText(path);
    rec_.reset();
    result_.reset();
    use_->setEnabled(false);
    summary_->clear();
    chart_->clear();
    try {
        rec_ = readRecording(path.toStdString());
        showWithWarnings(file_, path, rec_->warnings);
    } catch (const std::exception& e) {
        msg_->showError(QString::fromStdString(e.what()));
        return false;
    }
    return calculate();
}

bool NoiseTab::calculate() {
    result_.reset();
    use_->setEnabled(false);
    if (!rec_) {
        msg_->showError(tr("open a recording first"));
        return false;
    }
    try {
        if (!nominal_->isNumber() || !(nominal_->value() > 0))
            throw std::invalid_argument("nominal resistance: give the resistor's value in ohm (> 0)");
        if (!r0_->isNumber() || !(r0_->value() > 0)) throw std::invalid_argument("R0: give the divider's resistor in ohm (> 0)");
        const auto channel = static_cast<cal::NoiseChannel>(channel_->currentData().toInt());
        result_ = cal::calibrateNoise(cal::noiseDataFromRecording(*rec_, channel, r0_->value()), nominal_->value(),
                                      bins_->value());
    } catch (const std::exception& e) {
        msg_->showError(QString::fromStdString(e.what()));
        summary_->clear();
        chart_->clear();
        return false;
    }
    summary_->setText(resultText());
    msg_->showInfo(tr("%1 samples of %2").arg(result_->n).arg(QString::fromStdString(result_->channel)) +
                   (result_->skipped ? tr(", %1 without a value skipped").arg(result_->skipped) : QString()));
    use_->setEnabled(true);
    use_->setText(tr("Use r = %1 Ω² in the filter").arg(result_->r_ohm2, 0, 'g', 4));
    plot();
    return true;
}

QString NoiseTab::resultText() const {
    if (!result_) return {};
    const auto& c = *result_;
    return tr("bias = %1 Ω  (± %2; mean %3 Ω)\nvariance = %4 Ω²  (sd %5 Ω, ± %6 %)\nn = %7, range %8 … %9 Ω\n"
              "The bias is systematic: correct it as an offset.")
        .arg(c.bias_ohm, 0, 'f', 5)
        .arg(c.bias_se_ohm, 0, 'f', 5)
        .arg(c.mean_ohm, 0, 'f', 5)
        .arg(c.variance_ohm2, 0, 'g', 4)
        .arg(c.sd_ohm, 0, 'f', 5)
        .arg(100 * c.variance_rel_se, 0, 'f', 1)
        .arg(c.n)
        .arg(c.min_ohm, 0, 'f', 4)
        .arg(c.max_ohm, 0, 'f', 4);
}

void NoiseTab::useAsFilterR() {
    if (!result_) return;
    emit measurementVarianceChosen(result_->r_ohm2);
    msg_->showInfo(tr("filter measurement variance r set to %1 Ω²").arg(result_->r_ohm2, 0, 'g', 4));
}

void NoiseTab::plot() {
    chart_->clear();
    if (!result_) return;
    const auto& h = result_->histogram;
    chart_->addHistogram(tr("samples per bin"), h.low_ohm, h.binWidth_ohm, h.counts, ui::colors::skyBlue);
    std::size_t most = 1;
    for (auto k : h.counts) most = std::max(most, k);
    const double top = double(most);
    chart_->addLine(tr("mean %1 Ω").arg(result_->mean_ohm, 0, 'f', 4),
                    {QPointF(result_->mean_ohm, 0), QPointF(result_->mean_ohm, top)}, ui::colors::blue);
    // The nominal value only when it is near the data (a large bias would squeeze the histogram).
    const double span = std::max(result_->max_ohm - result_->min_ohm, 1e-9);
    if (std::abs(result_->bias_ohm) < 2 * span)
        chart_->addLine(tr("nominal %1 Ω").arg(result_->nominal_ohm, 0, 'f', 4),
                        {QPointF(result_->nominal_ohm, 0), QPointF(result_->nominal_ohm, top)}, ui::colors::vermillion,
                        Qt::DashLine);
    chart_->rescale();
}

void NoiseTab::setAppearance(const ui::PlotAppearance& a) { chart_->setAppearance(a); }

} // namespace sma::gui
