// The parameter tables of the documentation against `vrths config`.
//
// The independent result is the binary itself: `vrths config` prints every
// registered key with its default as INI (`key = value` under `[section]`
// headers, `#` comments carrying the help text and unit). The test reads the
// Markdown tables of README.md and docs/*.md whose first header cell is
// `key` (or `plug-in key`, for keys a plug-in adds) and checks, both ways:
//   - every key in such a table exists in `vrths config`, and the default in
//     the table's second column equals the printed value (numerically when
//     both parse as numbers or lists of numbers, else as text);
//   - every key `vrths config` prints appears in some table, so a new
//     parameter cannot stay undocumented.
// Table rows may name several keys ("`chirp.f0`, `chirp.f1` | 0.1, 5"): the
// default cell then holds one value for all of them or one value each,
// comma-separated. In a default cell, backticks and parenthesized remarks
// ("0 (= `table.platen_mass`)") are ignored, and U+2212 minus signs count
// as '-'. `plug-in key` tables are checked when VRTHS_PLUGIN (the example
// plug-in) is defined, against `vrths config --plugin VRTHS_PLUGIN`.
//
// Self-contained: needs VRTHS_BINARY (the vrths binary) and the repository
// root, VRTHS_SOURCE_DIR (derived from this file's path when not defined).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#ifndef VRTHS_BINARY
#error "VRTHS_BINARY must name the vrths binary"
#endif

