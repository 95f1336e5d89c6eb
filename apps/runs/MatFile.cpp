#include "MatFile.h"

#include <fcntl.h>
#include <matio.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "models/Files.h"
#include "models/Text.h"
#include "models/TimeSeries.h"

namespace fs = std::filesystem;

namespace vrths {

const char* const kMatFileName = "results.mat";

bool writesMat(const Config& cfg) { return cfg.getFlag("output.mat"); }

namespace {

// MATLAB's and Octave's keywords: neither takes one as a variable or field name.
const std::set<std::string>& keywords() {
    static const std::set<std::string> k = [] {
        const std::vector<std::string> words = split(
            "break case catch classdef continue do else elseif end end_try_catch end_unwind_protect "
            "endclassdef endenumeration endevents endfor endfunction endif endmethods endparfor "
            "endproperties endspmd endswitch endwhile enumeration events for function global if methods "
            "otherwise parfor persistent properties return spmd switch try until unwind_protect "
            "unwind_protect_cleanup while",
            ' ');
        return std::set<std::string>(words.begin(), words.end());
    }();
    return k;
}

constexpr size_t kMaxName = 63;  // MATLAB's namelengthmax

/// name's MATLAB name made unique among `taken` (one struct's or one
/// file's): the later of two equal ones gets _2, _3, ...
std::string uniqueName(const std::string& name, std::set<std::string>& taken) {
    const std::string base = matlabName(name);
    std::string n = base;
    for (int i = 2; taken.count(n); ++i) {
        const std::string suffix = "_" + std::to_string(i);
        n = base.substr(0, kMaxName - suffix.size()) + suffix;
    }
    taken.insert(n);
    return n;
}

/// UTF-8 to the UTF-16 code units MATLAB keeps its characters in (a byte
/// that is not valid UTF-8 becomes U+FFFD).
std::vector<uint16_t> utf16(const std::string& s) {
    std::vector<uint16_t> out;
    size_t i = 0;
    while (i < s.size()) {
        const auto b = static_cast<unsigned char>(s[i]);
        const size_t more = b < 0x80 ? 0 : (b >> 5) == 6 ? 1 : (b >> 4) == 14 ? 2 : (b >> 3) == 30 ? 3 : 4;
        uint32_t c = more == 0 ? b : more == 1 ? (b & 0x1fu) : more == 2 ? (b & 0x0fu) : (b & 0x07u);
        bool ok = more < 4 && i + more < s.size();
        for (size_t j = 1; ok && j <= more; ++j) {
            const auto cb = static_cast<unsigned char>(s[i + j]);
            ok = (cb >> 6) == 2;
            c = (c << 6) | (cb & 0x3fu);
        }
        if (!ok || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) {
            out.push_back(0xFFFD);
            ++i;
            continue;
        }
        if (c >= 0x10000) {
            c -= 0x10000;
            out.push_back(uint16_t(0xD800 + (c >> 10)));
            out.push_back(uint16_t(0xDC00 + (c & 0x3ff)));
        } else {
            out.push_back(uint16_t(c));
        }
        i += more + 1;
    }
    return out;
}

// --- variables (matio copies the data of every variable made here) -----------

/// An items.size() x 1 (column) or 1 x items.size() matrix, 0 x 0 when empty.
template <class T>
matvar_t* matrix(const char* name, matio_classes type, matio_types data, std::vector<T> items, bool column) {
    size_t dims[2] = {column ? items.size() : 1, column ? 1 : items.size()};
    if (items.empty()) {
        dims[0] = dims[1] = 0;
        items.resize(1);  // data to point at
    }
    return Mat_VarCreate(name, type, data, 2, dims, items.data(), 0);
}

matvar_t* doubles(const char* name, const std::vector<double>& v, bool column) {
    return matrix(name, MAT_C_DOUBLE, MAT_T_DOUBLE, v, column);
}

matvar_t* scalar(const char* name, double x) { return doubles(name, {x}, false); }

matvar_t* logical(const char* name, bool b) {
    size_t dims[2] = {1, 1};
    unsigned char v = b ? 1 : 0;
    return Mat_VarCreate(name, MAT_C_UINT8, MAT_T_UINT8, 2, dims, &v, MAT_F_LOGICAL);
}

matvar_t* chars(const char* name, const std::string& s) {
    return matrix(name, MAT_C_CHAR, MAT_T_UINT16, utf16(s), false);
}

/// A cell array of the variables (which it then owns), rows x 1 or 1 x n.
matvar_t* cell(const char* name, std::vector<matvar_t*> items, bool column) {
    return matrix(name, MAT_C_CELL, MAT_T_CELL, std::move(items), column);
}

matvar_t* texts(const char* name, const std::vector<std::string>& v) {
    std::vector<matvar_t*> items;
    for (const auto& s : v) items.push_back(chars(nullptr, s));
    return cell(name, std::move(items), true);
}

/// A 1 x n struct array with the given fields (their MATLAB names made
/// unique); value(i, f) makes element i's field f.
template <class Value>
matvar_t* structArray(const char* name, size_t n, const std::vector<std::string>& fields, Value value) {
    std::set<std::string> names;
    std::vector<std::string> mapped;
    for (const auto& f : fields) mapped.push_back(uniqueName(f, names));
    std::vector<const char*> fieldNames;
    for (const auto& m : mapped) fieldNames.push_back(m.c_str());
    size_t dims[2] = {1, n};
    matvar_t* s = Mat_VarCreateStruct(name, 2, dims, fieldNames.empty() ? nullptr : fieldNames.data(),
                                      unsigned(fieldNames.size()));
    if (!s) throw std::runtime_error("libmatio cannot make the struct " + std::string(name ? name : ""));
    for (size_t i = 0; i < n; ++i)
        for (size_t f = 0; f < fields.size(); ++f) Mat_VarSetStructFieldByIndex(s, f, i, value(i, f));
    return s;
}

matvar_t* fromJson(const char* name, const nlohmann::ordered_json& j) {
    using J = nlohmann::ordered_json;
    if (j.is_null()) return scalar(name, NAN);
    if (j.is_boolean()) return logical(name, j.get<bool>());
    if (j.is_number()) return scalar(name, j.get<double>());
    if (j.is_string()) return chars(name, j.get<std::string>());
    if (j.is_object()) {
        std::vector<std::string> fields;
        for (const auto& [k, v] : j.items()) fields.push_back(k);
        return structArray(name, 1, fields,
                           [&](size_t, size_t f) { return fromJson(nullptr, j.at(fields[f])); });
    }
    // An array: numbers -> a row vector, booleans -> a logical row, objects
    // with the same keys -> a struct array, anything else -> a cell row.
    bool numbers = true, objects = !j.empty();
    for (const J& e : j) {
        numbers = numbers && (e.is_number() || e.is_null());
        objects = objects && e.is_object() && e.size() == j.front().size();
    }
    if (numbers) {
        std::vector<double> v;
        for (const J& e : j) v.push_back(e.is_null() ? NAN : e.get<double>());
        return doubles(name, v, false);
    }
    if (objects) {
        std::vector<std::string> fields;
        for (const auto& [k, v] : j.front().items()) fields.push_back(k);
        for (const J& e : j)
            for (const auto& f : fields) objects = objects && e.contains(f);
        if (objects)
            return structArray(name, j.size(), fields,
                               [&](size_t i, size_t f) { return fromJson(nullptr, j[i].at(fields[f])); });
    }
    std::vector<matvar_t*> items;
    for (const J& e : j) items.push_back(fromJson(nullptr, e));
    return cell(name, std::move(items), false);
}

/// A configuration value typed as its declaration says (as Python's Config reads it back).
matvar_t* configValue(const Config& cfg, const ParamSpec& s) {
    switch (s.type) {
        case ParamType::Real:  // `auto` where the key takes it (table.scale) stays text
            if (cfg.getString(s.key) == "auto") return chars(nullptr, "auto");
            return scalar(nullptr, cfg.getReal(s.key));
        case ParamType::Int:
            return scalar(nullptr, double(cfg.getInt(s.key)));
        case ParamType::RealList:
            return doubles(nullptr, cfg.getRealList(s.key), false);
        default:
            return chars(nullptr, cfg.getString(s.key));
    }
}

/// The columns of a time series as a struct (the standard model's run).
matvar_t* seriesStruct(const char* name, const TimeSeries& ts) {
    return structArray(name, 1, ts.columns(),
                       [&ts](size_t, size_t c) { return doubles(nullptr, ts.get(ts.columns()[c]), true); });
}

/// A MAT-file written whole: to PATH.part and renamed to PATH when it is
/// complete, or for a PATH written through (a device, a FIFO:
/// models/Files.h outputTargetOf) to a temporary file, which libmatio can
/// seek in, copied to PATH at the end.
class MatOut {
public:
    explicit MatOut(const std::string& path) : m_path(path), m_target(outputTargetOf(path)) {
        if (m_target.writeThrough) {
            std::string name = (fs::temp_directory_path() / "vrths_matXXXXXX").string();
            const int fd = ::mkstemp(name.data());
            if (fd < 0) fail("cannot create a temporary file for");
            ::close(fd);
            m_part = name;
        } else {
            m_part = m_target.written();
            std::remove(m_part.c_str());
        }
        m_mat = Mat_CreateVer(m_part.c_str(), nullptr, MAT_FT_MAT5);
        if (!m_mat) fail("cannot create");
    }
    ~MatOut() {
        if (m_mat) Mat_Close(m_mat);
        if (!m_committed) std::remove(m_part.c_str());
    }
    /// Writes the variable (null: libmatio could not make it) and frees it.
    void write(matvar_t* v, const std::string& what) {
        if (!v) fail("cannot make the variable " + what + " for");
        const int rc = Mat_VarWrite(m_mat, v, MAT_COMPRESSION_ZLIB);
        Mat_VarFree(v);
        if (rc != 0) fail("cannot write " + what + " to");
    }
    void commit() {
        const int rc = Mat_Close(m_mat);
        m_mat = nullptr;
        if (rc != 0) fail("cannot write");
        if (m_target.writeThrough) {
            const std::string bytes = readFile(m_part, "output.mat");
            std::remove(m_part.c_str());
            writeFileAtomically(m_path, bytes);  // written through, a write error naming PATH
            m_committed = true;
            return;
        }
        // The data on disk before the name: a crash leaves the old file or the whole new one.
        const int fd = ::open(m_part.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) fail("cannot write");
        try {
            finishOutput(fd, m_target);
        } catch (...) {
            std::remove(m_part.c_str());
            throw;
        }
        m_committed = true;
    }

private:
    [[noreturn]] void fail(const std::string& what) {
        const int e = errno;
        if (m_mat) Mat_Close(m_mat);
        m_mat = nullptr;
        if (!m_part.empty()) std::remove(m_part.c_str());
        m_committed = true;  // nothing left to remove
        throw std::runtime_error(what + " " + m_path +
                                 (e ? std::string(": ") + std::strerror(e) : std::string()));
    }
    std::string m_path, m_part;
    OutputTarget m_target;
    mat_t* m_mat = nullptr;
    bool m_committed = false;
};

}  // namespace

std::string matlabName(const std::string& name) {
    std::string n;
    for (char ch : name) {
        const auto c = static_cast<unsigned char>(ch);
        n += (std::isalnum(c) && c < 0x80) || c == '_' ? ch : '_';
    }
    if (n.empty() || !std::isalpha(static_cast<unsigned char>(n[0]))) n = "x" + n;
    if (keywords().count(n)) n += "_";
    if (n.size() > kMaxName) n.resize(kMaxName);
    return n;
}

std::string columnUnit(const std::string& column) {
    static const std::vector<std::pair<const char*, const char*>> exact{
        {"t", "s"},        {"valve_saturated", "-"}, {"dropped", "-"}, {"overrun", "-"}, {"x_vehicle", "m"},
        {"y_ref", "m"},    {"irregularity", "m"},    {"d_e", "m"},     {"d_hat", "m"},   {"xhat_x", "m"},
        {"xhat_v", "m/s"}, {"xhat_a", "m/s^2"},      {"p_load", "Pa"}, {"f_e", "N"},     {"f_frame", "N"}};
    std::string c = column;
    const std::string meas = "_meas";
    if (c.size() > meas.size() && c.compare(c.size() - meas.size(), meas.size(), meas) == 0)
        c.resize(c.size() - meas.size());  // a sensor reading: the unit of what it reads
    for (const auto& [name, unit] : exact)
        if (c == name) return unit;
    // By the quantity's prefix (x_table, a_carbody, F_I, midspan_2, u_r, ...).
    static const std::vector<std::pair<const char*, const char*>> prefixes{
        {"x_", "m"},   {"u_", "m"},     {"y_", "m"}, {"midspan_", "m"},
        {"v_", "m/s"}, {"a_", "m/s^2"}, {"F_", "N"}, {"p_", "Pa"}};
    for (const auto& [prefix, unit] : prefixes)
        if (c.rfind(prefix, 0) == 0) return unit;
    return "";
}

void writeRunMat(const std::string& path, const RunResult& result, const Config& cfg, bool withSeries) {
    MatOut mat(path);
    mat.write(chars("kind", "run"), "kind");
    const TimeSeries& ts = result.series();
    std::vector<std::string> columns = withSeries ? ts.columns() : std::vector<std::string>{};
    mat.write(texts("columns", columns), "columns");
    std::set<std::string> names{"kind", "columns", "units", "metrics", "config", "standard"};
    std::vector<std::string> variables;
    for (const auto& c : columns) {
        variables.push_back(uniqueName(c, names));
        mat.write(doubles(variables.back().c_str(), ts.get(c), true), c);
    }
    mat.write(structArray("units", 1, variables,
                          [&](size_t, size_t c) { return chars(nullptr, columnUnit(columns[c])); }),
              "units");
    mat.write(fromJson("metrics", result.metrics.json()), "metrics");
    std::vector<const ParamSpec*> specs;
    std::vector<std::string> keys;
    for (const ParamSpec& s : parameterSpecs())
        if (cfg.has(s.key)) {
            specs.push_back(&s);
            keys.push_back(s.key);
        }
    mat.write(structArray("config", 1, keys, [&](size_t, size_t k) { return configValue(cfg, *specs[k]); }),
              "config");
    if (withSeries && result.standard)
        mat.write(seriesStruct("standard", result.standard->series), "standard");
    mat.commit();
}

void writeTableMat(const std::string& path, const std::vector<MatColumn>& columns) {
    MatOut mat(path);
    mat.write(chars("kind", "sweep"), "kind");
    std::vector<std::string> header;
    for (const auto& c : columns) header.push_back(c.name);
    mat.write(texts("columns", header), "columns");
    std::set<std::string> names{"kind", "columns"};
    for (const auto& c : columns) {
        const std::string v = uniqueName(c.name, names);
        mat.write(!c.isText ? doubles(v.c_str(), c.numbers, true) : texts(v.c_str(), c.text), c.name);
    }
    mat.commit();
}

}  // namespace vrths
