#pragma once
// Readable names for the fields of a parameter set. The JSON keys are the file format
// (material.As_C, spring.Ks_N_per_mm) and stay what scripts use; the editor shows the
// operator the thesis symbol, what it is and its unit, with the key and the set's own
// "sources" note in the tooltip.
#include <QString>

#include "json/json_value.h"

namespace sma::ui {

// "As, austenite start (°C)" for "material.As_C"; an unknown key is shown as it is.
QString parameterLabel(const QString& path);
// Title of a top-level section ("material" -> "Material"); unknown ones as they are.
QString parameterSectionTitle(const QString& key);
// Whether a readable name is known for the path (tests keep every builtin field named).
bool hasParameterLabel(const QString& path);
// The tooltip of a field: its JSON path, plus what the set's "sources" says of the field
// or of its section.
QString parameterToolTip(const QString& path, const json::Value& setJson);

} // namespace sma::ui
