#include "app/gui/calibration/stiffness_tab.h"
#include "app/gui/recording_warnings.h"

#include <QComboBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "app/gui/calibration/calibration_chart.h"
#include "app/gui/calibration/new_params_file.h"
#include "app/gui/calibration/params_picker.h"
#include "app/gui/calibration/status_message.h"
#include "app/gui/calibration/tab_layout.h"
#include "calibration/calibration_input.h"
#include "io/recording_reader.h"
#include "widgets/editors/number_edit.h"

namespace sma::gui {

namespace {
const char* kTableSource = "the stiffness table";
}

StiffnessTab::StiffnessTab(QWidget* parent) : QWidget(parent) {
    unit_ = new QComboBox(this);
    unit_->addItem(tr("mass (g), F = m g"), QStringLiteral("mass_g"));
    unit_->addItem(tr("force (N)"), QStringLiteral("force_N"));
    table_ = new QTableWidget(0, 2, this);
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 8);
    table_->setMinimumHeight(180);
    auto* add = new QPushButton(tr("Add row"), this);
    auto* remove = new QPushButton(tr("Remove row"), this);
    auto* import = new QPushButton(tr("Import CSV…"), this);
    fitButton_ = new QPushButton(tr("Fit"), this);
    fitButton_->setDefault(true);
    result_ = makeResultLabel(this, 5, tr("Type the load and the stretch of each pair (at least 3), then Fit."));
    params_ = new ParamsPicker(false, this);
    apply_ = new QPushButton(tr("Apply to parameter set…"), this);
    apply_->setEnabled(false);
    apply_->setToolTip(tr("writes spring.Ks_N_per_mm into a NEW parameter file, with the fit recorded in it"));
    msg_ = new StatusMessage(this);

    auto* controls = new QWidget(this);
    auto* c = new QVBoxLayout(controls);
    c->setContentsMargins(0, 0, 0, 0);
    auto* form = new QFormLayout;
    form->addRow(tr("Load column"), unit_);
    c->addLayout(form);
    c->addWidget(table_, 1);
    auto* rows = new QHBoxLayout;
    rows->addWidget(add);
    rows->addWidget(remove);
    rows->addWidget(import);
    c->addLayout(rows);
    c->addWidget(fitButton_);
    c->addWidget(result_);
    auto* applyForm = new QFormLayout;
    applyForm->addRow(tr("Parameter set"), params_);
    c->addLayout(applyForm);
    c->addWidget(apply_);
    c->addWidget(msg_);

    fitChart_ = new CalibrationChart(tr("Load and stretch"), tr("F (N)"), tr("δ (mm)"), false, false, this);
    residChart_ = new CalibrationChart(tr("Residuals of the fit"), tr("F (N)"), tr("δ − fit (mm)"), false, false, this);
    placeBesideControls(this, controls, 320, 420, stackPlots(this, fitChart_, residChart_));

    updateHeader();
    for (int i = 0; i < 4; ++i) addRow();
    connect(unit_, &QComboBox::currentIndexChanged, this, [this] {
        updateHeader();
        onEdited();
    });
    connect(table_, &QTableWidget::itemChanged, this, &StiffnessTab::onEdited);
    connect(add, &QPushButton::clicked, this, [this] {
        addRow();
        table_->setCurrentCell(table_->rowCount() - 1, 0);
        table_->editItem(table_->item(table_->rowCount() - 1, 0));
    });
    connect(remove, &QPushButton::clicked, this, [this] {
        int r = table_->currentRow();
        if (r < 0) r = table_->rowCount() - 1;
        if (r >= 0) table_->removeRow(r);
        onEdited();
    });
    onOpenFile(import, this, tr("Force-displacement pairs"), tr("CSV (*.csv);;All files (*)"), &imported_,
               [this](const QString& p) { importCsv(p); });
    connect(fitButton_, &QPushButton::clicked, this, &StiffnessTab::fit);
    connect(apply_, &QPushButton::clicked, this, [this] {
        const QString out = askNewParamsFile(this, params_->spec(), QStringLiteral("stiffness-calibrated.json"));
        if (!out.isEmpty()) applyTo(out);
    });
}

void StiffnessTab::updateHeader() {
    table_->setHorizontalHeaderLabels({unit_->currentData().toString(), QStringLiteral("delta_mm")});
}

void StiffnessTab::addRow(const QString& load, const QString& delta) {
    const bool was = filling_;
    filling_ = true;
    const int r = table_->rowCount();
    table_->insertRow(r);
    table_->setItem(r, 0, new QTableWidgetItem(load));
    table_->setItem(r, 1, new QTableWidgetItem(delta));
    filling_ = was;
}

void StiffnessTab::setPairs(const std::vector<std::pair<double, double>>& pairs, bool massInGrams) {
    filling_ = true;
    unit_->setCurrentIndex(massInGrams ? 0 : 1);
    table_->setRowCount(0);
    for (const auto& [load, delta] : pairs) addRow(ui::NumberEdit::format(load), ui::NumberEdit::format(delta));
    filling_ = false;
    imported_.clear();
    onEdited();
}

bool StiffnessTab::importCsv(const QString& path) {
    try {
        const Recording rec = readRecording(path.toStdString());
        const std::string col(cal::firstPresentColumn(rec, {"mass_g", "force_N"}, "the load of each pair"));
        const auto& load = *rec.column(col);
        const auto& delta = cal::requireColumn(rec, "delta_mm");
        std::vector<std::pair<double, double>> pairs;
        for (std::size_t i = 0; i < rec.rows(); ++i) pairs.emplace_back(load[i], delta[i]);
        setPairs(pairs, col == "mass_g");
        imported_ = path;
        editedSinceImport_ = false;
        msg_->showInfo(withWarnings(tr("%1: %2 pairs imported").arg(path).arg(pairs.size()), rec.warnings));
        return true;
    } catch (const std::exception& e) {
        msg_->showError(QString::fromStdString(e.what()));
        return false;
    }
}