namespace {

namespace fs = std::filesystem;

fs::path sourceDir() {
#ifdef VRTHS_SOURCE_DIR
    return fs::path(VRTHS_SOURCE_DIR);
#else
    return fs::absolute(fs::path(__FILE__)).parent_path().parent_path();
#endif
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return "";
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> parts;
    std::string cur;
    for (char c : s) {
        if (c == sep) {
            parts.push_back(trim(cur));
            cur.clear();
        } else {
            cur += c;
        }
    }
    parts.push_back(trim(cur));
    return parts;
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

/// One key as `vrths config` prints it.
struct PrintedKey {
    std::string value;
    std::string help;  // the comment lines just above it
};

struct ConfigOutput {
    int status = -1;
    std::string text;
    std::map<std::string, PrintedKey> keys;  // dotted name -> value, help
};

/// Runs `VRTHS_BINARY config [extra]` and parses its INI output.
ConfigOutput runConfig(const std::string& extra) {
    ConfigOutput out;
    const std::string command = std::string("\"") + VRTHS_BINARY + "\" config" + extra + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return out;
    char buffer[4096];
    size_t n;
    while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) out.text.append(buffer, n);
    const int raw = pclose(pipe);
    out.status = (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;

    std::istringstream in(out.text);
    std::string line, section, help;
    while (std::getline(in, line)) {
        const std::string t = trim(line);
        if (t.empty()) {
            help.clear();
        } else if (t[0] == '#') {
            help += (help.empty() ? "" : " ") + trim(t.substr(1));
        } else if (t.front() == '[' && t.back() == ']') {
            section = trim(t.substr(1, t.size() - 2));
            help.clear();
        } else if (const auto eq = t.find('='); eq != std::string::npos) {
            const std::string key = trim(t.substr(0, eq));
            const std::string name = section.empty() ? key : section + "." + key;
            out.keys[name] = {trim(t.substr(eq + 1)), help};
            help.clear();
        }
    }
    return out;
}

const ConfigOutput& coreConfig() {
    static const ConfigOutput c = runConfig("");
    return c;
}

#ifdef VRTHS_PLUGIN
const ConfigOutput& pluginConfig() {
    static const ConfigOutput c = runConfig(std::string(" --plugin \"") + VRTHS_PLUGIN + "\"");
    return c;
}
#endif

/// One key of one documentation table row.
struct DocumentedKey {
    std::string key;
    std::string value;  // the documented default, normalized
    std::string where;  // file:line
    bool plugin = false;
};

/// The cells of a Markdown table row (`\|` is a literal bar inside a cell).
std::vector<std::string> tableCells(const std::string& line) {
    std::vector<std::string> cells;
    std::string cur;
    std::string t = trim(line);
    if (!t.empty() && t.front() == '|') t.erase(0, 1);
    if (!t.empty() && t.back() == '|' && !(t.size() >= 2 && t[t.size() - 2] == '\\')) t.pop_back();
    for (size_t i = 0; i < t.size(); ++i) {
        if (t[i] == '\\' && i + 1 < t.size() && t[i + 1] == '|') {
            cur += '|';
            ++i;
        } else if (t[i] == '|') {
            cells.push_back(trim(cur));
            cur.clear();
        } else {
            cur += t[i];
        }
    }
    cells.push_back(trim(cur));
    return cells;
}

bool isSeparatorRow(const std::vector<std::string>& cells) {
    for (const auto& c : cells)
        if (c.find_first_not_of("-: ") != std::string::npos || c.find('-') == std::string::npos) return false;
    return !cells.empty();
}

/// The backticked names in a cell.
std::vector<std::string> backticked(const std::string& cell) {
    std::vector<std::string> names;
    size_t pos = 0;
    while ((pos = cell.find('`', pos)) != std::string::npos) {
        const size_t end = cell.find('`', pos + 1);
        if (end == std::string::npos) break;
        names.push_back(cell.substr(pos + 1, end - pos - 1));
        pos = end + 1;
    }
    return names;
}

/// A default cell without backticks and parenthesized remarks, U+2212 as '-'.
std::string normalizeDefault(const std::string& cell) {
    std::string s;
    int depth = 0;
    for (size_t i = 0; i < cell.size(); ++i) {
        const char c = cell[i];
        if (c == '(') {
            ++depth;
        } else if (c == ')' && depth > 0) {
            --depth;
        } else if (depth == 0 && c != '`') {
            if (cell.compare(i, 3, "\xE2\x88\x92") == 0) {  // U+2212 minus sign
                s += '-';
                i += 2;
            } else {
                s += c;
            }
        }
    }
    return trim(s);
}

bool looksLikeKey(const std::string& k) {
    if (k.empty()) return false;
    for (char c : k)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.')) return false;
    return true;
}

/// Every key of every parameter table in README.md and docs/*.md; rows that
/// cannot be read are reported in `problems`.
std::vector<DocumentedKey> documentedKeys(std::vector<std::string>& problems) {
    std::vector<fs::path> files{sourceDir() / "README.md"};
    std::vector<fs::path> docs;
    if (fs::is_directory(sourceDir() / "docs"))
        for (const auto& e : fs::directory_iterator(sourceDir() / "docs"))
            if (e.path().extension() == ".md") docs.push_back(e.path());
    std::sort(docs.begin(), docs.end());
    files.insert(files.end(), docs.begin(), docs.end());

    std::vector<DocumentedKey> keys;
    for (const auto& file : files) {
        std::ifstream in(file);
        if (!in) {
            problems.push_back("cannot read " + file.string());
            continue;
        }
        const std::string name = fs::relative(file, sourceDir()).string();
        std::string line;
        int lineNo = 0;
        enum { Outside, Header, Body, Skip } state = Outside;
        bool plugin = false;
        while (std::getline(in, line)) {
            ++lineNo;
            const std::string t = trim(line);
            if (t.empty() || t[0] != '|') {
                state = Outside;
                continue;
            }
            const auto cells = tableCells(t);
            if (state == Outside) {
                const std::string head = lower(cells[0]);
                if ((head == "key" || head == "plug-in key") && cells.size() >= 2 &&
                    lower(cells[1]) == "default") {
                    state = Header;
                    plugin = head == "plug-in key";
                } else {
                    state = Skip;
                }
                continue;
            }
            if (state == Skip) continue;
            if (state == Header) {
                state = Body;
                if (isSeparatorRow(cells)) continue;
            }
            const std::string where = name + ":" + std::to_string(lineNo);
            if (cells.size() < 2) {
                problems.push_back(where + ": a parameter-table row without a default column");
                continue;
            }
            const auto names = backticked(cells[0]);
            if (names.empty()) {
                problems.push_back(where + ": a parameter-table row without a `key` in its first column");
                continue;
            }
            const std::string value = normalizeDefault(cells[1]);
            std::vector<std::string> values{value};
            if (names.size() > 1) values = split(value, ',');
            if (values.size() != 1 && values.size() != names.size()) {
                problems.push_back(where + ": " + std::to_string(names.size()) + " keys but " +
                                   std::to_string(values.size()) + " defaults ('" + value + "')");
                continue;
            }
            for (size_t i = 0; i < names.size(); ++i) {
                if (!looksLikeKey(names[i])) {
                    problems.push_back(where + ": `" + names[i] + "` is not a parameter name");
                    continue;
                }
                keys.push_back({names[i], values.size() == 1 ? values[0] : values[i], where, plugin});
            }
        }
    }
    return keys;
}

/// Parses the whole of s as a finite double.
bool parseNumber(const std::string& s, double& v) {
    if (s.empty()) return false;
    errno = 0;
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return errno == 0 && end == s.c_str() + s.size() && std::isfinite(v);
}

/// Numerically equal lists of numbers, or equal text.
bool sameValue(const std::string& documented, const std::string& printed) {
    const auto a = split(documented, ','), b = split(printed, ',');
    if (a.size() == b.size()) {
        bool numeric = true, equal = true;
        for (size_t i = 0; i < a.size() && numeric; ++i) {
            double x, y;
            numeric = parseNumber(a[i], x) && parseNumber(b[i], y);
            if (numeric && std::abs(x - y) > 1e-12 * std::max(std::abs(x), std::abs(y))) equal = false;
        }
        if (numeric) return equal;
    }
    return documented == printed;
}

void expectConfigRan(const ConfigOutput& c) {
    ASSERT_EQ(c.status, 0) << "`" << VRTHS_BINARY << " config` failed (status " << c.status << "):\n"
                           << c.text;
    ASSERT_FALSE(c.keys.empty()) << "`vrths config` printed no `key = value` lines:\n" << c.text;
}

}  // namespace

TEST(DocsParameters, EveryDocumentedKeyExistsWithTheDefaultVrthsConfigPrints) {
    const ConfigOutput& core = coreConfig();
    expectConfigRan(core);
    std::vector<std::string> problems;
    const auto keys = documentedKeys(problems);
    for (const auto& p : problems) ADD_FAILURE() << p;
    ASSERT_FALSE(keys.empty()) << "no parameter tables (first header cell `key`) found in README.md or docs/";
    for (const auto& d : keys) {
        const ConfigOutput* c = &core;
        if (d.plugin) {
#ifdef VRTHS_PLUGIN
            c = &pluginConfig();
            expectConfigRan(*c);
#else
            continue;  // the plug-in is not available to this build of the test
#endif
        }
        const auto it = c->keys.find(d.key);
        if (it == c->keys.end()) {
            ADD_FAILURE() << d.where << ": documented key `" << d.key << "` is not printed by `vrths config"
                          << (d.plugin ? " --plugin" : "") << "` (renamed or removed?)";
            continue;
        }
        EXPECT_TRUE(sameValue(d.value, it->second.value))
            << d.where << ": key `" << d.key << "` is documented with default '" << d.value
            << "' but `vrths config` prints '" << it->second.value << "'";
    }
}

TEST(DocsParameters, EveryKeyVrthsConfigPrintsIsInADocsTable) {
    std::vector<std::string> problems;
    std::set<std::string> documented;
    for (const auto& d : documentedKeys(problems)) documented.insert(d.key);
    std::vector<const ConfigOutput*> outputs{&coreConfig()};
#ifdef VRTHS_PLUGIN
    outputs.push_back(&pluginConfig());
#endif
    for (const ConfigOutput* c : outputs) {
        expectConfigRan(*c);
        for (const auto& [key, printed] : c->keys)
            if (!documented.count(key))
                ADD_FAILURE() << "key `" << key << "` (default '" << printed.value
                              << "') is printed by `vrths config` but is in no parameter table of README.md "
                                 "or docs/ (add a row to docs/PARAMETERS.md); its help: "
                              << printed.help;
    }
}
