#include "Study.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "AllParameters.h"
#include "models/Files.h"
#include "models/Ini.h"
#include "models/Numbers.h"
#include "models/Text.h"

namespace vrths {

namespace {

std::string clip(const std::string& text) { return oneLine(text, kQuoteChars); }

/// The declaration of key, or ConfigError naming it and where it stands.
const ParamSpec& specOf(const std::string& key, const std::string& where) {
    const ParamSpec* spec = findParameter(key);
    if (!spec) throw ConfigError("unknown key '" + clip(key) + "'" + where);
    return *spec;
}

/// A value its key accepts (Config::set's check), or ConfigError naming the
/// key, the value and where it stands. The composed cases are checked again
/// by the sweep that runs them (Sweep.h), on top of its base.
void checkValue(const ParamSpec& spec, const std::string& value, const std::string& where) {
    try {
        checkParameterValue(spec, trim(value));
    } catch (const ConfigError& e) {
        throw ConfigError(std::string(e.what()) + where);
    }
}

/// A value of a range or a random draw as the case's text: the float noise
/// of a + i*step rounded away at 12 significant digits (0.1 + 2*0.1 gives
/// 0.3), then spelled exactly.
std::string axisValue(double v) { return formatExact(roundSignificant(v, 12)); }

/// Values of an axis "a:b[:step]" or "v1,v2,...".
StudyAxis parseAxis(const std::string& key, const std::string& text, const std::string& mode,
                    const std::string& where, std::size_t maxCases) {
    StudyAxis axis;
    axis.key = key;
    const ParamSpec& spec = specOf(key, where);
    axis.integer = spec.type == ParamType::Int;
    const bool listType = spec.type == ParamType::RealList;
    // A range needs a numeric key; list-valued keys take ';'-separated values.
    const auto colon = split(text, ':');
    const bool numericKey = spec.type == ParamType::Real || spec.type == ParamType::Int;
    if (numericKey && (colon.size() == 2 || colon.size() == 3)) {
        const double a = parseReal(key, colon[0]), b = parseReal(key, colon[1]);
        if (!(b >= a)) throw ConfigError(key, text, "a range a:b[:step] needs b >= a" + where);
        // An integer key's range stays where a long and a double agree (the
        // draws compute hi - lo + 1 in long).
        if (axis.integer && !(std::abs(a) <= 1e15 && std::abs(b) <= 1e15))
            throw ConfigError(key, text, "an integer range must lie within +-1e15" + where);
        if (colon.size() == 2 && mode == "random") {
            axis.continuous = true;
            axis.lo = a;
            axis.hi = b;
            return axis;
        }
        const double step = colon.size() == 3 ? parseReal(key, colon[2]) : 1.0;
        if (!(step > 0)) throw ConfigError(key, text, "the step of a range must be > 0" + where);
        // The count in double first: (b - a) / step may be far beyond a long.
        const double count = std::floor((b - a) / step * (1 + 1e-12) + 1e-9) + 1;
        if (!(count <= double(maxCases)))
            throw ConfigError(key, text, "more than " + std::to_string(maxCases) + " values" + where);
        const long n = long(count);
        for (long i = 0; i < n; ++i) {
            const double v = a + double(i) * step;
            axis.values.push_back(axis.integer ? std::to_string(std::lround(v)) : axisValue(v));
        }
        return axis;
    }
    if (colon.size() > 1 && numericKey) throw ConfigError(key, text, "a range is a:b or a:b:step" + where);
    // Lists: list-valued keys (vehicle.masses = 1,2) separate their values
    // by ';', the others by ','; a text with a ';' always splits there.
    axis.values = split(text, listType || text.find(';') != std::string::npos ? ';' : ',');
    for (const auto& v : axis.values) {
        if (v.empty()) throw ConfigError(key, text, "an empty value in the axis" + where);
        checkValue(spec, v, where);
    }
    return axis;
}

}  // namespace

void expandStudy(Study& s, std::size_t maxCases) {
    maxCases = std::min(maxCases, kMaxStudyCases);
    const std::string& path = s.source;
    s.cases.clear();
    if (s.mode == "grid") {
        if (s.samples)
            throw ConfigError("samples", std::to_string(s.samples), "is for mode = random (in " + path + ")");
        size_t total = 1;
        for (const auto& a : s.axes) {
            total *= a.values.size();
            if (total > maxCases)
                throw ConfigError("the grid of " + path + " has more than " + std::to_string(maxCases) +
                                  " cases");
        }
        for (size_t c = 0; c < total; ++c) {
            std::vector<std::string> values(s.axes.size());
            size_t rest = c;
            for (size_t a = s.axes.size(); a-- > 0;) {  // first axis slowest
                values[a] = s.axes[a].values[rest % s.axes[a].values.size()];
                rest /= s.axes[a].values.size();
            }
            s.cases.push_back(values);
        }
    } else {
        if (s.samples < 1)
            throw ConfigError("samples", "", "mode = random needs samples >= 1 (in " + path + ")");
        // mt19937_64 with explicit integer arithmetic: the same draws on every platform.
        std::mt19937_64 rng(s.seed);
        for (long c = 0; c < s.samples; ++c) {
            std::vector<std::string> values;
            for (const auto& a : s.axes) {
                const double u = double(rng() >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
                if (a.continuous && a.integer) {
                    const long lo = std::lround(a.lo), hi = std::lround(a.hi);
                    values.push_back(std::to_string(lo + long(u * double(hi - lo + 1))));
                } else if (a.continuous) {
                    values.push_back(axisValue(a.lo + u * (a.hi - a.lo)));
                } else {
                    values.push_back(a.values[size_t(u * double(a.values.size()))]);
                }
            }
            s.cases.push_back(values);
        }
    }
}

const char* Study::sectionSetting(const std::string& key) const {
    for (const auto& kv : base)
        if (kv.first == key) return "base";
    for (const StudyAxis& a : axes)
        if (a.key == key) return "axes";
    for (const StudyLink& l : links)
        if (l.key == key) return "linked";
    return nullptr;
}

void linkStudyKey(Study& s, const std::string& key, const std::string& text, const std::string& where) {
    const ParamSpec& spec = specOf(key, where);
    const size_t colon = text.find(':');
    const std::string axisKey = trim(text.substr(0, colon));
    size_t a = 0;
    while (a < s.axes.size() && s.axes[a].key != axisKey) ++a;
    if (colon == std::string::npos || a == s.axes.size() || s.axes[a].continuous)
        throw ConfigError(key, text, "expected `AXIS: v1,v2,...` naming a listed axis of [axes]" + where);
    if (const char* section = s.sectionSetting(key))
        throw ConfigError("key '" + key + "' " +
                          (section == std::string("linked")
                               ? std::string("twice in [linked]")
                               : "is both in [" + std::string(section) + "] and in [linked]") +
                          " of " + s.source);
    StudyLink link{key, a, split(text.substr(colon + 1), ',')};
    for (auto& v : link.values) {
        v = trim(v);
        if (v.empty()) throw ConfigError(key, text, "an empty value" + where);
        checkValue(spec, v, where);
    }
    if (link.values.size() != s.axes[a].values.size())
        throw ConfigError(key, text,
                          "needs " + std::to_string(s.axes[a].values.size()) + " values, one per value of " +
                              axisKey + where);
    s.links.push_back(std::move(link));
}

Study parseStudy(const std::string& text, const std::string& source, std::size_t maxCases) {
    declareAllParameters();
    maxCases = std::min(maxCases, kMaxStudyCases);
    const std::string path = clip(source);
    Study s;
    s.source = path;
    std::vector<std::pair<std::string, std::string>> axesText;
    struct LinkText {
        std::string key, value, where;
    };
    std::vector<LinkText> linksText;
    std::set<std::string> seen;
    for (const IniLine& l : readIniLines(text, source)) {
        const std::string where = iniWhere(source, l.number);
        const std::string& section = l.section;
        if (l.isSection()) {
            if (section != "base" && section != "axes" && section != "linked" && section != "sweep")
                throw ConfigError("unknown study section [" + clip(section) +
                                  "] (expected [base], [axes], [linked], [sweep])" + where);
            continue;
        }
        const std::string &key = l.key, &value = l.value;
        if (section.empty()) throw ConfigError("key '" + clip(key) + "' outside a section" + where);
        if (!seen.insert(section + "/" + key).second)
            throw ConfigError("key '" + clip(key) + "' twice in [" + section + "]" + where);
        if (section == "base") {
            checkValue(specOf(key, where), value, where);
            s.base.push_back({key, value});
        } else if (section == "axes") {
            specOf(key, where);
            axesText.push_back({key, value});
        } else if (section == "linked") {
            specOf(key, where);
            linksText.push_back({key, value, where});
        } else if (key == "mode") {
            if (value != "grid" && value != "random")
                throw ConfigError("mode", value, "expected grid|random" + where);
            s.mode = value;
        } else if (key == "samples") {
            const auto n = readInteger(value);
            if (!n || *n < 1) throw ConfigError("samples", value, "must be an integer >= 1" + where);
            if (size_t(*n) > maxCases)
                throw ConfigError("samples", value, "must be at most " + std::to_string(maxCases) + where);
            s.samples = *n;
        } else if (key == "seed") {
            const auto n = readInteger(value);
            if (!n || *n < 0) throw ConfigError("seed", value, "must be an integer >= 0" + where);
            s.seed = (unsigned long)*n;
        } else if (key == "command") {
            s.command = caseCommandOf(value, "command", where);
        } else if (key == "compare_standard") {
            if (value != "on" && value != "off")
                throw ConfigError("compare_standard", value, "expected on|off" + where);
            s.compareStandard = value == "on";
        } else {
            throw ConfigError("unknown key '" + clip(key) +
                              "' in [sweep] (mode, samples, seed, command, compare_standard)" + where);
        }
    }
    for (const auto& [k, v] : axesText)  // [linked] and [axes] not yet filled
        if (s.sectionSetting(k))
            throw ConfigError("key '" + k + "' is both in [base] and in [axes] of " + path);
    for (const auto& [k, v] : axesText)
        s.axes.push_back(parseAxis(k, v, s.mode, " in [axes] of " + path, maxCases));
    for (const auto& l : linksText) linkStudyKey(s, l.key, l.value, l.where);
    if (s.compareStandard && s.command != CaseCommand::Vbi)
        throw ConfigError("compare_standard", "on", "is for command = vbi only (in " + path + ")");
    expandStudy(s, maxCases);
    return s;
}

std::vector<std::pair<std::string, std::string>> Study::caseValues(size_t c) const {
    std::vector<std::pair<std::string, std::string>> kv;
    for (size_t a = 0; a < axes.size(); ++a) kv.push_back({axes[a].key, cases[c][a]});
    for (const auto& l : links) {
        const auto& values = axes[l.axis].values;
        const size_t place =
            size_t(std::find(values.begin(), values.end(), cases[c][l.axis]) - values.begin());
        kv.push_back({l.key, l.values[place]});  // a grid's or random list's value is one of the axis's
    }
    return kv;
}

Study readStudy(const std::string& path) { return parseStudy(readFile(path, "study"), path); }

}  // namespace vrths
