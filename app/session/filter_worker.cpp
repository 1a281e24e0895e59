#include "app/session/filter_worker.h"

#include "app/session/onboard_estimator.h"

#include <chrono>
#include <cmath>
#include <optional>

namespace sma::app {

void FilterWorker::begin(std::shared_ptr<est::Estimator> estimator, std::shared_ptr<SessionRecorder> recorder,
                         std::shared_ptr<est::ModelAdequacyMonitor> monitor) {
    est_ = std::move(estimator);
    onboard_ = dynamic_cast<OnboardEstimator*>(est_.get());
    rec_ = std::move(recorder);
    monitor_ = std::move(monitor);
    if (monitor_) monitor_->reset();
    if (est_) est_->reset();
    steps_ = gaps_ = 0;
    haveSeq_ = false;
    lastT_ = -INFINITY;
    failed_ = false;
    if (!flushTimer_) {
        // Rows keep the file at most a second behind even when no blocks arrive.
        flushTimer_ = new QTimer(this);
        flushTimer_->setInterval(500);
        connect(flushTimer_, &QTimer::timeout, this, [this] {
            if (!rec_ || failed_) return;
            try {
                rec_->flushIfDue();
            } catch (const std::exception& e) {
                failed_ = true;
                emit recordingError(QString::fromStdString(e.what()));
            }
        });
    }
    flushTimer_->start();
}

void FilterWorker::process(const dev::RigBlockPtr& block) {
    if (!block || block->samples.empty()) return;
    auto out = std::make_shared<EstimateBlock>();
    out->samples = block->samples;
    out->estimates.reserve(block->samples.size());
    double busy = 0.0;
    for (const dev::RigSample& s : block->samples) {
        if (haveSeq_ && s.seq > lastSeq_ + 1) gaps_ += s.seq - lastSeq_ - 1;
        haveSeq_ = true;
        lastSeq_ = s.seq;
        // The recording needs a non-decreasing time: a sample going back in time is
        // recorded at the previous time (never seen from the devices, but a file must stay readable).
        dev::RigSample r = s;
        if (r.t_s < lastT_) r.t_s = lastT_;
        lastT_ = r.t_s;
        const est::Estimate* e = nullptr;
        if (est_) {
            if (onboard_) onboard_->feed(r.onboard);  // --filter onboard: the board's own estimate
            const auto t0 = std::chrono::steady_clock::now();
            e = &est_->step(est::Sample{r.t_s, r.V_sma_V, r.R_meas_ohm, r.R_var_ohm2});
            busy += std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
            out->estimates.push_back(*e);
            ++steps_;
        }
        std::optional<est::AdequacyWarning> warning;
        if (e && monitor_) warning = monitor_->update(r.t_s, *e, std::isfinite(r.R_meas_ohm));
        if (rec_ && failed_) rec_->skipped(r);
        if (rec_ && !failed_) {
            try {
                rec_->append(r, e);
                if (warning) rec_->event(warning->t_s, "model: " + warning->text);
            } catch (const std::exception& ex) {
                failed_ = true;
                emit recordingError(QString::fromStdString(ex.what()));
            }
        }
        if (warning) emit modelWarning(warning->t_s, QString::fromStdString(warning->text));
    }
    if (rec_ && !failed_) {
        try {
            rec_->flushIfDue();
        } catch (const std::exception& ex) {
            failed_ = true;
            emit recordingError(QString::fromStdString(ex.what()));
        }
    }
    out->us_per_step = out->estimates.empty() ? 0.0 : busy / double(out->estimates.size());
    out->seqGaps = gaps_;
    out->steps = steps_;
    emit estimates(out);
}

void FilterWorker::addEvent(double t_s, const QString& text) {
    if (!rec_ || failed_) return;
    try {
        rec_->event(t_s, text.toStdString());
    } catch (const std::exception& e) {
        failed_ = true;
        emit recordingError(QString::fromStdString(e.what()));
    }
}

void FilterWorker::finish(const QString& reason) {
    if (flushTimer_) flushTimer_->stop();
    if (!rec_) {
        emit recordingClosed(QString(), 0, QString());
        return;
    }
    QString error;
    const QString path = QString::fromStdString(rec_->path());
    try {
        // Also after a failed write: a full disk leaves the writer's closing reserve for these
        // two lines, so the file still shows the stop and the 0 V that was commanded.
        if (!reason.isEmpty()) rec_->event(rec_->lastTime_s(), ("stop: " + reason).toStdString());
        rec_->closeWithZeroRow();
        rec_->close();
    } catch (const std::exception& e) {
        error = QString::fromStdString(e.what());
        try {
            rec_->close();
        } catch (const std::exception&) {
            // the first error is the one to report
        }
    }
    const qint64 rows = qint64(rec_->rows());
    rec_.reset();
    emit recordingClosed(path, rows, error);
}

} // namespace sma::app
