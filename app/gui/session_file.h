#pragma once
// A saved session (File > Save session): the run settings (app::SessionSettings) and the
// GUI's state - every view's window and axis modes, the XY views, the dock layout, theme
// and line width - in one JSON file. The session.json a run writes next to its recording
// opens the same way (it has the settings and no GUI state). Preferences (QSettings) and
// recorded data are kept apart from it.
#include <QJsonObject>
#include <QString>

#include "app/session/session_settings.h"

namespace sma::gui {

struct SessionFile {
    app::SessionSettings settings;
    QJsonObject gui; // empty for a run's session.json
};

// Throws std::runtime_error / std::invalid_argument naming the file and the field.
void writeSessionFile(const QString& path, const SessionFile& s);
SessionFile readSessionFile(const QString& path);

// The GUI state between QJson and the program's JSON model, converted in memory (keys in
// QJsonObject's sorted order; a non-object converts to an empty object).
QJsonObject toQJson(const json::Value& v);
json::Value fromQJson(const QJsonObject& o);

} // namespace sma::gui
