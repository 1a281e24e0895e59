#pragma once
// The line under each calibration tab's controls that says what happened: a result summary,
// or an error in the app's warning colour with the message the core gave verbatim (it names
// the file, the column and what is missing), so the operator can fix the input.
#include <QLabel>

namespace sma::gui {

class StatusMessage : public QLabel {
    Q_OBJECT
public:
    explicit StatusMessage(QWidget* parent = nullptr);
    void showError(const QString& text);
    void showInfo(const QString& text);
    bool isError() const { return error_; }

private:
    bool error_ = false;
};

} // namespace sma::gui
