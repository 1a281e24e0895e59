#include "app/gui/calibration/beam_modulus_tab.h"
#include "app/gui/recording_warnings.h"

#include <QAbstractAxis>
#include <QCheckBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

#include <cmath>

#include "app/gui/calibration/calibration_chart.h"
#include "app/gui/calibration/new_params_file.h"
#include "app/gui/calibration/params_picker.h"
#include "app/gui/calibration/status_message.h"
#include "app/gui/calibration/tab_layout.h"
#include "io/recording_reader.h"
#include "widgets/editors/number_edit.h"

namespace sma::gui {

BeamModulusTab::BeamModulusTab(QWidget* parent) : QWidget(parent) {
    auto* open = new QPushButton(tr("Open tensile test…"), this);
    file_ = new QLabel(tr("no file (columns strain or strain_pct, and stress_MPa)"), this);
    file_->setWordWrap(true);
    useRange_ = new QCheckBox(tr("Fit only the strain range"), this);
    lo_ = new ui::NumberEdit(this);
    hi_ = new ui::NumberEdit(this);
    lo_->setPlaceholderText(tr("from"));
    hi_->setPlaceholderText(tr("to"));
    lo_->setEnabled(false);
    hi_->setEnabled(false);
    useRange_->setToolTip(tr("in the units of the file's strain column; unchecked: the linear range is detected"));
    params_ = new ParamsPicker(false, this);
    params_->setToolTip(tr("the beam geometry (width, thickness) for EI, and the set Apply starts from"));
    fitButton_ = new QPushButton(tr("Fit"), this);
    result_ = makeResultLabel(this, 5);
    apply_ = new QPushButton(tr("Apply to parameter set…"), this);
    apply_->setEnabled(false);
    apply_->setToolTip(tr("writes beam.E_MPa and beam.EI_Nmm2 into a NEW parameter file, with the fit recorded in it"));
    msg_ = new StatusMessage(this);

    auto* controls = new QWidget(this);
    QVBoxLayout* c = makeControlsColumn(controls, open, file_);
    c->addWidget(useRange_);
    auto* range = new QHBoxLayout;
    range->addWidget(lo_);
    range->addWidget(new QLabel(QStringLiteral("…"), this));
    range->addWidget(hi_);
    c->addLayout(range);
    auto* form = new QFormLayout;
    form->addRow(tr("Parameter set"), params_);
    c->addLayout(form);
    c->addWidget(fitButton_);
    c->addWidget(result_);
    c->addWidget(apply_);
    c->addWidget(msg_);
    c->addStretch(1);
    chart_ = new CalibrationChart(tr("Tensile test"), tr("strain"), tr("σ (MPa)"), false, false, this);
    placeBesideControls(this, controls, 320, 420, chart_);

    onOpenFile(open, this, tr("Tensile test"), tr("CSV (*.csv);;All files (*)"), &path_,
               [this](const QString& p) { openTensile(p); });
    connect(useRange_, &QCheckBox::toggled, this, [this](bool on) {
        lo_->setEnabled(on);
        hi_->setEnabled(on);
    });
    connect(fitButton_, &QPushButton::clicked, this, &BeamModulusTab::fit);
    connect(apply_, &QPushButton::clicked, this, [this] {
        const QString out = askNewParamsFile(this, params_->spec(), QStringLiteral("beam-modulus-calibrated.json"));
        if (!out.isEmpty()) applyTo(out);
    });
}

bool BeamModulusTab::openTensile(const QString& path) {
    path_ = path;
    file_->setText(path);
    data_.reset();
    fit_.reset();
    apply_->setEnabled(false);
    chart_->clear();
    try {
        const Recording rec = readRecording(path.toStdString());
        showWithWarnings(file_, path, rec.warnings);
        data_ = cal::tensileDataFromRecording(rec);
    } catch (const std::exception& e) {
        msg_->showError(QString::fromStdString(e.what()));
        result_->clear();
        return false;
    }
    chart_->chart()->axes(Qt::Horizontal).front()->setTitleText(data_->percentInFile ? tr("strain (%)") : tr("strain (mm/mm)"));
    return fit();
}

void BeamModulusTab::setRange(std::optional<std::pair<double, double>> range) {
    useRange_->setChecked(range.has_value());
    if (range) {
        lo_->setValue(range->first);
        hi_->setValue(range->second);
    }
}

bool BeamModulusTab::fit() {
    fit_.reset();
    apply_->setEnabled(false);
    if (!data_) {
        msg_->showError(tr("open a tensile test first"));
        return false;
    }
    try {
        cal::BeamModulusOptions o;
        if (useRange_->isChecked()) {
            const double s = data_->percentInFile ? 0.01 : 1.0;
            if (!lo_->isNumber() || !hi_->isNumber() || !(lo_->value() < hi_->value()))
                throw std::invalid_argument("strain range: give two numbers, from < to (in the file's strain units)");
            o.strainRange = std::pair{lo_->value() * s, hi_->value() * s};
        }
        const MaterialParams p = params_->load();
        fit_ = cal::fitBeamModulus(*data_, p.beam.geometry, o);
    } catch (const std::exception& e) {
        msg_->showError(QString::fromStdString(e.what()));
        result_->clear();
        plot();
        return false;
    }
    result_->setText(resultText());
    msg_->showInfo(tr("fitted %1").arg(path_));
    apply_->setEnabled(true);
    plot();
    return true;
}

QString BeamModulusTab::resultText() const {
    if (!fit_) return {};
    const auto& f = *fit_;
    const double s = data_ && data_->percentInFile ? 100.0 : 1.0;
    return tr("E = %1 MPa   (95 %: %2 … %3)\nEI = %4 N mm²  (b %5 mm, h %6 mm)\nrange %7 … %8 %9, %10 points, data rows %11–%12 (%13)\nR² = %14")
        .arg(f.E_MPa, 0, 'f', 1)
        .arg(f.E_ci95_low, 0, 'f', 1)
        .arg(f.E_ci95_high, 0, 'f', 1)
        .arg(f.EI_Nmm2, 0, 'f', 2)
        .arg(f.width_mm)
        .arg(f.thickness_mm)
        .arg(f.strainLow * s, 0, 'g', 4)
        .arg(f.strainHigh * s, 0, 'g', 4)
        .arg(s == 100.0 ? QStringLiteral("%") : QStringLiteral("mm/mm"))
        .arg(f.n)
        .arg(f.first + 1)
        .arg(f.last + 1)
        .arg(f.detected ? tr("detected") : tr("given"))
        .arg(f.r2, 0, 'f', 6);
}

void BeamModulusTab::plot() {
    chart_->clear();
    if (!data_) return;
    const double s = data_->percentInFile ? 100.0 : 1.0;
    QList<QPointF> all;
    for (std::size_t i = 0; i < data_->strain.size(); ++i) all << QPointF(data_->strain[i] * s, data_->stress_MPa[i]);
    chart_->addLine(tr("stress–strain"), all, ui::colors::black);
    if (fit_) {
        QList<QPointF> range;
        for (std::size_t i = fit_->first; i <= fit_->last && i < data_->strain.size(); ++i) range << all[qsizetype(i)];
        chart_->addPoints(tr("linear range"), range, ui::colors::orange, 6);
        // The fitted line over the range and a little beyond, so the departure shows.
        const double span = fit_->strainHigh - fit_->strainLow;
        const double a = std::max(0.0, fit_->strainLow - 0.15 * span), b = fit_->strainHigh + 0.15 * span;
        chart_->addLine(tr("E = %1 MPa").arg(fit_->E_MPa, 0, 'f', 0),
                        {QPointF(a * s, fit_->intercept_MPa + fit_->E_MPa * a),
                         QPointF(b * s, fit_->intercept_MPa + fit_->E_MPa * b)},
                        ui::colors::blue, Qt::DashLine);
    }
    chart_->rescale();
}

QString BeamModulusTab::applyTo(const QString& outPath) {
    if (!fit_) {
        msg_->showError(tr("nothing to apply: fit a tensile test first"));
        return msg_->text();
    }
    const QString err = writeNewParamsShown(
        msg_, [this] { return cal::applyBeamModulus(params_->load(), *fit_, path_.toStdString()); }, outPath, params_->spec(),
        tr("written %1 (beam.E_MPa, beam.EI_Nmm2; fit recorded under \"calibration\")").arg(outPath));
    if (err.isEmpty()) emit parameterFileWritten(outPath);
    return err;
}

void BeamModulusTab::setAppearance(const ui::PlotAppearance& a) { chart_->setAppearance(a); }

} // namespace sma::gui
