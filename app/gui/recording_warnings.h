#pragma once
// What the recording reader repaired in a file (e.g. a last line cut off by a crash, dropped),
// shown with the file wherever the GUI opens one, so nothing is dropped without notice.
#include <QLabel>
#include <QString>

#include <string>
#include <vector>

namespace sma::gui {

// `text` followed by one "⚠ warning" line per warning (just `text` when there are none).
QString withWarnings(const QString& text, const std::vector<std::string>& warnings);

// Shows withWarnings(text, warnings) in `label`, in the warning colour when there are any,
// with the warnings alone as its tooltip.
void showWithWarnings(QLabel* label, const QString& text, const std::vector<std::string>& warnings);

} // namespace sma::gui
