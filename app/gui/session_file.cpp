#include "app/gui/session_file.h"

#include <QJsonDocument>

#include <stdexcept>

namespace sma::gui {

QJsonObject toQJson(const json::Value& v) {
    return QJsonDocument::fromJson(QByteArray::fromStdString(json::dump(v, -1))).object();
}

json::Value fromQJson(const QJsonObject& o) {
    return json::parse(QJsonDocument(o).toJson(QJsonDocument::Compact).toStdString());
}

void writeSessionFile(const QString& path, const SessionFile& s) {
    json::Value j;
    j.set("format", "smasense-session");
    j.set("format_version", 1);
    j.set("settings", s.settings.toJson());
    if (!s.gui.isEmpty()) j.set("gui", fromQJson(s.gui));
    json::writeFile(path.toStdString(), j);
}

SessionFile readSessionFile(const QString& path) {
    const json::Value j = json::parseFile(path.toStdString(), InputKind::SessionFile);
    const std::string where = path.toStdString();
    const json::Value* f = j.find("format");
    if (!f || !f->isString() || f->asString() != "smasense-session")
        throw std::invalid_argument(where + ": not a SMA SelfSense session (\"format\" must be \"smasense-session\")");
    const json::Value* s = j.find("settings");
    if (!s) throw std::invalid_argument(where + ": settings: missing");
    SessionFile out;
    try {
        out.settings = app::SessionSettings::fromJson(*s);
    } catch (const std::exception& e) {
        throw std::invalid_argument(where + ": " + e.what());
    }
    if (const json::Value* g = j.find("gui"); g && g->isObject()) out.gui = toQJson(*g);
    return out;
}

} // namespace sma::gui
