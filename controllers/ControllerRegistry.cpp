#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "Controller.h"
#include "Names.h"
#include "models/Text.h"

namespace vrths {

namespace {

/// A text that prints as it is on one line (no control bytes, valid UTF-8).
bool printableLine(const std::string& text) {
    return oneLine(text) == text && text.find('\t') == std::string::npos;
}

/// [A-Za-z0-9_-] and, for keys, '.' between parts: writable in INI
/// (`key = value`, no '#', '=', '[' or space) and as `--key` on the command line.
bool wordChar(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

}  // namespace

bool isRegisteredName(const std::string& name, bool dotted) {
    if (name.empty() || name.size() > kMaxRegisteredName || name.front() == '-') return false;
    char prev = '.';
    for (char c : name) {
        if (!(wordChar(c) || (dotted && c == '.' && prev != '.'))) return false;
        prev = c;
    }
    return prev != '.';
}

void validateControllerInfo(const ControllerInfo& info) {
    const std::string who = "controller '" + oneLine(info.name, kQuoteChars) + "'";
    const auto fail = [&who](const std::string& why) { return ConfigError(who + ": " + why); };
    if (!isRegisteredName(info.name, false))
        throw fail("the name must be 1-" + std::to_string(kMaxRegisteredName) +
                   " characters of A-Z a-z 0-9 _ - (not starting with -)");
    if (info.name == "standard" || info.name == "standard-sampled")
        throw fail("the name is the standard model's (vbi --controller standard)");
    if (!printableLine(info.description)) throw fail("the description must be one printable line");
    if (!info.factory && !info.multiFactory) throw fail("no factory");
    std::set<std::string> keys;
    for (const ParamSpec& p : info.parameters) {
        const std::string key = oneLine(p.key, kQuoteChars);
        if (!isRegisteredName(p.key, true))
            throw fail("parameter key '" + key + "' must be dotted words of A-Z a-z 0-9 _ - (at most " +
                       std::to_string(kMaxRegisteredName) + " characters)");
        if (!keys.insert(p.key).second) throw fail("parameter '" + key + "' is declared twice");
        if (!printableLine(p.unit) || !printableLine(p.help))
            throw fail("parameter '" + key + "': the unit and the help must be one printable line each");
        if (const ParamSpec* old = findParameter(p.key); old && old->type != p.type)
            throw fail("parameter '" + key + "' is declared already with another type");
        if (p.type == ParamType::Choice) {
            if (p.choices.empty()) throw fail("parameter '" + key + "' is a choice without choices");
            std::set<std::string> seen;
            for (const auto& c : p.choices)
                if (!isRegisteredName(c, true) || !seen.insert(c).second)
                    throw fail("parameter '" + key + "': choice '" + oneLine(c, kQuoteChars) +
                               "' is empty, repeated or not a word");
        }
        if (trim(p.defaultValue) != p.defaultValue)
            throw fail("parameter '" + key + "': the default has leading or trailing white space");
        try {
            checkParameterValue(p, p.defaultValue);  // the default must be a value the key accepts
        } catch (const ConfigError& e) {
            throw fail(std::string("default: ") + e.what());
        }
    }
    std::set<std::string> tunables;
    for (const TunableParam& t : info.tunables) {
        const std::string name = oneLine(t.name, kQuoteChars);
        if (!isRegisteredName(t.name, true)) throw fail("tunable '" + name + "' is not a dotted name");
        if (!tunables.insert(t.name).second) throw fail("tunable '" + name + "' is listed twice");
        // A key, or key.coordinate, of a declared parameter (this controller's or any other).
        const auto declared = [&keys](const std::string& k) { return keys.count(k) || findParameter(k); };
        const auto dot = t.name.rfind('.');
        if (!declared(t.name) && !(dot != std::string::npos && declared(t.name.substr(0, dot))))
            throw fail("tunable '" + name + "' is no declared key (nor key.coordinate)");
        if (!printableLine(t.unit) || !printableLine(t.help))
            throw fail("tunable '" + name + "': the unit and the help must be one printable line each");
        if (!(std::isfinite(t.lower) && std::isfinite(t.upper) && t.lower < t.upper))
            throw fail("tunable '" + name + "' needs finite bounds lower < upper");
        if (t.scale == TuneScale::Log && !(t.lower > 0))
            throw fail("tunable '" + name + "' is searched in log10: it needs lower > 0");
        if (!(std::isfinite(t.maxRateFraction) && t.maxRateFraction >= 0))
            throw fail("tunable '" + name + "' needs a finite maxRateFraction >= 0");
        if (!t.get || !t.set) throw fail("tunable '" + name + "' lacks get or set");
    }
}

ControllerRegistry& ControllerRegistry::instance() {
    static ControllerRegistry registry;
    return registry;
}

ControllerRegistry::ControllerRegistry() { registerBuiltinControllers(*this); }

void ControllerRegistry::add(ControllerInfo info) {
    validateControllerInfo(info);  // nothing is declared unless all of it is valid
    if (find(info.name)) throw std::runtime_error("controller '" + info.name + "' is registered twice");
    for (const auto& p : info.parameters) declareParameter(p);
    m_infos.push_back(std::move(info));
}

const ControllerInfo* ControllerRegistry::find(const std::string& name) const {
    for (const auto& i : m_infos)
        if (i.name == name) return &i;
    return nullptr;
}

const ControllerInfo& ControllerRegistry::require(const std::string& name) const {
    if (const ControllerInfo* info = find(name)) return *info;
    std::string names;
    std::vector<std::string> list;
    for (const auto& i : m_infos) {
        names += (names.empty() ? "" : ", ") + i.name;
        list.push_back(i.name);
    }
    throw ConfigError("controller", name,
                      "unknown controller (registered: " + names + ")" + didYouMean(name, list));
}

std::unique_ptr<Controller> ControllerRegistry::create(const std::string& name,
                                                       const ControllerContext& ctx) const {
    const ControllerInfo* info = &require(name);
    if (!info->factory)
        throw ConfigError("controller", name, "is a controller of several tables only (specimen = car)");
    return info->factory(ctx);
}

std::unique_ptr<MultiChannelController> ControllerRegistry::createForTables(const std::string& name,
                                                                            const ControllerContext& ctx,
                                                                            size_t tables) const {
    const ControllerInfo* info = find(name);
    if (info && info->multiFactory) {
        std::unique_ptr<MultiChannelController> c = info->multiFactory(ctx, tables);
        if (!c || c->channels() != tables)
            throw ConfigError("controller", name,
                              "its multi-channel factory did not build a controller of " +
                                  std::to_string(tables) + " tables");
        return c;
    }
    std::vector<std::unique_ptr<Controller>> laws;
    for (size_t j = 0; j < tables; ++j) laws.push_back(create(name, ctx));
    return std::make_unique<DecentralizedController>(std::move(laws));
}

DecentralizedController::DecentralizedController(std::vector<std::unique_ptr<Controller>> laws)
    : m_owned(std::move(laws)), m_numbered(true) {
    for (auto& l : m_owned) m_laws.push_back(l.get());
}

DecentralizedController::DecentralizedController(Controller& law) : m_laws{&law}, m_numbered(false) {}

std::vector<std::string> DecentralizedController::signalNames() const {
    if (!m_numbered) return m_laws[0]->signalNames();
    std::vector<std::string> names;
    m_signalCounts.clear();
    for (size_t j = 0; j < m_laws.size(); ++j) {
        const std::vector<std::string> own = m_laws[j]->signalNames();
        m_signalCounts.push_back(own.size());
        for (const auto& n : own) names.push_back(n + "_" + std::to_string(j + 1));
    }
    return names;
}

void DecentralizedController::signalValues(double* out, size_t n) const {
    if (!m_numbered) {
        m_laws[0]->signalValues(out, n);
        return;
    }
    for (size_t j = 0; j < m_laws.size() && j < m_signalCounts.size(); ++j) {
        const size_t c = std::min(m_signalCounts[j], n);
        m_laws[j]->signalValues(out, c);
        out += c;
        n -= c;
    }
}

std::string DecentralizedController::checkReference(double maxFrequencyHz) const {
    return m_laws[0]->checkReference(maxFrequencyHz);  // the laws are alike
}

void DecentralizedController::attachReference(const ReferenceSource& source) {
    m_views.clear();
    for (size_t j = 0; j < m_laws.size(); ++j) {
        auto* user = dynamic_cast<ReferencePreviewUser*>(m_laws[j]);
        if (!user) continue;
        if (!m_numbered) {
            user->attachPreview(source);  // the one table's preview is the source's own
            continue;
        }
        m_views.push_back(std::make_unique<ChannelReference>(source, j));
        user->attachPreview(*m_views.back());
    }
}

bool isSpecimenKey(const std::string& key) {
    for (const char* p : {"vehicle.", "car.", "spring.", "bridge.", "seismic.", "irregularity", "load",
                          "train", "faults.", "spread."})
        if (key.rfind(p, 0) == 0) return true;
    return key == "specimen" || key == "gravity";
}

ControllerContext controllerContext(const std::string& name, const Config& cfg, double Ts) {
    const ControllerInfo* info = ControllerRegistry::instance().find(name);
    const PlantParams plant = PlantParams::fromConfig(cfg);
    ControllerContext ctx;
    ctx.Ts = Ts;
    ctx.table = plant.table;
    if (info && info->usesSpecimen) {
        ctx.specimen = plant;
        ctx.ownedConfig = std::make_shared<const Config>(cfg);
    } else {
        ctx.ownedConfig = std::make_shared<const Config>(cfg.without(
            isSpecimenKey,
            "is specimen knowledge: a table controller knows the table, not the specimen (a controller "
            "that needs it is registered with usesSpecimen)"));
    }
    ctx.config = ctx.ownedConfig.get();
    return ctx;
}

}  // namespace vrths
