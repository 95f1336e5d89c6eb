#pragma once
// Config: every configurable parameter of vrths has one dotted name
// ("table.supply_pressure") used both in INI files (section = the part before
// the dot; keys without a dot sit before any section) and on the command line
// (--table.supply_pressure 2.7e7). Values are SI. Lists are comma-separated.
//
// A parameter is declared once by a ParamSpec (key, type, default, unit,
// help, check), built by ParamSpec's builder. Config holds the effective
// values as validated strings; the typed getters parse them
// (models/Numbers.h: the one number parser). Every failure throws ConfigError, whose message
// names the offending key and value; apps turn it into exit status 2.

#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "Numbers.h"
#include "Text.h"

namespace vrths {

/// Thrown for bad input: an unknown key, a value that does not parse, or a
/// physically invalid value. what() is one printable line naming the key and
/// value (models/Text.h oneLine: no control bytes, valid UTF-8; the key and
/// value quoted at most kQuoteChars characters each).
class ConfigError : public std::runtime_error {
public:
    ConfigError(const std::string& key, const std::string& value, const std::string& reason);
    explicit ConfigError(const std::string& message);
    const std::string& key() const { return m_key; }

private:
    std::string m_key;
};

enum class ParamType {
    Real,      ///< one floating-point number
    Int,       ///< one integer
    RealList,  ///< comma-separated floating-point numbers
    Choice,    ///< one of ParamSpec::choices (on|off, engine names, ...)
    Text       ///< free text (e.g. a comma-separated list of complex poles)
};

enum class ParamCheck {
    None,
    Positive,     ///< > 0 (every element for lists)
    NonNegative,  ///< >= 0 (every element for lists)
    NonEmpty      ///< lists: at least one element; text: not empty
};

struct ParamSpec {
    std::string key;  ///< dotted name, e.g. "table.kp"
    ParamType type = ParamType::Real;
    std::string defaultValue;  ///< as it would be written in an INI file
    std::string unit;          ///< SI unit, "-" for dimensionless
    std::string help;          ///< one line
    ParamCheck check = ParamCheck::None;
    std::vector<std::string> choices;  ///< for ParamType::Choice

