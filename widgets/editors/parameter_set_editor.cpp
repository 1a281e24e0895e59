#include "widgets/editors/parameter_set_editor.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QVBoxLayout>

#include "widgets/editors/number_edit.h"
#include "widgets/editors/parameter_labels.h"

namespace sma::ui {

namespace {

// String fields whose values are a fixed set (core's readers accept only these).
QStringList enumValues(const QString& path) {
    if (path.endsWith(QLatin1String("convection.model")))
        return {QStringLiteral("quadratic-T"), QStringLiteral("heating-cooling"), QStringLiteral("linear-alpha")};
    if (path == QLatin1String("electrical.resistivity_model")) return {QStringLiteral("mixture"), QStringLiteral("modified")};
    return {};
}

// The fields of a convection model with zero values, for when the operator switches model.
json::Value convectionTemplate(const QString& model, double scale) {
    json::Value o;
    o.set("model", model.toStdString());
    if (model == QLatin1String("heating-cooling")) {
        for (const char* k : {"heating", "cooling"}) {
            json::Value q;
            q.set("a0_W_per_mm2K", 0.0);
            q.set("b0_W_per_mm2K_per_C", 0.0);
            q.set("c0_W_per_mm2K_per_C2", 0.0);
            o.set(k, q);
        }
    } else if (model == QLatin1String("linear-alpha")) {
        o.set("h0_W_per_mm2K", 0.0);
        o.set("alpha1_per_C", 0.0);
    } else {
        o.set("h0_W_per_mm2K", 0.0);
        o.set("h1_W_per_mm2K_per_C2", 0.0);
    }
    o.set("scale", scale);
    return o;
}

json::Value* findPath(json::Value& root, const QStringList& parts) {
    json::Value* v = &root;
    for (const QString& p : parts) {
        v = v->find(p.toStdString());
        if (!v) return nullptr;
    }
    return v;
}

// Keys never shown as fields: provenance notes kept verbatim.
bool hidden(const QString& path) { return path == QLatin1String("sources") || path == QLatin1String("calibration"); }

} // namespace

ParameterSetEditor::ParameterSetEditor(QWidget* parent) : QWidget(parent) {
    auto* lay = new QVBoxLayout(this);
    auto* top = new QHBoxLayout;
    builtins_ = new QComboBox(this);
    builtins_->addItem(tr("Builtin sets…"));
    for (const auto& n : builtinParamNames()) builtins_->addItem(QString::fromStdString(n));
    auto* load = new QPushButton(tr("Load…"), this);
    auto* save = new QPushButton(tr("Save…"), this);
    top->addWidget(builtins_, 1);
    top->addWidget(load);
    top->addWidget(save);
    lay->addLayout(top);
    general_ = new QLabel(this);
    general_->setWordWrap(true);
    general_->setStyleSheet(QStringLiteral("color:#d55e00"));
    lay->addWidget(general_);
    auto* scroll = new QScrollArea(this);
    scroll->setWidgetResizable(true);
    form_ = new QWidget(scroll);
    formLayout_ = new QVBoxLayout(form_);
    scroll->setWidget(form_);
    lay->addWidget(scroll, 1);

    connect(builtins_, &QComboBox::activated, this, [this](int i) {
        if (i > 0) loadBuiltin(builtins_->itemText(i));
        builtins_->setCurrentIndex(0);
    });
    connect(load, &QPushButton::clicked, this, [this] {
        const QString p = QFileDialog::getOpenFileName(this, tr("Load parameter set"), {}, tr("Parameter sets (*.json)"));
        QString err;
        if (!p.isEmpty() && !loadFile(p, &err)) general_->setText(err);
    });
    connect(save, &QPushButton::clicked, this, [this] {
        const QString p = QFileDialog::getSaveFileName(this, tr("Save parameter set"), fieldText(QStringLiteral("name")) + QStringLiteral(".json"),
                                                       tr("Parameter sets (*.json)"));
        QString err;
        if (!p.isEmpty() && !saveFile(p, &err)) general_->setText(err);
    });
    loadBuiltin(QStringLiteral("thesis-table-3.1"));
}

void ParameterSetEditor::setParams(const MaterialParams& p) { setJson(p.toJson()); }

bool ParameterSetEditor::setJson(const json::Value& v) {
    if (!v.isObject()) {
        errors_ = {tr("parameter set: the top level must be a JSON object")};
        general_->setText(errors_.join('\n'));
        return false;
    }
    base_ = v;
    // Optional scales are shown so they can be edited (core treats a missing one as 1).
    if (json::Value* t = base_.find("thermal")) {
        if (!t->contains("cv_scale")) t->set("cv_scale", 1.0);
        if (json::Value* c = t->find("convection"); c && c->isObject() && !c->contains("scale")) c->set("scale", 1.0);
    }
    // So is how well the set is known (a set written before the section existed gets the defaults).
    if (!base_.contains("uncertainty")) base_.set("uncertainty", uncertaintyJson(ParameterUncertainty{}));
    rebuild();
    revalidate();
    return true;
}

bool ParameterSetEditor::loadFile(const QString& path, QString* error) {
    try {
        // Read without validation so an invalid file can be loaded and repaired here.
        return setJson(json::parseFile(path.toStdString(), InputKind::ParameterSet));
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
}

bool ParameterSetEditor::saveFile(const QString& path, QString* error) const {
    auto p = params();
    if (!p) {
        if (error) *error = tr("the parameter set is not valid:\n%1").arg(errors_.join('\n'));
        return false;
    }
    try {
        json::writeFile(path.toStdString(), p->toJson());
        return true;
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
}

bool ParameterSetEditor::loadBuiltin(const QString& name, QString* error) {
    try {
        setParams(loadParams(name.toStdString()));
        return true;
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
}

void ParameterSetEditor::rebuild() {
    filling_ = true;
    fields_.clear();
    // deleteLater: rebuild() runs from a signal of one of these widgets (the model combo).
    while (QLayoutItem* it = formLayout_->takeAt(0)) {
        if (QWidget* w = it->widget()) {
            w->hide();
            w->deleteLater();
        }
        delete it;
    }
    // Top-level scalars (name, description) first, then one box per object.
    auto* head = new QGroupBox(tr("Set"), form_);
    auto* hg = new QGridLayout(head);
    int hr = 0;
    json::Value scalars;
    for (const auto& [k, val] : base_.asObject())
        if (!val.isObject() && !val.isArray()) scalars.set(k, val);
    if (scalars.isObject()) addObject(head, scalars, QString(), 0, hg, hr);
    formLayout_->addWidget(head);
    for (const auto& [k, val] : base_.asObject()) {
        const QString key = QString::fromStdString(k);
        if (!val.isObject() || hidden(key)) continue;
        auto* box = new QGroupBox(parameterSectionTitle(key), form_);
        box->setToolTip(key);
        auto* grid = new QGridLayout(box);
        grid->setColumnStretch(2, 1);
        int row = 0;
        addObject(box, val, key, 0, grid, row);
        formLayout_->addWidget(box);
    }
    formLayout_->addStretch();
    filling_ = false;
}

void ParameterSetEditor::addObject(QWidget* box, const json::Value& obj, const QString& path, int depth,
                                   QGridLayout* grid, int& row) {
    for (const auto& [k, val] : obj.asObject()) {
        const QString key = QString::fromStdString(k);
        const QString full = path.isEmpty() ? key : path + QLatin1Char('.') + key;
        if (val.isArray() || val.isNull()) continue; // kept verbatim in base_
        if (val.isObject()) {
            auto* sub = new QLabel(QStringLiteral("<b>%1</b>").arg(parameterLabel(full).toHtmlEscaped()), box);
            sub->setToolTip(full);
            grid->addWidget(sub, row++, 0, 1, 3);
            addObject(box, val, full, depth + 1, grid, row);
            continue;
        }
        Field f;
        f.type = val.type();
        // The thesis symbol, what it is and its unit; the JSON key (the file format) and the
        // set's own source note in the tooltip.
        auto* label = new QLabel(QString(depth * 2, QLatin1Char(' ')) + parameterLabel(full), box);
        label->setObjectName(QStringLiteral("label:") + full);
        label->setToolTip(parameterToolTip(full, base_));
        if (val.isNumber()) {
            auto* e = new NumberEdit(val.asNumber(), box);
            connect(e, &QLineEdit::textEdited, this, &ParameterSetEditor::revalidate);
            f.editor = e;
        } else if (val.isBool()) {
            auto* c = new QCheckBox(box);
            c->setChecked(val.asBool());
            connect(c, &QCheckBox::toggled, this, &ParameterSetEditor::revalidate);
            f.editor = c;
        } else {
            const QStringList values = enumValues(full);
            const QString text = QString::fromStdString(val.asString());
            if (!values.isEmpty()) {
                auto* c = new QComboBox(box);
                c->addItems(values);
                if (!values.contains(text)) c->addItem(text);
                c->setCurrentText(text);
                connect(c, &QComboBox::currentTextChanged, this, [this, full](const QString& v) { onEnumChanged(full, v); });
                f.editor = c;
            } else {
                auto* e = new QLineEdit(text, box);
                connect(e, &QLineEdit::textEdited, this, &ParameterSetEditor::revalidate);
                f.editor = e;
            }
        }
        f.editor->setObjectName(full);
        f.error = new QLabel(box);
        f.error->setWordWrap(true);
        f.error->setStyleSheet(QStringLiteral("color:#d55e00"));
        f.error->setVisible(false);
        grid->addWidget(label, row, 0);
        grid->addWidget(f.editor, row, 1);
        grid->addWidget(f.error, row, 2);
        ++row;
        fields_.insert(full, f);
    }
}

json::Value ParameterSetEditor::formJson() const {
    json::Value v = base_;
    for (auto it = fields_.begin(); it != fields_.end(); ++it) {
        json::Value* target = findPath(v, it.key().split(QLatin1Char('.')));
        if (!target) continue;
        const Field& f = it.value();
        if (auto* n = qobject_cast<NumberEdit*>(f.editor)) {
            double d;
            // Text that is not a number goes in as a string, so core names the field.
            if (NumberEdit::parse(n->text(), d)) *target = json::Value(d);
            else *target = json::Value(n->text().toStdString());
        } else if (auto* box = qobject_cast<QCheckBox*>(f.editor)) {
            *target = json::Value(box->isChecked());
        } else if (auto* combo = qobject_cast<QComboBox*>(f.editor)) {
            *target = json::Value(combo->currentText().toStdString());
        } else if (auto* e = qobject_cast<QLineEdit*>(f.editor)) {
            *target = json::Value(e->text().toStdString());
        }
    }
    return v;
}

std::optional<MaterialParams> ParameterSetEditor::params() const {
    if (!errors_.isEmpty()) return std::nullopt;
    try {
        MaterialParams p = MaterialParams::fromJson(formJson());
        if (!p.validate().empty()) return std::nullopt;
        return p;
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

void ParameterSetEditor::revalidate() {
    if (filling_) return;
    errors_.clear();
    try {
        const MaterialParams p = MaterialParams::fromJson(formJson());
        for (const auto& e : p.validate()) errors_ << QString::fromStdString(e);
    } catch (const std::exception& e) {
        // "parameter set 'x':\n  field: message\n  ..." - one message per line.
        const QStringList lines = QString::fromStdString(e.what()).split(QLatin1Char('\n'));
        for (int i = 0; i < lines.size(); ++i) {
            const QString l = lines[i].trimmed();
            if (l.isEmpty() || (i == 0 && lines.size() > 1 && l.endsWith(QLatin1Char(':')))) continue;
            errors_ << l;
        }
    }
    QMap<QString, QStringList> perField;
    QStringList general;
    static const QRegularExpression token(QStringLiteral("[A-Za-z_][A-Za-z0-9_]*(?:\\.[A-Za-z0-9_]+)+|\\b(name|description)\\b"));
    for (const QString& msg : errors_) {
        bool placed = false;
        auto it = token.globalMatch(msg);
        while (it.hasNext()) {
            const QString path = it.next().captured(0);
            if (fields_.contains(path)) {
                perField[path] << msg;
                placed = true;
                continue;
            }
            // A message about a group ("thermal.convection: h must be > 0") goes to its first field.
            for (auto f = fields_.begin(); f != fields_.end(); ++f)
                if (f.key().startsWith(path + QLatin1Char('.'))) {
                    perField[f.key()] << msg;
                    placed = true;
                    break;
                }
        }
        if (!placed) general << msg;
    }
    for (auto f = fields_.begin(); f != fields_.end(); ++f) {
        const QStringList m = perField.value(f.key());
        f->error->setText(m.join('\n'));
        f->error->setVisible(!m.isEmpty());
    }
    general_->setText(general.join('\n'));
    general_->setVisible(!general.isEmpty());
    emit paramsEdited(errors_.isEmpty());
}

void ParameterSetEditor::onEnumChanged(const QString& path, const QString& value) {
    if (filling_) return;
    if (path.endsWith(QLatin1String("convection.model"))) {
        // A different convection model has different fields: rebuild that group.
        json::Value v = formJson();
        QStringList parts = path.split(QLatin1Char('.'));
        parts.removeLast();
        if (json::Value* conv = findPath(v, parts)) {
            const json::Value* s = conv->find("scale");
            *conv = convectionTemplate(value, s && s->isNumber() ? s->asNumber() : 1.0);
        }
        base_ = v;
        rebuild();
    }
    revalidate();
}

QString ParameterSetEditor::fieldError(const QString& path) const {
    auto it = fields_.find(path);
    return it == fields_.end() ? QString() : it->error->text();
}

QString ParameterSetEditor::generalError() const { return general_->text(); }

bool ParameterSetEditor::setFieldText(const QString& path, const QString& text) {
    auto it = fields_.find(path);
    if (it == fields_.end()) return false;
    if (auto* c = qobject_cast<QComboBox*>(it->editor)) {
        c->setCurrentText(text);
        return true;
    }
    if (auto* c = qobject_cast<QCheckBox*>(it->editor)) {
        c->setChecked(text == QLatin1String("true"));
        return true;
    }
    if (auto* e = qobject_cast<QLineEdit*>(it->editor)) {
        e->setText(text);
        emit e->textEdited(text);
        return true;
    }
    return false;
}

QString ParameterSetEditor::fieldText(const QString& path) const {
    auto it = fields_.find(path);
    if (it == fields_.end()) return {};
    if (auto* c = qobject_cast<QComboBox*>(it->editor)) return c->currentText();
    if (auto* c = qobject_cast<QCheckBox*>(it->editor)) return c->isChecked() ? QStringLiteral("true") : QStringLiteral("false");
    if (auto* e = qobject_cast<QLineEdit*>(it->editor)) return e->text();
    return {};
}

} // namespace sma::ui
