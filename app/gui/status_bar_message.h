#pragma once
// The status bar's transient message ("running on …", "written: …"). QStatusBar draws its own
// messages under the permanent labels and clips them there, without an ellipsis, and the
// labels (the learned parameters, the recording path) grow while a run goes on. This label
// takes the room they leave (it is the bar's stretching normal widget), elides the message to
// that room again whenever the room changes, and keeps the whole text as its tooltip.
#include <QLabel>
#include <QTimer>

namespace sma::gui {

class StatusBarMessage : public QLabel {
    Q_OBJECT
public:
    explicit StatusBarMessage(QWidget* parent = nullptr);
    // Shows text for timeoutMs (0: until the next message).
    void showMessage(const QString& text, int timeoutMs);
    void clearMessage();
    QString fullText() const { return full_; }

protected:
    void resizeEvent(QResizeEvent* e) override;

private:
    void elide();
    QString full_;
    QTimer expiry_;
};

} // namespace sma::gui
