#include "app/gui/calibration/new_params_file.h"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>

#include <exception>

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

} // namespace sma::gui
