#include "Recording.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "models/Config.h"
#include "models/Text.h"

namespace vrths {

namespace {

// Bounds of the reader: no input makes it allocate more than about
// kMaxRows x 6 doubles plus one line.
constexpr size_t kMaxLineBytes = 64 * 1024;
constexpr size_t kMaxColumns = 4096;
constexpr size_t kMaxRows = 2000000;

/// A part of the input quoted inside a message that quotes the whole of it
/// already (an entry of --units): half of kQuoteChars, so the message stays
/// within 300 characters (tests/fuzz/fuzz_recording.cpp found 330).
std::string quote(const std::string& text) { return "'" + oneLine(text, kQuoteChars / 2) + "'"; }

const std::map<std::string, std::string>& defaultColumns() {
    static const std::map<std::string, std::string> d{
        {"t", "t"}, {"u", "u_cmd"}, {"x", "x_table_meas"}, {"a", "a_table_meas"}, {"F", "F_actuator_meas"}};
    return d;
}

/// Unit names of each quantity and their factors to SI.
const std::map<std::string, double>& unitsOf(const std::string& q) {
    static const std::map<std::string, double> time{{"s", 1.0}, {"ms", 1e-3}};
    static const std::map<std::string, double> length{{"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}, {"um", 1e-6}};
    static const std::map<std::string, double> accel{{"m/s^2", 1.0}, {"mm/s^2", 1e-3}, {"g", 9.80665}};
    static const std::map<std::string, double> force{{"N", 1.0}, {"kN", 1e3}};
    static const std::map<std::string, double> pressure{
        {"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}, {"bar", 1e5}};
    if (q == "t") return time;
    if (q == "u" || q == "x") return length;
    if (q == "a") return accel;
    if (q == "F") return force;
    return pressure;
}

bool isQuantity(const std::string& q) {
    for (const auto& name : recordingQuantities())
        if (name == q) return true;
    return false;
}

/// Splits `text` ("q=value,q=value") into pairs; ConfigError on key.
std::vector<std::pair<std::string, std::string>> assignments(const std::string& key,
                                                             const std::string& text) {
    std::vector<std::pair<std::string, std::string>> out;
    std::set<std::string> seen;
    for (const std::string& item : split(text, ',')) {
        const auto eq = item.find('=');
        if (eq == std::string::npos)
            throw ConfigError(key, oneLine(text, kQuoteChars),
                              "expected QUANTITY=VALUE entries separated by commas, got " + quote(item));
        const std::string q = trim(item.substr(0, eq));
        const std::string v = trim(item.substr(eq + 1));
        if (!isQuantity(q))
            throw ConfigError(key, oneLine(text, kQuoteChars),
                              "unknown quantity " + quote(q) + " (expected t, u, x, a, F or p)");
        if (v.empty()) throw ConfigError(key, oneLine(text, kQuoteChars), q + " has an empty value");
        if (!seen.insert(q).second) throw ConfigError(key, oneLine(text, kQuoteChars), q + " is given twice");
        out.emplace_back(q, v);
    }
    return out;
}

/// One line of at most kMaxLineBytes (without the line break); false at the end.
bool readLine(std::streambuf& in, std::string& line, bool& tooLong) {
    line.clear();
    tooLong = false;
    int c = in.sbumpc();
    if (c == std::char_traits<char>::eof()) return false;
    while (c != std::char_traits<char>::eof() && c != '\n') {
        if (line.size() >= kMaxLineBytes) {
            tooLong = true;
            return true;
        }
        line.push_back(char(c));
        c = in.sbumpc();
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
}

/// The header's field without surrounding double quotes.
std::string unquoted(const std::string& field) {
    if (field.size() >= 2 && field.front() == '"' && field.back() == '"')
        return field.substr(1, field.size() - 2);
    return field;
}

/// The checks of a recording once read (rows, uniform time, a command
/// that moves), its sample period set; `bad(where, why)` makes the error,
/// `rowOf(k)` names sample k.
template <class Bad, class RowOf>
void checkRecording(Recording& r, const ColumnMap& map, const Bad& bad, const RowOf& rowOf) {
    const size_t n = r.t.size();
    if (n < kMinimumRows)
        throw bad("rows", "too short a record: " + std::to_string(n) + " samples, at least " +
                              std::to_string(kMinimumRows) + " needed");
    r.Ts = (r.t.back() - r.t.front()) / double(n - 1);
    const std::string tColumn = "column " + quote(map.names.at("t")) + " (t)";
    if (!(r.Ts > 0)) throw bad("rows", tColumn + " does not increase");
    for (size_t k = 1; k < n; ++k) {
        const double step = r.t[k] - r.t[k - 1];
        if (std::abs(step - r.Ts) > 0.01 * r.Ts) {
            char buf[160];
            std::snprintf(buf, sizeof buf,
                          "%s: step %.6g s from the previous row, the record's step is %.6g s",
                          tColumn.c_str(), step, r.Ts);
            throw bad(rowOf(k), std::string(buf) + " (non-uniform, missing or repeated samples)");
        }
    }
    double lo = r.u.front(), hi = r.u.front();
    for (double v : r.u) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!(hi - lo > 1e-12 * std::max(1.0, std::abs(hi))))
        throw bad("column " + quote(map.names.at("u")) + " (u)",
                  "the command is constant: nothing excites the table");
}

/// The columns to read: quantity -> its name, in the order t, u, x, a, F, p;
/// `has(name)` says whether the record has a column. ConfigError (`bad`) for
/// an absent required one.
template <class Bad, class Has>
std::vector<std::pair<std::string, std::string>> wantedColumns(const ColumnMap& map, const Bad& bad,
                                                               const Has& has, const char* where) {
    std::vector<std::pair<std::string, std::string>> wanted;
    for (const auto& q : recordingQuantities()) {
        const auto it = map.names.find(q);
        if (it == map.names.end()) continue;
        const bool required = q == "t" || q == "u" || q == "x" || map.named.count(q);
        if (!has(it->second)) {
            if (required)
                throw bad(where, "column " + quote(it->second) + " (" + q + ") is not in the " +
                                     (std::string(where) == "row 1" ? "header" : "record") +
                                     (map.named.count(q) ? "" : " (name it with --columns " + q + "=NAME)"));
            continue;
        }
        wanted.emplace_back(q, it->second);
    }
    return wanted;
}

std::vector<double>& destination(Recording& r, const std::string& q) {
    return q == "t" ? r.t : q == "u" ? r.u : q == "x" ? r.x : q == "a" ? r.a : q == "F" ? r.F : r.p;
}

}  // namespace

const std::vector<std::string>& recordingQuantities() {
    static const std::vector<std::string> q{"t", "u", "x", "a", "F", "p"};
    return q;
}

ColumnMap ColumnMap::parse(const std::string& columns, const std::string& units) {
    ColumnMap m;
    m.names = defaultColumns();
    if (!trim(columns).empty())
        for (const auto& [q, name] : assignments("columns", columns)) {
            // The name is printed, written into identified.ini's comment and
            // identified.json: one printable line of valid UTF-8 only.
            if (oneLine(name) != name || name.find('\t') != std::string::npos)
                throw ConfigError("columns", oneLine(columns, kQuoteChars),
                                  q + ": the column name " + quote(name) +
                                      " has control characters or bytes that are not UTF-8");
            m.names[q] = name;
            m.named.insert(q);
        }
    if (!trim(units).empty())
        for (const auto& [q, unit] : assignments("units", units)) {
            const auto& table = unitsOf(q);
            if (const auto it = table.find(unit); it != table.end()) {
                m.scale[q] = it->second;
                continue;
            }
            const auto f = readReal(unit);
            if (!f || *f <= 0) {
                std::string names;
                for (const auto& [n, factor] : table) names += (names.empty() ? "" : ", ") + n;
                throw ConfigError("units", oneLine(units, kQuoteChars),
                                  q + ": unknown unit " + quote(unit) + " (expected " + names +
                                      " or a positive factor to SI)");
            }
            m.scale[q] = *f;
        }
    return m;
}

std::string ColumnMap::describe() const {
    std::string s;
    for (const auto& q : recordingQuantities()) {
        const auto it = names.find(q);
        if (it == names.end()) continue;
        s += (s.empty() ? "" : ",") + q + "=" + it->second;
        if (const auto f = scale.find(q); f != scale.end() && f->second != 1.0)
            s += "*" + formatTable(f->second);
    }
    return s;
}

Recording readRecording(const std::string& path, const ColumnMap& map) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw ConfigError("data", path, "cannot open the file");
    if (!std::filesystem::is_regular_file(path, ec)) throw ConfigError("data", path, "is not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError("data", path, "cannot open the file");
    const std::string file = oneLine(path, kQuoteChars);
    const auto bad = [&](const std::string& where, const std::string& why) {
        return ConfigError("data " + file + ": " + where + ": " + why);
    };

    std::string line;
    bool tooLong = false;
    if (!readLine(*in.rdbuf(), line, tooLong)) throw bad("row 1", "the file is empty (no header row)");
    if (tooLong) throw bad("row 1", "the header is longer than 64 KiB");
    std::vector<std::string> header = split(line, ',');
    if (header.size() > kMaxColumns) throw bad("row 1", "more than 4096 columns");
    for (auto& h : header) h = unquoted(h);
    std::map<std::string, size_t> index;
    for (size_t i = 0; i < header.size(); ++i)
        if (!index.emplace(header[i], i).second)
            throw bad("row 1", "column " + quote(header[i]) + " appears twice in the header");

    // Columns to read: quantity -> (field index, destination).
    Recording r;
    r.source = path;
    std::vector<std::pair<std::string, size_t>> wanted;
    for (const auto& [q, name] : wantedColumns(
             map, bad, [&index](const std::string& c) { return index.count(c) != 0; }, "row 1"))
        wanted.emplace_back(q, index.at(name));
    size_t row = 1;
    while (readLine(*in.rdbuf(), line, tooLong)) {
        ++row;
        const std::string where = "row " + std::to_string(row);
        if (tooLong) throw bad(where, "the line is longer than 64 KiB");
        if (trim(line).empty()) throw bad(where, "an empty line (a missing sample)");
        if (row - 1 > kMaxRows) throw bad(where, "more than 2000000 rows");
        const std::vector<std::string> fields = split(line, ',');
        if (fields.size() != header.size())
            throw bad(where, std::to_string(fields.size()) + " fields, the header has " +
                                 std::to_string(header.size()));
        for (const auto& [q, col] : wanted) {
            const std::string& text = fields[col];
            const std::string column = "column " + quote(header[col]) + " (" + q + ")";
            if (text.empty()) throw bad(where, column + " is empty (a missing sample)");
            const auto v = readReal(text);
            if (!v) {
                const bool number = readReal(text, RealRange::Recorded).has_value();  // inf, nan, 1e999
                throw bad(where, column + ": " + quote(text) +
                                     (number ? " is not a finite number" : " is not a number"));
            }
            const auto f = map.scale.find(q);
            destination(r, q).push_back(f == map.scale.end() ? *v : *v * f->second);
        }
    }
    if (in.bad()) throw ConfigError("data", path, "cannot read the file");

    checkRecording(r, map, bad, [](size_t k) { return "row " + std::to_string(k + 2); });
    return r;
}

Recording recordingOfColumns(const std::string& source,
                             const std::map<std::string, std::vector<double>>& columns,
                             const ColumnMap& map) {
    const std::string name = oneLine(source, kQuoteChars);
    const auto bad = [&](const std::string& where, const std::string& why) {
        return ConfigError("data " + name + ": " + where + ": " + why);
    };
    Recording r;
    r.source = source;
    const auto wanted = wantedColumns(
        map, bad, [&columns](const std::string& c) { return columns.count(c) != 0; }, "columns");
    const size_t n = columns.at(wanted.front().second).size();
    for (const auto& [q, column] : wanted) {
        const std::vector<double>& v = columns.at(column);
        const std::string what = "column " + quote(column) + " (" + q + ")";
        if (v.size() != n)
            throw bad(what, std::to_string(v.size()) + " samples, column " + quote(wanted.front().second) +
                                " has " + std::to_string(n));
        if (n > kMaxRows) throw bad(what, "more than 2000000 samples");
        const auto f = map.scale.find(q);
        std::vector<double>& out = destination(r, q);
        for (size_t k = 0; k < n; ++k) {
            if (!std::isfinite(v[k]))
                throw bad("sample " + std::to_string(k),
                          what + ": " + formatTable(v[k]) + " is not a finite number");
            out.push_back(f == map.scale.end() ? v[k] : v[k] * f->second);
        }
    }
    checkRecording(r, map, bad, [](size_t k) { return "sample " + std::to_string(k); });
    return r;
}

}  // namespace vrths
