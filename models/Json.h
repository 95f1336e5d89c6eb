#pragma once
// A small ordered JSON object writer for metrics.json and `vrths design`.
// Values are numbers, strings, booleans, arrays of numbers or nested objects.

#include <string>
#include <utility>
#include <vector>

namespace vrths {

class JsonObject {
public:
    JsonObject& set(const std::string& key, double value);
    JsonObject& set(const std::string& key, long value);
    JsonObject& set(const std::string& key, int value) { return set(key, long(value)); }
    JsonObject& set(const std::string& key, bool value);
    JsonObject& set(const std::string& key, const std::string& value);
    JsonObject& set(const std::string& key, const char* value) { return set(key, std::string(value)); }
    JsonObject& set(const std::string& key, const std::vector<double>& values);
    JsonObject& set(const std::string& key, const JsonObject& object);
    /// Inserts already-formatted JSON text.
    JsonObject& setRaw(const std::string& key, const std::string& json);
    std::string str(int indent = 2) const;
    /// Writes str() to path atomically (PATH.part, then rename).
    void write(const std::string& path) const;

private:
    std::vector<std::pair<std::string, std::string>> m_items;  // key, JSON text
};

std::string jsonNumber(double v);
std::string jsonString(const std::string& s);

}  // namespace vrths
