#pragma once
// The parameter-set editor: a validated form over every field of a MaterialParams' JSON
// (material constants, wire, thermal and convection model, electrical, initial state,
// spring, beam), built from the JSON itself so it always matches core's schema. Each edit
// re-reads the set with MaterialParams::fromJson and validate(); every message is shown
// next to each field it names ("material.Mf_C (60) must be below material.Ms_C (58)" marks
// both), messages naming no field at the top. params() hands out only a valid set.
#include <QMap>
#include <QString>
#include <QStringList>
#include <QWidget>

#include <optional>

#include "json/json_value.h"
#include "model/material_params.h"

class QComboBox;
class QLabel;
class QVBoxLayout;
class QCheckBox;
class QGridLayout;

namespace sma::ui {

class ParameterSetEditor : public QWidget {
    Q_OBJECT
public:
    explicit ParameterSetEditor(QWidget* parent = nullptr);

    void setParams(const MaterialParams& p);
    bool setJson(const json::Value& v); // false: not even an object (errors() says why)
    bool loadFile(const QString& path, QString* error = nullptr);
    bool saveFile(const QString& path, QString* error = nullptr) const;
    bool loadBuiltin(const QString& name, QString* error = nullptr);

    json::Value formJson() const;                    // what the form says
    std::optional<MaterialParams> params() const;    // the validated set, if valid
    bool isValid() const { return errors_.isEmpty(); }
    QStringList errors() const { return errors_; }   // every message
    QString fieldError(const QString& path) const;   // what is shown next to that field
    QString generalError() const;                    // messages naming no field
    QStringList fieldPaths() const { return fields_.keys(); }
    // Types into a field as the operator would; false if there is no such field.
    bool setFieldText(const QString& path, const QString& text);
    QString fieldText(const QString& path) const;

signals:
    void paramsEdited(bool valid); // after every edit and load

private:
    struct Field {
        QWidget* editor = nullptr;
        QLabel* error = nullptr;
        json::Type type = json::Type::Number;
    };
    void rebuild();
    void addObject(QWidget* box, const json::Value& obj, const QString& path, int depth, QGridLayout* grid, int& row);
    void revalidate();
    void onEnumChanged(const QString& path, const QString& value);

    json::Value base_;     // the loaded JSON (arrays and unknown structure kept verbatim)
    QMap<QString, Field> fields_;
    QStringList errors_;
    QWidget* form_ = nullptr;
    QVBoxLayout* formLayout_ = nullptr;
    QLabel* general_;
    QComboBox* builtins_;
    bool filling_ = false;
};

} // namespace sma::ui
