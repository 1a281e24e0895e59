#include "cli/calibrate_batch.h"

#include <algorithm>
#include <iostream>

#include "cli/arg_parser.h"
#include "cli/batch_table.h"
#include "cli/cli_output.h"
#include "cli/progress_bar.h"
#include "io/number_format.h"
#include "io/recording_inputs.h"

namespace sma::cli {
namespace {

struct Row {
    std::string in;
    json::Value result;  // null: skipped
    std::string error;
};

std::string scalarText(const json::Value& v) {
    if (v.isNumber()) return formatShortest(v.asNumber());
    if (v.isString()) return v.asString();
    if (v.isBool()) return v.asBool() ? "1" : "0";
    return {};
}

std::vector<std::string> warningsOf(const json::Value& result) {
    std::vector<std::string> out;
    if (const json::Value* w = result.find("warnings"); w && w->isArray())
        for (const auto& x : w->asArray())
            if (x.isString()) out.push_back(x.asString());
    return out;
}

// The CSV: "in", every top-level scalar of the results (first-seen order), warnings, error.
void writeCsv(const std::string& path, const std::vector<Row>& rows) {
    std::vector<std::string> cols{"in"};
    for (const auto& r : rows)
        if (r.result.isObject())
            for (const auto& [k, v] : r.result.asObject())
                if (!v.isArray() && !v.isObject() && k != "in" && std::find(cols.begin(), cols.end(), k) == cols.end())
                    cols.push_back(k);
    cols.push_back("warnings");
    cols.push_back("error");
    BatchTable t(cols);
    for (const auto& r : rows) {
        std::vector<std::pair<std::string, std::string>> cells{{"in", r.in}, {"error", r.error}};
        if (r.result.isObject())
            for (const auto& [k, v] : r.result.asObject())
                if (!v.isArray() && !v.isObject() && k != "in") cells.emplace_back(k, scalarText(v));
        std::string w;
        for (const auto& x : warningsOf(r.result)) w += (w.empty() ? "" : "; ") + x;
        cells.emplace_back("warnings", w);
        t.addRow(cells);
    }
    t.write(path);
}

void printJsonRows(const std::vector<Row>& rows, const std::vector<std::string>& notes) {
    json::Array jr, js, jw;
    for (const auto& r : rows) {
        if (!r.error.empty()) {
            json::Value o;
            o.set("in", r.in);
            o.set("error", r.error);
            js.push_back(o);
            continue;
        }
        json::Value o = r.result;
        o.set("in", r.in);
        for (const auto& w : warningsOf(r.result)) jw.emplace_back(w);
        jr.push_back(o);
    }
    for (const auto& n : notes) jw.emplace_back(n);
    json::Value j;
    j.set("recordings", static_cast<double>(jr.size()));
    j.set("rows", jr);
    j.set("skipped", js);
    j.set("warnings", jw);
    printJson(j);
}

void printTable(const std::string& cmd, const std::vector<Row>& rows, const std::vector<std::string>& keys) {
    std::size_t width = 9, analysed = 0;
    for (const auto& r : rows) {
        width = std::max(width, std::min<std::size_t>(r.in.size(), 48));
        analysed += r.error.empty() ? 1 : 0;
    }
    std::cout << cmd.substr(cmd.rfind(' ') + 1) << " of " << analysed << " recording(s)"
              << (analysed < rows.size() ? ", " + std::to_string(rows.size() - analysed) + " skipped" : "") << "\n  "
              << std::string("recording").append(width - 9, ' ');
    for (const auto& k : keys) std::cout << "  " << std::string(std::max<std::size_t>(k.size(), 12) - k.size(), ' ') << k;
    std::cout << "\n";
    for (const auto& r : rows) {
        if (!r.error.empty()) continue;
        std::string in = r.in.size() > width ? "..." + r.in.substr(r.in.size() - width + 3) : r.in;
        in.resize(width, ' ');
        std::cout << "  " << in;
        for (const auto& k : keys) {
            const json::Value* v = r.result.find(k);
            const std::string s = !v || v->isNull() ? "-" : v->isNumber() ? formatBrief(v->asNumber()) : scalarText(*v);
            const std::size_t w = std::max<std::size_t>(k.size(), 12);
            std::cout << "  " << std::string(s.size() < w ? w - s.size() : 0, ' ') << s;
        }
        std::cout << (warningsOf(r.result).empty() ? "" : "  !") << "\n";
    }
}

} // namespace

bool isBatch(const std::vector<std::string>& ins) { return ins.size() > 1 || expandRecordingInputs(ins).batch; }

int calibrateBatch(const std::string& cmd, const ArgParser& ap, const std::vector<std::string>& ins,
                   const std::vector<std::string>& tableKeys, const CalibrateOne& one) {
    const bool json = ap.isSet("json");
    const RecordingInputs inputs = expandRecordingInputs(ins);
    if (!json)
        for (const auto& n : inputs.notes) std::cerr << "note: " << n << "\n";
    std::vector<Row> rows;
    for (const auto& p : inputs.problems) rows.push_back({p.path, json::Value(), p.path + ": " + p.message});
    ProgressBar bar(cmd.substr(cmd.rfind(' ') + 1), true);
    for (std::size_t i = 0; i < inputs.files.size(); ++i) {
        const std::string& file = inputs.files[i];
        bar.update(double(i) / double(inputs.files.size()),
                   std::to_string(i + 1) + "/" + std::to_string(inputs.files.size()) + " " + file);
        try {
            rows.push_back({file, one(file), {}});
        } catch (const UsageError&) {
            throw;
        } catch (const std::exception& e) {
            const std::string what = e.what();
            rows.push_back({file, json::Value(), what.rfind(file, 0) == 0 ? what : file + ": " + what});
        }
    }
    bar.finish();
    if (!json)
        for (const auto& r : rows)
            for (const auto& w : warningsOf(r.result)) std::cerr << "warning: " << w << "\n";
    bool anySkipped = false;
    for (const auto& r : rows)
        if (!r.error.empty()) {
            std::cerr << "skipped: " << r.error << "\n";
            anySkipped = true;
        }
    if (auto out = ap.maybe("out")) {
        try {
            writeCsv(*out, rows);
        } catch (const std::exception& e) {
            std::cerr << "error: " << e.what() << "\n";
            return kInputError;
        }
    }
    if (json) printJsonRows(rows, inputs.notes);
    else printTable(cmd, rows, tableKeys);
    return anySkipped ? kInputError : kOk;
}

} // namespace sma::cli
