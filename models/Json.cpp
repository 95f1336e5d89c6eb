#include "Json.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "Files.h"
#include "Text.h"
#include "TimeSeries.h"

namespace vrths {

using ordered_json = nlohmann::ordered_json;

namespace {

/// `v` with its non-finite numbers replaced by null, as they are written.
ordered_json finiteOrNull(ordered_json v) {
    if (v.is_number_float() && !std::isfinite(v.get<double>())) return nullptr;
    if (v.is_structured())
        for (auto& x : v) x = finiteOrNull(std::move(x));
    return v;
}

/// Scalars and keys are nlohmann's text (shortest round-trip numbers, escapes,
/// bytes that are not UTF-8 replaced). Objects have one key per line and
/// arrays stay on one line: nlohmann's pretty printer puts every array
/// element on its own line, and a per-span list or a 3 x 3 matrix reads
/// better on one.
void layout(std::string& out, const ordered_json& v, int indent, int depth) {
    const auto scalar = [](const ordered_json& x) {
        return x.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
    };
    if (v.is_object() && !v.empty()) {
        const std::string pad(size_t(std::max(indent, 0) * (depth + 1)), ' ');
        out += "{\n";
        for (auto it = v.begin(); it != v.end(); ++it) {
            if (it != v.begin()) out += ",\n";
            out += pad + scalar(it.key()) + ": ";
            layout(out, it.value(), indent, depth + 1);
        }
        out += "\n" + std::string(size_t(std::max(indent, 0) * depth), ' ') + "}";
    } else if (v.is_array() && !v.empty()) {
        out += "[";
        for (size_t i = 0; i < v.size(); ++i) {
            if (i) out += ", ";
            layout(out, v[i], indent, depth);
        }
        out += "]";
    } else {
        out += scalar(v);
    }
}

void flattenInto(const ordered_json& v, const std::string& name, std::map<std::string, double>& out,
                 std::string* status) {
    if (v.is_object()) {
        for (auto it = v.begin(); it != v.end(); ++it)
            flattenInto(it.value(), name.empty() ? it.key() : name + "." + it.key(), out, status);
    } else if (v.is_array()) {
        // Numbers are numbered over the numbers only; any other element
        // (the car's per-table objects) by its place in the array, so no
        // element's fields land on another's or on the top level's.
        std::vector<double> numbers;
        for (size_t i = 0; i < v.size(); ++i) {
            const auto& x = v[i];
            if (x.is_number()) {
                if (std::isfinite(x.get<double>())) numbers.push_back(x.get<double>());
            } else {
                flattenInto(x, name + "_" + std::to_string(i + 1), out, status);
            }
        }
        if (!numbers.empty() && numbers.size() <= 8) {
            for (size_t i = 0; i < numbers.size(); ++i) out[name + "_" + std::to_string(i + 1)] = numbers[i];
            out[name + "_max"] = *std::max_element(numbers.begin(), numbers.end());
        }
    } else if (v.is_number()) {
        if (std::isfinite(v.get<double>())) out[name] = v.get<double>();
    } else if (v.is_string()) {
        if (name == "status" && status) *status = v.get<std::string>();
    }
}

}  // namespace

JsonObject::JsonObject(ordered_json object) : m_json(finiteOrNull(std::move(object))) {
    if (!m_json.is_object()) throw std::invalid_argument("JsonObject: not a JSON object: " + m_json.dump());
}

JsonObject& JsonObject::set(const std::string& key, const JsonObject& object) {
    m_json[key] = object.m_json;
    return *this;
}
JsonObject& JsonObject::set(const std::string& key, const ordered_json& value) {
    m_json[key] = finiteOrNull(value);
    return *this;
}

std::string JsonObject::str(int indent) const {
    std::string out;
    layout(out, m_json, indent, 0);
    return out;
}

void JsonObject::write(const std::string& path) const { writeFileAtomically(path, str() + "\n"); }

ordered_json parseJson(const std::string& text, const std::string& what) {
    // Nesting is bounded: the writers and readers of the values (layout,
    // flattenInto, finiteOrNull) recurse, and a file of 100000 '[' would
    // overflow the stack.
    bool tooDeep = false;
    const ordered_json::parser_callback_t depthCheck = [&tooDeep](int depth, ordered_json::parse_event_t,
                                                                  ordered_json&) {
        if (depth > kMaxJsonDepth) tooDeep = true;
        return !tooDeep;  // false discards the value: parsing goes on cheaply to the end
    };
    try {
        ordered_json v = ordered_json::parse(text, depthCheck);
        if (tooDeep)
            throw std::runtime_error(oneLine(what, kQuoteChars) + ": nested deeper than " +
                                     std::to_string(kMaxJsonDepth) + " levels");
        return v;
    } catch (const ordered_json::exception& e) {
        // nlohmann quotes the last token read: clipped, printable.
        throw std::runtime_error(oneLine(what, kQuoteChars) + ": " + oneLine(e.what(), 2 * kQuoteChars));
    }
}

ordered_json readJsonFile(const std::string& path) { return parseJson(readFile(path, "file"), path); }

std::map<std::string, double> flattenNumeric(const ordered_json& object, std::string* status) {
    std::map<std::string, double> out;
    flattenInto(object, "", out, status);
    return out;
}

}  // namespace vrths
