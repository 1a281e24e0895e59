#include "app/gui/calibration/calibration_runner.h"

#include <QMetaObject>

#include <exception>

namespace sma::gui {

CalibrationRunner::CalibrationRunner(QObject* parent) : QObject(parent) {}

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
                emit finished(cancelled, error);
            },
            Qt::QueuedConnection);
    });
    return true;
}

void CalibrationRunner::cancel() { cancel_ = true; }

} // namespace sma::gui