void StiffnessTab::onEdited() {
    if (filling_) return;
    if (!imported_.isEmpty()) editedSinceImport_ = true;
    if (fit_) {
        fit_.reset();
        apply_->setEnabled(false);
        result_->setText(tr("The pairs changed: Fit again."));
    }
}

std::string StiffnessTab::source() const {
    if (imported_.isEmpty()) return kTableSource;
    return imported_.toStdString() + (editedSinceImport_ ? " (edited in the GUI)" : "");
}

bool StiffnessTab::fit() {
    fit_.reset();
    apply_->setEnabled(false);
    const std::string src = source();
    const QString loadName = unit_->currentData().toString();
    try {
        Recording rec;
        rec.source = src;
        rec.columns = {loadName.toStdString(), "delta_mm"};
        rec.data.assign(2, {});
        for (int r = 0; r < table_->rowCount(); ++r) {
            double v[2];
            bool empty[2];
            for (int c = 0; c < 2; ++c) {
                const QString text = table_->item(r, c) ? table_->item(r, c)->text().trimmed() : QString();
                empty[c] = text.isEmpty();
                if (!empty[c] && !ui::NumberEdit::parse(text, v[c]))
                    throw std::invalid_argument(src + ": row " + std::to_string(r + 1) + ", " + rec.columns[c] + ": '" +
                                                text.toStdString() + "' is not a number");
            }
            if (empty[0] && empty[1]) continue;  // a blank row left for later
            if (empty[0] || empty[1])
                throw std::invalid_argument(src + ": row " + std::to_string(r + 1) + ": " + rec.columns[empty[0] ? 0 : 1] +
                                            " is empty");
            rec.data[0].push_back(v[0]);
            rec.data[1].push_back(v[1]);
        }
        fit_ = cal::fitStiffness(cal::stiffnessDataFromRecording(rec));
    } catch (const std::exception& e) {
        msg_->showError(QString::fromStdString(e.what()));
        result_->setText(tr("No fit."));
        fitChart_->clear();
        residChart_->clear();
        return false;
    }
    result_->setText(resultText());
    msg_->showInfo(tr("fitted %1 pairs from %2").arg(fit_->n).arg(QString::fromStdString(src)));
    apply_->setEnabled(true);
    plot();
    return true;
}

QString StiffnessTab::resultText() const {
    if (!fit_) return {};
    const auto& f = *fit_;
    const QString hi = std::isfinite(f.Ks_ci95_high) ? QString::number(f.Ks_ci95_high, 'f', 4) : QStringLiteral("∞");
    return tr("Ks = %1 N/mm   (95 %: %2 … %3)\nR² = %4,  residual sd %5 mm,  n = %6\nF0 = %7 N  (δ0 = %8 mm at F = 0)")
        .arg(f.Ks_N_per_mm, 0, 'f', 4)
        .arg(f.Ks_ci95_low, 0, 'f', 4)
        .arg(hi)
        .arg(f.r2, 0, 'f', 6)
        .arg(f.residualSd_mm, 0, 'f', 4)
        .arg(f.n)
        .arg(f.intercept_N, 0, 'f', 4)
        .arg(f.delta0_mm, 0, 'f', 4);
}

void StiffnessTab::plot() {
    fitChart_->clear();
    residChart_->clear();
    if (!fit_) return;
    const auto& f = *fit_;
    QList<QPointF> pairs, resid;
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < f.n; ++i) {
        const double fitted = f.force_N[i] * f.compliance_mm_per_N + f.delta0_mm;
        pairs << QPointF(f.force_N[i], fitted + f.residuals_mm[i]);
        resid << QPointF(f.force_N[i], f.residuals_mm[i]);
        lo = std::min(lo, f.force_N[i]);
        hi = std::max(hi, f.force_N[i]);
    }
    fitChart_->addLine(tr("fit, Ks %1 N/mm").arg(f.Ks_N_per_mm, 0, 'f', 4),
                       {QPointF(lo, lo * f.compliance_mm_per_N + f.delta0_mm), QPointF(hi, hi * f.compliance_mm_per_N + f.delta0_mm)},
                       ui::colors::blue);
    fitChart_->addPoints(tr("pairs"), pairs, ui::colors::orange);
    fitChart_->rescale();
    residChart_->addLine(QString(), {QPointF(lo, 0), QPointF(hi, 0)}, ui::colors::black, Qt::DashLine);
    residChart_->addPoints(tr("residual"), resid, ui::colors::vermillion);
    residChart_->chart()->legend()->hide();
    residChart_->rescale();
}

QString StiffnessTab::applyTo(const QString& outPath) {
    if (!fit_) {
        msg_->showError(tr("nothing to apply: fit the pairs first"));
        return msg_->text();
    }
    const QString err = writeNewParamsShown(
        msg_, [this] { return cal::applyStiffness(params_->load(), *fit_, source()); }, outPath, params_->spec(),
        tr("written %1 (spring.Ks_N_per_mm = %2 N/mm, fit recorded under \"calibration\")")
            .arg(outPath)
            .arg(fit_->Ks_N_per_mm, 0, 'f', 4));
    if (err.isEmpty()) emit parameterFileWritten(outPath);
    return err;
}

void StiffnessTab::setAppearance(const ui::PlotAppearance& a) {
    fitChart_->setAppearance(a);
    residChart_->setAppearance(a);
}

} // namespace sma::gui
