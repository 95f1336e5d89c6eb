#include "Json.h"

#include "TimeSeries.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace vrths {

std::string jsonNumber(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

std::string jsonString(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\t': out += "\\t"; break;
        default:
            if ((unsigned char)c < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                out += buf;
            } else {
                out += c;
            }
        }
    }
    return out + "\"";
}

JsonObject& JsonObject::setRaw(const std::string& key, const std::string& json) {
    for (auto& item : m_items)
        if (item.first == key) { item.second = json; return *this; }
    m_items.emplace_back(key, json);
    return *this;
}

JsonObject& JsonObject::set(const std::string& key, double value) { return setRaw(key, jsonNumber(value)); }
JsonObject& JsonObject::set(const std::string& key, long value) { return setRaw(key, std::to_string(value)); }
JsonObject& JsonObject::set(const std::string& key, bool value) { return setRaw(key, value ? "true" : "false"); }
JsonObject& JsonObject::set(const std::string& key, const std::string& value) {
    return setRaw(key, jsonString(value));
}
JsonObject& JsonObject::set(const std::string& key, const std::vector<double>& values) {
    std::string s = "[";
    for (size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + jsonNumber(values[i]);
    return setRaw(key, s + "]");
}
JsonObject& JsonObject::set(const std::string& key, const JsonObject& object) {
    return setRaw(key, object.str());
}

std::string JsonObject::str(int indent) const {
    if (m_items.empty()) return "{}";
    std::string pad(size_t(indent), ' ');
    std::string s = "{\n";
    for (size_t i = 0; i < m_items.size(); ++i) {
        std::string value = m_items[i].second;
        // indent nested objects
        std::string indented;
        for (char c : value) { indented += c; if (c == '\n') indented += pad; }
        s += pad + jsonString(m_items[i].first) + ": " + indented + (i + 1 < m_items.size() ? ",\n" : "\n");
    }
    return s + "}";
}

void JsonObject::write(const std::string& path) const { writeFileAtomically(path, str() + "\n"); }

}  // namespace vrths
