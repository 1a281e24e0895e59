#include "app/gui/calibration/params_picker.h"

#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>

#include "io/recording_params.h"
#include "json/json_value.h"

namespace sma::gui {

namespace {
QString recordingsSet() { return QObject::tr("(the recording's set)"); }

MaterialParams loadValid(const std::string& spec) {
    MaterialParams p = loadParams(spec);
    p.validateOrThrow();
    return p;
}
} // namespace

ParamsPicker::ParamsPicker(bool offerRecordingsSet, QWidget* parent)
    : QWidget(parent), combo_(new QComboBox(this)), offerRecordings_(offerRecordingsSet) {
    combo_->setEditable(true);
    combo_->setInsertPolicy(QComboBox::NoInsert);
    if (offerRecordings_) combo_->addItem(recordingsSet());
    for (const auto& n : builtinParamNames()) combo_->addItem(QString::fromStdString(n));
    combo_->setCurrentIndex(offerRecordings_ ? 0 : std::max(0, combo_->findText(QStringLiteral("thesis-table-3.1"))));
    combo_->setToolTip(tr("a builtin parameter set or a parameter file (.json)"));
    combo_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    combo_->setMinimumContentsLength(18);
    auto* browse = new QPushButton(tr("File…"), this);
    auto* lay = new QHBoxLayout(this);
    lay->setContentsMargins(0, 0, 0, 0);
    lay->addWidget(combo_, 1);
    lay->addWidget(browse);
    connect(combo_, &QComboBox::currentTextChanged, this, &ParamsPicker::changed);
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString p =
            QFileDialog::getOpenFileName(this, tr("Parameter set"), QFileInfo(spec()).absolutePath(), tr("Parameter sets (*.json)"));
        if (!p.isEmpty()) setSpec(p);
    });
}

QString ParamsPicker::spec() const {
    const QString t = combo_->currentText().trimmed();
    return offerRecordings_ && t == recordingsSet() ? QString() : t;
}

void ParamsPicker::setSpec(const QString& s) {
    if (s.isEmpty() && offerRecordings_) combo_->setCurrentIndex(0);
    else combo_->setCurrentText(s);
}

MaterialParams ParamsPicker::load(const Recording* rec, std::string* label) const {
    const QString s = spec();
    std::string l;
    MaterialParams p;
    if (s.isEmpty()) {
        if (!offerRecordings_) throw std::invalid_argument("no parameter set chosen");
        if (rec) {
            p = sma::paramsOfRecording(*rec, &l);
            p.validateOrThrow();
        }
        else p = loadValid(l = "thesis-table-3.1");
    } else {
        p = loadValid(l = s.toStdString());
    }
    if (label) *label = l;
    return p;
}

} // namespace sma::gui
