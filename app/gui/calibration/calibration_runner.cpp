#include "app/gui/calibration/calibration_runner.h"

#include <QMetaObject>
#include <QProgressBar>
#include <QPushButton>

#include <algorithm>
#include <cmath>
#include <exception>

namespace sma::gui {

CalibrationRunner::CalibrationRunner(QObject* parent) : QObject(parent) {
    connect(this, &CalibrationRunner::progress, this, [this](const cal::CalibrationProgress& p) {
        if (bar_) bar_->setValue(int(std::lround(std::clamp(p.fraction, 0.0, 1.0) * 1000)));
    });
}

void CalibrationRunner::bindControls(QPushButton* run, QPushButton* cancel, QProgressBar* bar) {
    run_ = run;
    cancelButton_ = cancel;
    bar_ = bar;
    showRunning(running_);
}

void CalibrationRunner::showRunning(bool on) {
    if (run_) run_->setEnabled(!on);
    if (cancelButton_) cancelButton_->setEnabled(on);
}

CalibrationRunner::~CalibrationRunner() {
    cancel_ = true;
    join();  // events it posted to this object die with it
}

void CalibrationRunner::join() {
    if (thread_.joinable()) thread_.join();
}

bool CalibrationRunner::start(Job job) {
    if (running_) return false;
    join();
    cancel_ = false;
    running_ = true;
    showRunning(true);
    if (bar_) bar_->setValue(0);
    thread_ = std::thread([this, job = std::move(job)] {
        cal::CalibrationControl control;
        control.cancel = &cancel_;
        control.onProgress = [this](const cal::CalibrationProgress& p) {
            QMetaObject::invokeMethod(this, [this, p] { emit progress(p); }, Qt::QueuedConnection);
        };
        bool cancelled = false;
        QString error;
        try {
            job(control);
        } catch (const cal::CalibrationCancelled&) {
            cancelled = true;
        } catch (const std::exception& e) {
            error = QString::fromStdString(e.what());
        } catch (...) {
            error = tr("the calibration failed with an unknown error");
        }
        QMetaObject::invokeMethod(
            this,
            [this, cancelled, error] {
                join();
                running_ = false;
                showRunning(false);
                emit finished(cancelled, error);
            },
            Qt::QueuedConnection);
    });
    return true;
}

void CalibrationRunner::cancel() { cancel_ = true; }

} // namespace sma::gui
