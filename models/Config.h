#pragma once
// Config: every configurable parameter of vrths has one dotted name
// ("table.supply_pressure") used both in INI files (section = the part before
// the dot; keys without a dot sit before any section) and on the command line
// (--table.supply_pressure 2.7e7). Values are SI. Lists are comma-separated.
//
// A parameter is declared once by a ParamSpec (key, type, default, unit,
// help, check). Config holds the effective values as validated strings; the
// typed getters parse them. Every failure throws ConfigError, whose message
// names the offending key and value; apps turn it into exit status 2.

#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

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
};

/// The process-wide list of declared parameters. Built-in parameters are
/// declared on first use; controllers (also plug-ins) add theirs with
/// declareParameter before a Config is made.
const std::vector<ParamSpec>& parameterSpecs();
/// Declares a parameter; re-declaring an existing key with the same type is
/// a no-op (so plug-ins loaded twice are harmless), a conflicting type throws.
void declareParameter(const ParamSpec& spec);
/// The spec of key, or nullptr.
const ParamSpec* findParameter(const std::string& key);
/// The check Config::set runs on a trimmed value of spec's key: it parses as
/// spec.type and passes spec.check (choices: one of them); ConfigError
/// naming key and value otherwise. Also checks a plug-in's defaults.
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

    /// The effective configuration as INI: every key, its value, its unit
    /// and help in a comment; keys without a section first.
    std::string toIni() const;
    /// The same for the keys `include` selects only (sections without one
    /// of them left out).
    std::string toIni(const std::function<bool(const std::string& key)>& include) const;

    const std::map<std::string, std::string>& values() const { return m_values; }

    /// A copy without the keys `hide` selects (a controller's restricted
    /// view, controllers/Controller.h): reading a hidden key throws
    /// ConfigError "key 'K' <reason>"; toIni skips it; set() may set it again.
    Config without(const std::function<bool(const std::string& key)>& hide, const std::string& reason) const;

private:
    std::map<std::string, std::string> m_values;
    std::string m_hiddenReason;  // why a declared key is missing (set by without())
};

/// Reads INI text into cfg, keys validated: `[section]` lines, `key = value`
/// lines (the key is section.key, or key before any section), `#` starts a
/// comment anywhere; what Config::toIni writes reads back. `source` names the
/// text in messages. Throws ConfigError (an unknown key, an invalid line, a
/// key given twice, a bad value). For programs without Boost.Program_options
/// The one INI reader: the CLI's --config and the Python module use it.
/// Every key the text sets is added to `given` when it is not null.
void applyIni(const std::string& text, Config& cfg, const std::string& source = "INI text",
              std::set<std::string>* given = nullptr);
/// applyIni on the file at path; ConfigError on key "config" if it cannot be read.
void applyIniFile(const std::string& path, Config& cfg, std::set<std::string>* given = nullptr);

/// Parses a comma-separated list of reals; throws ConfigError(key, text, ..).
std::vector<double> parseRealList(const std::string& key, const std::string& text);
/// Parses one real; throws ConfigError(key, text, ..).
double parseReal(const std::string& key, const std::string& text);

}  // namespace vrths
