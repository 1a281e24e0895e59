#pragma once
// A line edit for one number: shows the shortest text that reads back to the same double
// (so a value survives an edit round trip exactly), reads with '.' as decimal point
// whatever the locale, and turns red on text that is not a number. Up/Down step the last
// digit's magnitude. An editor, not a validator: range rules belong to the model's own
// validation, whose message names the field.
#include <QLineEdit>

namespace sma::ui {

class NumberEdit : public QLineEdit {
    Q_OBJECT
public:
    explicit NumberEdit(QWidget* parent = nullptr);
    explicit NumberEdit(double value, QWidget* parent = nullptr);
    void setValue(double v);
    double value() const; // NaN if the text is not a number
    bool isNumber() const;

    static QString format(double v);
    static bool parse(const QString& text, double& out);

signals:
    void valueEdited(double v); // on every edit that parses

protected:
    void keyPressEvent(QKeyEvent* e) override;

private:
    void onText();
};

} // namespace sma::ui
