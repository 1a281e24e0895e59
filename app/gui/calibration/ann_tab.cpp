#include "app/gui/calibration/ann_tab.h"

#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QLabel>
#include <QLineSeries>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <cmath>
#include <stdexcept>

#include "app/gui/calibration/calibration_chart.h"
#include "app/gui/calibration/params_picker.h"
#include "app/gui/calibration/status_message.h"
#include "app/gui/calibration/system_choice.h"
#include "app/gui/calibration/tab_layout.h"
#include "app/gui/calibration/recording_batch.h"
#include "app/gui/recording_warnings.h"
#include "estimators/ann_estimator.h"
#include "io/recording_reader.h"

namespace sma::gui {

AnnTab::AnnTab(QWidget* parent) : CalibrationJobTab(tr("training cancelled: nothing was written"), parent) {
    auto* open = new QPushButton(tr("Open recordings…"), this);
    files_ = new QLabel(tr("no recording (needs t_s, V_sma_V, R_meas_ohm and delta_meas_mm)"), this);
    files_->setWordWrap(true);
    kind_ = new QComboBox(this);
    kind_->addItem(tr("ANN-I: base filter's T, dT/dt, δ (6.3.2, Fig. 6.3c)"), int(est::AnnKind::Ekf));
    kind_->addItem(tr("ANN-II: V, dV/dt, R (Fig. 6.3d)"), int(est::AnnKind::Direct));
    base_ = new QComboBox(this);
    for (const auto& n : est::estimatorNames()) base_->addItem(QString::fromStdString(n), QString::fromStdString(n));
    base_->setCurrentIndex(base_->findData(QStringLiteral("ekf-explicit")));
    seed_ = new QSpinBox(this);
    seed_->setRange(0, 1000000);
    seed_->setValue(1);
    seed_->setToolTip(tr("seed of the data division and the initial weights: the same seed gives the same net"));
    params_ = new ParamsPicker(true, this);
    system_ = new SystemChoice(this);
    makeRunControls(tr("Train"), true, 5);
    save_ = new QPushButton(tr("Save and use as filter…"), this);
    setResultAction(save_);
    save_->setToolTip(tr("writes the net as JSON and offers it as the filter ann:<file> for runs and offline analysis"));
    auto* useSavedButton = new QPushButton(tr("Use a saved net…"), this);
    msg_ = new StatusMessage(this);

    auto* controls = new QWidget(this);
    QVBoxLayout* c = makeControlsColumn(controls, open, files_);
    auto* form = new QFormLayout;
    form->addRow(tr("Network"), kind_);
    form->addRow(tr("Base filter"), base_);
    form->addRow(tr("Parameter set"), params_);
    form->addRow(tr("System"), system_);
    form->addRow(tr("Seed"), seed_);
    c->addLayout(form);
    addRunControls(c);
    c->addWidget(summary_);
    c->addWidget(save_);
    c->addWidget(useSavedButton);
    c->addWidget(msg_);
    c->addStretch(1);

    curve_ = new CalibrationChart(tr("Validation curve"), tr("epoch"), tr("RMSE (mm)"), false, true, this);
    overlay_ = new CalibrationChart(tr("Displacement (first recording)"), tr("t (s)"), tr("δ (mm)"), false, false, this);
    placeBesideControls(this, controls, 360, 460, stackPlots(this, curve_, overlay_));

    connect(kind_, &QComboBox::currentIndexChanged, this,
            [this] { base_->setEnabled(est::AnnKind(kind_->currentData().toInt()) == est::AnnKind::Ekf); });
    connect(open, &QPushButton::clicked, this, [this] {
        const QString dir = paths_.isEmpty() ? QString() : QFileInfo(paths_.front()).absolutePath();
        const QStringList files = QFileDialog::getOpenFileNames(this, tr("Recordings with the laser"), dir,
                                                                tr("Recordings (*.csv);;All files (*)"));
        if (!files.isEmpty()) openRecordings(files);
    });
    connect(save_, &QPushButton::clicked, this, [this] {
        const QString out = QFileDialog::getSaveFileName(this, tr("Save the network"), QStringLiteral("net.json"),
                                                         tr("Networks (*.json)"));
        if (!out.isEmpty()) saveTo(out);
    });
    connect(useSavedButton, &QPushButton::clicked, this, [this] {
        const QString in = QFileDialog::getOpenFileName(this, tr("A network written by calibrate ann"), QString(),
                                                        tr("Networks (*.json);;All files (*)"));
        if (!in.isEmpty()) useSaved(in);
    });
}

void AnnTab::setKind(est::AnnKind k) { kind_->setCurrentIndex(kind_->findData(int(k))); }

void AnnTab::setBaseFilter(const QString& name) {
    const int i = base_->findData(name);
    if (i >= 0) base_->setCurrentIndex(i);
}

bool AnnTab::openRecordings(const QStringList& paths) {
    if (!readyForNewInput(tr("a training is running: cancel it before opening other recordings"))) return false;
    inputs_.reset();
    result_.reset();
    curve_->clear();
    overlay_->clear();
    paths_ = paths;
    inputs_ = openRecordingBatch<cal::AnnTrainingInput>(paths, files_, msg_, recMeta_,
                                                        [](Recording& rec) { return cal::annTrainingInput(rec); });
    if (!inputs_) return false;
    const auto& first = inputs_->front();
    overlay_->addLine(tr("laser"), decimatedPoints(first.input.t, first.laser), ui::colors::orange);
    overlay_->rescale();
    msg_->showInfo(tr("%n recording(s); choose the network and Train", nullptr, int(inputs_->size())));
    return true;
}

namespace {
// The net (and its base filter) over the first recording, for the overlay.
void applyToFirst(const cal::AnnTrainingInput& in, const cal::AnnTrainingOptions& o, const est::AnnNetwork& net,
                  std::vector<double>& t, std::vector<double>& base, std::vector<double>& out) {
    std::unique_ptr<est::Estimator> b;
    if (net.kind == est::AnnKind::Ekf) b = est::makeEstimator(net.baseFilter, o.params, o.system, o.settings);
    est::AnnEstimator e(net, std::move(b), "ann");
    e.reset();
    for (std::size_t k = 0; k < in.input.t.size(); ++k) {
        est::Sample s{in.input.t[k], in.input.V[k], in.input.R[k]};
        if (!in.Rvar.empty()) s.R_var_ohm2 = in.Rvar[k];
        const est::Estimate& x = e.step(s);
        t.push_back(s.t_s);
        out.push_back(x.delta_mm);
    }
    if (net.kind != est::AnnKind::Ekf) return;
    auto f = est::makeEstimator(net.baseFilter, o.params, o.system, o.settings);
    for (std::size_t k = 0; k < in.input.t.size(); ++k) base.push_back(f->step({in.input.t[k], in.input.V[k], in.input.R[k]}).delta_mm);
}
} // namespace

CalibrationJobTab::Job AnnTab::prepare() {
    if (!inputs_) throw std::invalid_argument(tr("open recordings with t_s, V_sma_V, R_meas_ohm and delta_meas_mm first").toStdString());
    cal::AnnTrainingOptions o;
    o.kind = est::AnnKind(kind_->currentData().toInt());
    o.baseFilter = base_->currentData().toString().toStdString();
    o.system = system_->system(&recMeta_);
    o.params = params_->load(&recMeta_);
    o.seed = seed_->value();
    o.maxEpochs = maxEpochs_;
    trained_ = o;
    auto in = inputs_;
    auto out = std::make_shared<Outcome>();
    return {[in, out, o](const cal::CalibrationControl& control) {
                out->result = cal::trainAnn(*in, o, control);
                applyToFirst(in->front(), o, out->result.net, out->t, out->base, out->net);
                out->laser = in->front().laser;
            },
            [this, out] { showTraining(*out); }, tr("training %1…").arg(kind_->currentText())};
}

void AnnTab::clearResult() {
    result_.reset();
    curve_->clear();
    livePoints_.clear();
    liveCurve_ = curve_->addLine(tr("validation RMSE"), {}, ui::colors::blue);
}

void AnnTab::onProgress(const cal::CalibrationProgress& p) {
    // The fraction is of the epoch limit; early stopping usually ends far sooner.
    stage_->setText(tr("epoch %1 · validation RMSE %2 mm").arg(p.step).arg(p.objective, 0, 'f', 4));
    if (!liveCurve_ || !std::isfinite(p.objective)) return;
    livePoints_ << QPointF(p.step, p.objective);
    curve_->setPoints(liveCurve_, livePoints_);
    curve_->rescale();
}

void AnnTab::onCancelled() { liveCurve_ = nullptr; }

void AnnTab::showTraining(const Outcome& o) {
    liveCurve_ = nullptr;
    result_ = o.result;
    plotT_ = o.t;
    plotLaser_ = o.laser;
    plotBase_ = o.base;
    plotNet_ = o.net;
    stage_->setText(tr("%1 epochs (best %2) · stopped: %3 · %4 s")
                        .arg(result_->history.empty() ? 0 : result_->history.back().epoch)
                        .arg(result_->bestEpoch)
                        .arg(QString::fromStdString(result_->stopReason))
                        .arg(result_->seconds, 0, 'f', 1));
    plotResult();
    save_->setEnabled(true);
    msg_->showInfo(tr("held-out RMSE %1 mm; Save writes the net and offers it as a filter")
                       .arg(result_->validationRmse_mm, 0, 'f', 4));
}

QString AnnTab::resultText() const {
    if (!result_) return {};
    const auto& r = *result_;
    return tr("%1\nsamples: %2 train, %3 validation, %4 test\nRMSE: train %5, validation %6, test %7 mm")
        .arg(r.net.kind == est::AnnKind::Ekf ? tr("ANN-I on %1").arg(QString::fromStdString(r.net.baseFilter))
                                             : tr("ANN-II"))
        .arg(r.samplesTrain)
        .arg(r.samplesValidation)
        .arg(r.samplesTest)
        .arg(r.trainRmse_mm, 0, 'f', 4)
        .arg(r.validationRmse_mm, 0, 'f', 4)
        .arg(r.testRmse_mm, 0, 'f', 4);
}

void AnnTab::plotResult() {
    curve_->clear();
    overlay_->clear();
    if (!result_) return;
    QList<QPointF> tr_, va;
    for (const auto& e : result_->history) {
        tr_ << QPointF(e.epoch, e.trainRmse_mm);
        va << QPointF(e.epoch, e.validationRmse_mm);
    }
    curve_->addLine(tr("training RMSE"), tr_, ui::colors::black, Qt::DashLine);
    curve_->addLine(tr("validation RMSE (held out)"), va, ui::colors::blue);
    curve_->rescale();
    overlay_->addLine(tr("laser"), decimatedPoints(plotT_, plotLaser_), ui::colors::orange);
    if (!plotBase_.empty())
        overlay_->addLine(QString::fromStdString(result_->net.baseFilter), decimatedPoints(plotT_, plotBase_),
                          ui::colors::black, Qt::DashLine);
    overlay_->addLine(tr("network"), decimatedPoints(plotT_, plotNet_), ui::colors::blue);
    overlay_->rescale();
}

QString AnnTab::saveTo(const QString& path) {
    if (!result_) {
        msg_->showError(tr("nothing to save: train a network first"));
        return msg_->text();
    }
    try {
        result_->net.save(path.toStdString());
    } catch (const std::exception& e) {
        msg_->showError(QString::fromStdString(e.what()));
        return msg_->text();
    }
    msg_->showInfo(tr("written %1; the filter ann:%1 is offered to runs and the offline analysis").arg(path));
    emit annFilterChosen(QStringLiteral("ann:") + path);
    return {};
}

QString AnnTab::useSaved(const QString& path) {
    try {
        (void)est::AnnNetwork::load(path.toStdString());
    } catch (const std::exception& e) {
        msg_->showError(QString::fromStdString(e.what()));
        return msg_->text();
    }
    msg_->showInfo(tr("the filter ann:%1 is offered to runs and the offline analysis").arg(path));
    emit annFilterChosen(QStringLiteral("ann:") + path);
    return {};
}

void AnnTab::setAppearance(const ui::PlotAppearance& a) {
    curve_->setAppearance(a);
    overlay_->setAppearance(a);
}

} // namespace sma::gui
