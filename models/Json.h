#pragma once
// JSON of metrics.json, robustness.json, `vrths design` and `vrths bench`,
// written and read with nlohmann-json. JsonObject keeps the keys in insertion
// order (a human reads metrics.json top down); non-finite numbers are written
// as null.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace vrths {

class JsonObject {
public:
    JsonObject() = default;
    /// Wraps an object (non-finite numbers in it become null); throws
    /// std::invalid_argument when `object` is not one.
    explicit JsonObject(nlohmann::ordered_json object);

    /// Sets key (in place when it exists, else appended) to any JSON value
    /// (a number, a string, an array of arrays, of objects); non-finite
    /// numbers in it become null.
    JsonObject& set(const std::string& key, const nlohmann::ordered_json& value);
    JsonObject& set(const std::string& key, const JsonObject& object);
    /// A value nlohmann-json converts (a number, bool, string, std::vector ...).
    template <class T>
    JsonObject& set(const std::string& key, const T& value) {
        return set(key, nlohmann::ordered_json(value));
    }

    /// The text: objects one key per line, indented by `indent` spaces per
    /// level; arrays on one line.
    std::string str(int indent = 2) const;
    /// Writes str() to path atomically (PATH.part, then rename).
    void write(const std::string& path) const;

    const nlohmann::ordered_json& json() const { return m_json; }

private:
    nlohmann::ordered_json m_json = nlohmann::ordered_json::object();
};

/// Deepest nesting of arrays and objects parseJson accepts.
constexpr int kMaxJsonDepth = 256;

/// Parses a JSON text, keeping the keys' order; throws std::runtime_error
/// naming `what` (a file name) when the text is not complete JSON or nests
/// deeper than kMaxJsonDepth. The message is one printable line (the input
/// it quotes clipped, models/Text.h).
nlohmann::ordered_json parseJson(const std::string& text, const std::string& what = "JSON");

/// Reads (models/Files.h readFile: ConfigError on key "file") and parses a
/// JSON file; throws std::runtime_error naming the path when it does not parse.
nlohmann::ordered_json readJsonFile(const std::string& path);

/// The numeric leaves of a JSON object (metrics.json) by dotted name, as the
/// sweep's results.csv lists them:
///  - nested objects give `parent.child`;
///  - a number gives its value; booleans, null and non-finite numbers give
///    nothing (non-finite numbers are written as null);
///  - an array's numbers, when there are 1 to 8 of them (per-span results),
///    give `name_1..name_K` (numbered over the numbers only, skipping other
///    elements) and `name_max`; longer arrays give nothing; the array's other
///    elements are flattened as if they stood at the top level;
///  - a string gives nothing, but the string under the name `status` is
///    stored in *status (when status is not null).
std::map<std::string, double> flattenNumeric(const nlohmann::ordered_json& object,
                                             std::string* status = nullptr);

}  // namespace vrths
