#pragma once
// Offline analysis: rerun one or several filters over a recording and score them against
// the measured displacement, with core's runEstimator (so the numbers are exactly those of
// `smasense-cli estimate` for the same settings: resolveAnalysisSettings() picks the
// parameter set, bias system and r from the recording the way the CLI does). The runs go on
// a worker thread with progress and cancellation; the GUI thread only receives results.
#include <QObject>
#include <QString>

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estimators/offline_run.h"
#include "io/recording_data.h"
#include "model/material_params.h"
#include "model/sma_model.h"

class QThread;

namespace sma::app {

struct AnalysisOverrides {
    std::optional<MaterialParams> params;
    std::string paramsLabel;              // shown for an override
    std::optional<SystemKind> system;
    std::optional<double> q, r;
    bool regenerateSigmaPoints = false;
};

struct AnalysisSettings {
    MaterialParams params;
    std::string paramsLabel;
    SystemKind system = SystemKind::Spring;
    est::EstimatorSettings settings;
};

// As `smasense-cli estimate` does without options: the recording's "params" (a builtin or
// file), else its "params_json", else thesis-table-3.1; its "system", else spring; r from
// its "noise_R_ohm", else 0.05^2; q = 1e-6. Overrides win. Throws std::invalid_argument.
AnalysisSettings resolveAnalysisSettings(const Recording& rec, const AnalysisOverrides& o = {});

struct AnalysisResult {
    std::string filter;
    est::RunMetrics metrics;
    std::vector<double> t, delta, sd; // the estimate for the overlay
    std::string error;                // the filter could not run (e.g. unknown name)
};
using AnalysisResultPtr = std::shared_ptr<const AnalysisResult>;
using RecordingPtr = std::shared_ptr<const Recording>;

// One filter over one recording, synchronously. cancel may be null; when it becomes true
// the run stops and the result says "cancelled". onProgress(fraction) every ~1 %.
AnalysisResult runOfflineFilter(const std::string& filter, const est::EstimationInput& in, const AnalysisSettings& s,
                                const std::atomic<bool>* cancel = nullptr,
                                const std::function<void(double)>& onProgress = {});

class OfflineAnalysis : public QObject {
    Q_OBJECT
public:
    explicit OfflineAnalysis(QObject* parent = nullptr);
    ~OfflineAnalysis() override; // cancels and waits

    // Reads the recording and runs every filter, one after the other, off the GUI thread.
    void run(const QString& path, const std::vector<std::string>& filters, const AnalysisOverrides& o = {});
    void cancel();
    bool isRunning() const;

signals:
    void loaded(sma::app::RecordingPtr recording, QString settingsText);
    void progress(int filterIndex, int filterCount, double fraction);
    void resultReady(sma::app::AnalysisResultPtr result);
    void finished(bool cancelled, QString error);

private:
    QThread* thread_ = nullptr;
    std::atomic<bool> cancel_{false};
};

void registerAnalysisMetaTypes();

} // namespace sma::app

Q_DECLARE_METATYPE(sma::app::RecordingPtr)
Q_DECLARE_METATYPE(sma::app::AnalysisResultPtr)
