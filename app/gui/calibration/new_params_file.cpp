#include "app/gui/calibration/new_params_file.h"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>

#include <exception>

#include "app/gui/calibration/status_message.h"
#include "calibration/calibration_record.h"

namespace sma::gui {

QString askNewParamsFile(QWidget* parent, const QString& inputSpec, const QString& suggestedName) {
    const QFileInfo in(inputSpec);
    const QString dir = in.exists() ? in.absolutePath() : QDir::currentPath();
    return QFileDialog::getSaveFileName(parent, QObject::tr("Save the calibrated set as a NEW file"),
                                        QDir(dir).filePath(suggestedName), QObject::tr("Parameter sets (*.json)"),
                                        nullptr, QFileDialog::DontConfirmOverwrite);
}

QString writeNewParams(MaterialParams p, const QString& out, const QString& inputSpec) {
    try {
        p.name = cal::paramsNameForFile(out.toStdString());
        cal::writeCalibratedParams(p, out.toStdString(), inputSpec.toStdString(), false);
        return {};
    } catch (const std::exception& e) {
        return QString::fromStdString(e.what());
    }
}

QString writeNewParamsShown(StatusMessage* msg, const std::function<MaterialParams()>& calibrated, const QString& out,
                            const QString& inputSpec, const QString& writtenText) {
    QString err;
    try {
        err = writeNewParams(calibrated(), out, inputSpec);
    } catch (const std::exception& e) {
        err = QString::fromStdString(e.what());
    }
    if (err.isEmpty()) msg->showInfo(writtenText);
    else msg->showError(err);
    return err;
}

} // namespace sma::gui
