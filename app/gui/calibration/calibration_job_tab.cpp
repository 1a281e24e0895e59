#include "app/gui/calibration/calibration_job_tab.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QVBoxLayout>

#include <exception>

#include "app/gui/calibration/status_message.h"
#include "app/gui/calibration/tab_layout.h"

namespace sma::gui {

CalibrationJobTab::CalibrationJobTab(const QString& cancelledText, QWidget* parent)
    : QWidget(parent), runner_(new CalibrationRunner(this)), cancelledText_(cancelledText) {
    connect(runner_, &CalibrationRunner::progress, this, [this](const cal::CalibrationProgress& p) {
        ++reports_;
        onProgress(p);
    });
    connect(runner_, &CalibrationRunner::finished, this, &CalibrationJobTab::onFinished);
}

CalibrationJobTab::~CalibrationJobTab() = default;

void CalibrationJobTab::makeRunControls(const QString& runText, bool withStage, int summaryLines) {
    run_ = new QPushButton(runText, this);
    cancel_ = new QPushButton(tr("Cancel"), this);
    cancel_->setEnabled(false);
    progress_ = new QProgressBar(this);
    progress_->setRange(0, 1000);
    progress_->setValue(0);
    if (withStage) {
        stage_ = new QLabel(this);
        stage_->setStyleSheet(QStringLiteral("color: gray"));
    }
    summary_ = makeResultLabel(this, summaryLines);
    connect(run_, &QPushButton::clicked, this, &CalibrationJobTab::run);
    connect(cancel_, &QPushButton::clicked, this, &CalibrationJobTab::cancel);
    runner_->bindControls(run_, cancel_, progress_);
}

void CalibrationJobTab::addRunControls(QVBoxLayout* column) const {
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(run_);
    buttons->addWidget(cancel_);
    column->addLayout(buttons);
    column->addWidget(progress_);
    if (stage_) column->addWidget(stage_);
}

void CalibrationJobTab::setResultAction(QPushButton* b) {
    action_ = b;
    action_->setEnabled(false);
}

bool CalibrationJobTab::isRunning() const { return runner_->isRunning(); }

bool CalibrationJobTab::readyForNewInput(const QString& refusal) {
    if (isRunning()) {
        msg_->showError(refusal);
        return false;
    }
    if (action_) action_->setEnabled(false);
    summary_->clear();
    if (stage_) stage_->clear();
    progress_->setValue(0);
    return true;
}

bool CalibrationJobTab::run() {
    if (isRunning()) return false;
    try {
        Job job = prepare();
        clearResult();
        if (action_) action_->setEnabled(false);
        summary_->clear();
        reports_ = 0;
        if (stage_) stage_->setText(tr("starting…"));
        showResult_ = std::move(job.showResult);
        runner_->start(std::move(job.work));
        msg_->showInfo(job.startedText);
        return true;
    } catch (const std::exception& e) {
        msg_->showError(QString::fromStdString(e.what()));
        return false;
    }
}

void CalibrationJobTab::cancel() {
    if (!isRunning()) return;
    runner_->cancel();
    if (stage_) stage_->setText(tr("cancelling…"));
}

void CalibrationJobTab::onFinished(bool cancelled, const QString& error) {
    if (cancelled) {
        if (stage_) stage_->setText(tr("cancelled"));
        msg_->showInfo(cancelledText_);
        onCancelled();
    } else if (!error.isEmpty()) {
        if (stage_) stage_->clear();
        msg_->showError(error);
    } else {
        progress_->setValue(1000);
        showResult_();
        summary_->setText(resultText());
    }
    showResult_ = nullptr;  // and with it the job's result
    emit finished(cancelled, error);
}

} // namespace sma::gui
