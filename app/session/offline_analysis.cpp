#include "app/session/offline_analysis.h"

#include <QThread>

#include <cstdlib>
#include <sstream>

#include "estimators/suspect_result.h"
#include "io/recording_params.h"
#include "io/recording_reader.h"

namespace sma::app {

namespace {
struct Cancelled {};

std::string describe(const AnalysisSettings& s, bool perSampleVariance) {
    std::ostringstream os;
    os.imbue(std::locale::classic());
    os << "params " << s.paramsLabel << ", " << toString(s.system) << ", q " << s.settings.q << ", r ";
    if (perSampleVariance) os << "per sample (recorded R_var_ohm2; else " << s.settings.r << " ohm^2)";
    else os << s.settings.r << " ohm^2";
    return os.str();
}
} // namespace

void registerAnalysisMetaTypes() {
    qRegisterMetaType<RecordingPtr>();
    qRegisterMetaType<AnalysisResultPtr>();
}

AnalysisSettings resolveAnalysisSettings(const Recording& rec, const AnalysisOverrides& o) {
    AnalysisSettings s;
    if (o.params) {
        s.params = *o.params;
        s.paramsLabel = o.paramsLabel.empty() ? o.params->name : o.paramsLabel;
    } else {
        s.params = paramsOfRecording(rec, &s.paramsLabel);
    }
    s.params.validateOrThrow();
    if (o.system) s.system = *o.system;
    else s.system = systemOfRecording(rec);
    s.settings.q = o.q.value_or(1e-6);
    s.settings.r = o.r ? *o.r : measurementVarianceOfRecording(rec, s.settings.r);
    s.settings.regenerateSigmaPoints = o.regenerateSigmaPoints;
    return s;
}

AnalysisResult runOfflineFilter(const std::string& filter, const est::EstimationInput& in, const AnalysisSettings& s,
                                const std::atomic<bool>* cancel, const std::function<void(double)>& onProgress) {
    AnalysisResult r;
    r.filter = filter;
    std::unique_ptr<est::Estimator> e;
    try {
        e = est::makeEstimator(filter, s.params, s.system, s.settings);
    } catch (const std::exception& ex) {
        r.error = ex.what();
        return r;
    }
    const std::size_t n = in.t.size();
    r.t.reserve(n);
    r.delta.reserve(n);
    r.sd.reserve(n);
    const std::size_t every = std::max<std::size_t>(1, n / 100);
    try {
        // Watched as `estimate` is, so the model-adequacy warnings (model_adequacy_monitor.h) reach
        // the analysis table too.
        r.metrics = est::runEstimatorWatched(*e, in, s.params, [&](std::size_t k, const est::Estimate& x) {
            r.t.push_back(in.t[k]);
            r.delta.push_back(x.delta_mm);
            r.sd.push_back(x.delta_sd_mm);
            if (k % every == 0) {
                if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled{};
                if (onProgress) onProgress(double(k) / double(n));
            }
        });
        // What says the result should not be trusted, as `estimate` adds it (suspect_result.h).
        for (auto& w : est::suspectResultWarnings(r.metrics)) r.metrics.warnings.push_back(std::move(w));
    } catch (const Cancelled&) {
        r.error = "cancelled";
    }
    return r;
}

OfflineAnalysis::OfflineAnalysis(QObject* parent) : QObject(parent) { registerAnalysisMetaTypes(); }

OfflineAnalysis::~OfflineAnalysis() {
    cancel();
    if (thread_) {
        thread_->wait();
        delete thread_;
    }
}

bool OfflineAnalysis::isRunning() const { return thread_ && thread_->isRunning(); }

void OfflineAnalysis::cancel() { cancel_ = true; }

void OfflineAnalysis::run(const QString& path, const std::vector<std::string>& filters, const AnalysisOverrides& o) {
    if (isRunning()) return;
    if (thread_) {
        thread_->wait();
        delete thread_;
    }
    cancel_ = false;
    const std::string p = path.toStdString();
    thread_ = QThread::create([this, p, filters, o] {
        RecordingPtr rec;
        est::EstimationInput input;
        AnalysisSettings settings;
        try {
            auto r = std::make_shared<Recording>(readRecording(p));
            input = est::estimationInput(*r);
            settings = resolveAnalysisSettings(*r, o);
            rec = r;
        } catch (const std::exception& e) {
            emit finished(false, QString::fromStdString(e.what()));
            return;
        }
        std::string text = describe(settings, input.Rvar != nullptr);
        for (const auto& w : input.warnings) text += "; warning: " + w; // shown with the recording
        emit loaded(rec, QString::fromStdString(text));
        const int count = int(filters.size());
        for (int i = 0; i < count; ++i) {
            if (cancel_) break;
            auto res = std::make_shared<AnalysisResult>(runOfflineFilter(
                filters[std::size_t(i)], input, settings, &cancel_, [&](double f) { emit progress(i, count, f); }));
            if (res->error == "cancelled") break;
            emit progress(i, count, 1.0);
            emit resultReady(res);
        }
        emit finished(cancel_.load(), QString());
    });
    thread_->setObjectName(QStringLiteral("analysis"));
    thread_->start();
}

} // namespace sma::app
