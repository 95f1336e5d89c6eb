#include "Config.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "Files.h"
#include "Ini.h"
#include "Parameters.h"
#include "Text.h"

namespace vrths {

// The quoted key and value are clipped (a line of a binary file stays a short
// quote); the whole message is made printable on one line whatever its
// parts (readers quote through oneLine already: this is the net under them).
ConfigError::ConfigError(const std::string& key, const std::string& value, const std::string& reason)
    : std::runtime_error(oneLine("invalid value '" + oneLine(value, kQuoteChars) + "' for " +
                                 oneLine(key, kQuoteChars) + ": " + reason)),
      m_key(key) {}

ConfigError::ConfigError(const std::string& message) : std::runtime_error(oneLine(message)) {}

namespace {

std::vector<ParamSpec>& registry() {
    static std::vector<ParamSpec> specs = builtinParameterSpecs();
    return specs;
}

void checkNumber(const ParamSpec& spec, const std::string& value, double v) {
    if (!std::isfinite(v)) throw ConfigError(spec.key, value, "must be finite");
    if (spec.check == ParamCheck::Positive && !(v > 0)) throw ConfigError(spec.key, value, "must be > 0");
    if (spec.check == ParamCheck::NonNegative && !(v >= 0))
        throw ConfigError(spec.key, value, "must be >= 0");
}

}  // namespace

const std::vector<ParamSpec>& parameterSpecs() { return registry(); }

ConfigError unknownKeyError(const std::string& key, const std::string& where) {
    std::vector<std::string> keys;
    for (const auto& s : registry()) keys.push_back(s.key);
    return ConfigError("unknown key '" + oneLine(key, kQuoteChars) + "'" + where + didYouMean(key, keys));
}

const ParamSpec* findParameter(const std::string& key) {
    for (const auto& s : registry())
        if (s.key == key) return &s;
    return nullptr;
}

void declareParameter(const ParamSpec& spec) {
    if (const ParamSpec* old = findParameter(spec.key)) {
        if (old->type != spec.type)
            throw ConfigError("parameter " + spec.key + " declared twice with different types");
        return;
    }
    registry().push_back(spec);
}

Config::Config() {
    for (const auto& s : registry()) m_values[s.key] = s.defaultValue;
}

bool Config::has(const std::string& key) const { return m_values.count(key) != 0; }

void checkParameterValue(const ParamSpec& spec, const std::string& value) {
    const std::string& key = spec.key;
    switch (spec.type) {
        case ParamType::Real:
            // A real key whose default is `auto` (table.scale) also takes
            // `auto`: its reader resolves it (models/TableScale.h).
            if (spec.defaultValue == "auto") {
                if (value == "auto") break;
                if (!readReal(value)) throw ConfigError(key, value, "expected a number or auto");
            }
            checkNumber(spec, value, parseReal(key, value));
            break;
        case ParamType::Int:
            checkNumber(spec, value, double(parseInteger(key, value)));
            break;
        case ParamType::RealList: {
            const auto v = parseRealList(key, value);
            if (spec.check == ParamCheck::NonEmpty && v.empty())
                throw ConfigError(key, value, "must not be empty");
            for (double x : v) checkNumber(spec, value, x);
            break;
        }
        case ParamType::Choice:
            if (std::find(spec.choices.begin(), spec.choices.end(), value) == spec.choices.end())
                throw ConfigError(
                    key, value,
                    "expected one of " + join(spec.choices, "|") + didYouMean(value, spec.choices));
            break;
        case ParamType::Text:
            if (spec.check == ParamCheck::NonEmpty && value.empty())
                throw ConfigError(key, value, "must not be empty");
            if (const std::string why = iniValueProblem(value); !why.empty())
                throw ConfigError(key, value, why);
            break;
    }
}

void Config::set(const std::string& key, const std::string& rawValue) {
    const ParamSpec* spec = findParameter(key);
    if (!spec) throw unknownKeyError(key);
    const std::string value = trim(rawValue);
    checkParameterValue(*spec, value);
    m_values[key] = value;
}

const std::string& Config::getString(const std::string& key) const {
    const auto it = m_values.find(key);
    if (it != m_values.end()) return it->second;
    if (!m_hiddenReason.empty() && findParameter(key))
        throw ConfigError("key '" + key + "' " + m_hiddenReason);
    throw unknownKeyError(key);
}

Config Config::without(const std::function<bool(const std::string&)>& hide, const std::string& reason) const {
    Config c = *this;
    for (auto it = c.m_values.begin(); it != c.m_values.end();)
        it = hide(it->first) ? c.m_values.erase(it) : std::next(it);
    c.m_hiddenReason = reason;
    return c;
}

double Config::getReal(const std::string& key) const { return parseReal(key, getString(key)); }

long Config::getInt(const std::string& key) const { return parseInteger(key, getString(key)); }

std::vector<double> Config::getRealList(const std::string& key) const {
    return parseRealList(key, getString(key));
}

bool Config::getFlag(const std::string& key) const { return getString(key) == "on"; }

std::string Config::toIni(const std::function<bool(const std::string&)>& include) const {
    // Group by section, keys without a section first, in declaration order.
    const auto sectionOf = [](const std::string& key) { return key.substr(0, key.find('.') + 1); };
    std::vector<std::string> sections{""};
    for (const auto& s : registry())
        if (std::find(sections.begin(), sections.end(), sectionOf(s.key)) == sections.end())
            sections.push_back(sectionOf(s.key));
    std::ostringstream os;
    os << "# vrths effective configuration (SI units)\n";
    for (const auto& sec : sections) {
        bool header = false;
        for (const auto& s : registry()) {
            if (sectionOf(s.key) != sec || !has(s.key) || (include && !include(s.key))) continue;
            if (!header && !sec.empty()) os << "\n[" << sec.substr(0, sec.size() - 1) << "]\n";
            header = true;
            const std::string name = s.key.substr(sec.size());
            os << "# " << s.help << " [" << s.unit << "]";
            if (!s.choices.empty()) os << " (" << join(s.choices, "|") << ")";
            os << "\n" << name << " = " << getString(s.key) << "\n";
        }
    }
    return os.str();
}

void applyIni(const std::string& text, Config& cfg, const std::string& source, std::set<std::string>* given) {
    std::set<std::string> seen;
    for (const IniLine& line : readIniLines(text, source)) {
        if (line.isSection()) continue;
        const std::string where = iniWhere(source, line.number);
        const std::string key = line.section.empty() ? line.key : line.section + "." + line.key;
        if (!findParameter(key)) throw unknownKeyError(key, where);
        if (!seen.insert(key).second)
            throw ConfigError("key '" + oneLine(key, kQuoteChars) + "' given more than once" + where);
        try {
            cfg.set(key, line.value);
            if (given) given->insert(key);
        } catch (const ConfigError& e) {
            throw ConfigError(std::string(e.what()) + where);
        }
    }
}

void applyIniFile(const std::string& path, Config& cfg, std::set<std::string>* given) {
    applyIni(readFile(path, "config"), cfg, path, given);
}

}  // namespace vrths
