#include "app/gui/session_file.h"

#include <QJsonArray>
#include <QJsonValue>

#include <cmath>
#include <stdexcept>

namespace sma::gui {

namespace {

// One value at a time, in memory. JSON has no NaN or infinity: a non-finite number becomes
// null, as json::dump writes it.
QJsonValue toQJsonValue(const json::Value& v) {
    switch (v.type()) {
    case json::Type::Null: return QJsonValue(QJsonValue::Null);
    case json::Type::Bool: return QJsonValue(v.asBool());
    case json::Type::Number:
        return std::isfinite(v.asNumber()) ? QJsonValue(v.asNumber()) : QJsonValue(QJsonValue::Null);
    case json::Type::String: return QJsonValue(QString::fromStdString(v.asString()));
    case json::Type::Array: {
        QJsonArray a;
        for (const json::Value& e : v.asArray()) a.append(toQJsonValue(e));
        return a;
    }
    case json::Type::Object: return toQJson(v);
    }
    return QJsonValue(QJsonValue::Null);
}

json::Value fromQJsonValue(const QJsonValue& q) {
    switch (q.type()) {
    case QJsonValue::Bool: return json::Value(q.toBool());
    case QJsonValue::Double: return json::Value(q.toDouble());
    case QJsonValue::String: return json::Value(q.toString().toStdString());
    case QJsonValue::Array: {
        json::Value a = json::Array{};
        for (const QJsonValue& e : q.toArray()) a.push_back(fromQJsonValue(e));
        return a;
    }
    case QJsonValue::Object: return fromQJson(q.toObject());
    case QJsonValue::Null:
    case QJsonValue::Undefined: break;
    }
    return json::Value();
}

} // namespace

QJsonObject toQJson(const json::Value& v) {
    QJsonObject o;
    if (!v.isObject()) return o;
    for (const auto& [key, value] : v.asObject()) o.insert(QString::fromStdString(key), toQJsonValue(value));
    return o;
}

json::Value fromQJson(const QJsonObject& o) {
    json::Value v = json::Object{};
    for (auto it = o.begin(); it != o.end(); ++it) v.set(it.key().toStdString(), fromQJsonValue(it.value()));
    return v;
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