    // The builder every declaration uses (a parameter struct's keys through
    // its ParamList, models/ParamList.h): key, default, unit, help, check.
    // A numeric default is spelled by formatExact (models/Numbers.h), so
    // `vrths config` prints the very value a run uses.
    static ParamSpec real(std::string key, double def, std::string unit, std::string help,
                          ParamCheck check = ParamCheck::None) {
        return make(std::move(key), ParamType::Real, formatExact(def), std::move(unit), std::move(help),
                    check);
    }
    static ParamSpec integer(std::string key, long def, std::string unit, std::string help,
                             ParamCheck check = ParamCheck::None) {
        return make(std::move(key), ParamType::Int, std::to_string(def), std::move(unit), std::move(help),
                    check);
    }
    static ParamSpec realList(std::string key, const std::vector<double>& def, std::string unit,
                              std::string help, ParamCheck check = ParamCheck::None) {
        return make(std::move(key), ParamType::RealList, formatExact(def), std::move(unit), std::move(help),
                    check);
    }
    static ParamSpec text(std::string key, std::string def, std::string unit, std::string help,
                          ParamCheck check = ParamCheck::None) {
        return make(std::move(key), ParamType::Text, std::move(def), std::move(unit), std::move(help), check);
    }
    static ParamSpec choice(std::string key, std::string def, std::vector<std::string> choices,
                            std::string help) {
        ParamSpec s =
            make(std::move(key), ParamType::Choice, std::move(def), "-", std::move(help), ParamCheck::None);
        s.choices = std::move(choices);
        return s;
    }
    /// A choice of on|off.
    static ParamSpec flag(std::string key, bool def, std::string help) {
        return choice(std::move(key), def ? "on" : "off", {"on", "off"}, std::move(help));
    }

private:
    static ParamSpec make(std::string key, ParamType type, std::string def, std::string unit,
                          std::string help, ParamCheck check) {
        return {std::move(key), type, std::move(def), std::move(unit), std::move(help), check, {}};
    }
};

/// The names of an enumeration's values, one table per enumeration: the
/// choices of its parameter, the parse of a value and its name in messages
/// and records all come from it.
///     constexpr NamedValue<BridgeIntegrator> kIntegrators[] = {{BridgeIntegrator::Zoh, "zoh"}, ...};
template <class E>
struct NamedValue {
    E value;
    const char* name;
};

/// The name of value in table ("?" if absent).
template <class E, size_t N>
const char* nameOf(const NamedValue<E> (&table)[N], E value) {
    for (const auto& n : table)
        if (n.value == value) return n.name;
    return "?";
}

/// Every name of table, in its order (a choice parameter's choices).
template <class E, size_t N>
std::vector<std::string> namesOf(const NamedValue<E> (&table)[N]) {
    std::vector<std::string> names;
    for (const auto& n : table) names.push_back(n.name);
    return names;
}

/// The value named `name`; ConfigError(key, name, "expected one of a|b|c")
/// otherwise, with the nearest name if one is near.
template <class E, size_t N>
E valueOf(const NamedValue<E> (&table)[N], const std::string& key, const std::string& name) {
    for (const auto& n : table)
        if (name == n.name) return n.value;
    const std::vector<std::string> names = namesOf(table);
    throw ConfigError(key, name, "expected one of " + join(names, "|") + didYouMean(name, names));
}

/// The process-wide list of declared parameters. Built-in parameters are
/// declared on first use; controllers (also plug-ins) add theirs with
/// declareParameter before a Config is made.
const std::vector<ParamSpec>& parameterSpecs();
/// Declares a parameter; re-declaring an existing key with the same type is
/// a no-op (so plug-ins loaded twice are harmless), a conflicting type throws.
void declareParameter(const ParamSpec& spec);
/// The spec of key, or nullptr.
const ParamSpec* findParameter(const std::string& key);
/// The error for a key no parameter has: "unknown key 'KEY'" + `where`,
/// and the nearest declared key if one is near (didYouMean, models/Text.h).
ConfigError unknownKeyError(const std::string& key, const std::string& where = "");
/// The check Config::set runs on a trimmed value of spec's key: it parses as
/// spec.type (models/Numbers.h) and passes spec.check (choices: one of
/// them), and INI can hold it (models/Ini.h iniValueProblem: no line break,
/// no '#' at its start or after a blank); ConfigError naming key and value
/// otherwise. Also checks a plug-in's defaults.
void checkParameterValue(const ParamSpec& spec, const std::string& value);

class Config {
public:
    /// All declared parameters at their defaults.
    Config();

    /// Sets key to value after checking it parses and passes its check;
    /// throws ConfigError naming key and value otherwise.
    void set(const std::string& key, const std::string& value);
    bool has(const std::string& key) const;

    const std::string& getString(const std::string& key) const;
    double getReal(const std::string& key) const;
    long getInt(const std::string& key) const;
    std::vector<double> getRealList(const std::string& key) const;
    /// Choice parameters with choices {on, off}.
    bool getFlag(const std::string& key) const;

    /// The effective configuration as INI: every key (or the keys `include`
    /// selects only, sections without one of them left out), its value, its
    /// unit and help in a comment; keys without a section first.
    std::string toIni(const std::function<bool(const std::string& key)>& include = nullptr) const;

    const std::map<std::string, std::string>& values() const { return m_values; }

    /// A copy without the keys `hide` selects (a controller's restricted
    /// view, controllers/Controller.h): reading a hidden key throws
    /// ConfigError "key 'K' <reason>"; toIni skips it; set() may set it again.
    Config without(const std::function<bool(const std::string& key)>& hide, const std::string& reason) const;

private:
    std::map<std::string, std::string> m_values;
    std::string m_hiddenReason;  // why a declared key is missing (set by without())
};

/// Reads INI text into cfg, keys validated: the lines of models/Ini.h (the
/// key is section.key, or key before any section); what Config::toIni writes
/// reads back. The one INI reader of configurations: the CLI's --config and
/// the Python module use it. `source` names the text in messages, with the
/// line: "unknown key 'K' (SOURCE:N)". Throws ConfigError (an unknown key, an
/// invalid line, a key given twice, a bad value). Every key the text sets is
/// added to `given` when it is not null.
void applyIni(const std::string& text, Config& cfg, const std::string& source = "INI text",
              std::set<std::string>* given = nullptr);
/// applyIni on the file at path (models/Files.h readFile: ConfigError on key
/// "config" if it cannot be read).
void applyIniFile(const std::string& path, Config& cfg, std::set<std::string>* given = nullptr);

}  // namespace vrths
