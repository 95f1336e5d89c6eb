#include "Plugin.h"

#include <dlfcn.h>

#include <cstring>
#include <memory>
#include <set>
#include <stdexcept>

#include "LinearModel.h"
#include "models/Numbers.h"
#include "models/Text.h"

namespace vrths {

namespace {

constexpr uint32_t kMessageSize = 1024;  // the host's buffers for a plug-in's messages

/// Copies message into err[0..size), NUL-terminated, truncated to fit.
void putMessage(const std::string& message, char* err, uint32_t size) {
    if (!err || size == 0) return;
    const size_t n = std::min<size_t>(message.size(), size - 1);
    std::memcpy(err, message.data(), n);
    err[n] = '\0';
}

/// Runs f for a plug-in: no exception leaves the host's C functions.
template <class F>
vrths_status hostCall(char* err, uint32_t size, F&& f) noexcept {
    try {
        f();
        return VRTHS_OK;
    } catch (const ConfigError& e) {
        putMessage(e.what(), err, size);
        return VRTHS_BAD_CONFIG;
    } catch (const std::exception& e) {
        putMessage(e.what(), err, size);
        return VRTHS_FAILED;
    } catch (...) {
        putMessage("unknown exception", err, size);
        return VRTHS_FAILED;
    }
}

/// The message a plug-in wrote (bounded, one line), or a default naming the status.
std::string messageOf(const char* err, vrths_status status, const std::string& who, const char* call) {
    const std::string m = oneLine(std::string(err, strnlen(err, kMessageSize)));
    return m.empty() ? who + ": " + call + " failed (status " + std::to_string(status) + ") without a message"
                     : m;
}

/// The host's state behind one instance's vrths_context: the C++ context
/// it was built from, the arrays the C one points into, the preview.
struct InstanceContext {
    ControllerContext cpp;
    std::vector<double> masses, stiffnesses, dampings;
    const ReferenceSource* preview = nullptr;
    vrths_context c{};
};

InstanceContext& contextOf(const vrths_context* c) { return *static_cast<InstanceContext*>(c->host_data); }

/// The C measurement of y (its a_masses point into y's).
vrths_measurement cMeasurement(const Measurement& y) {
    vrths_measurement m{};
    m.struct_size = sizeof(vrths_measurement);
    m.n_masses = uint32_t(y.a_masses.size());
    m.t = y.t;
    m.x_table = y.x_table;
    m.a_table = y.a_table;
    m.F_actuator = y.F_actuator;
    m.a_masses = y.a_masses.data();
    return m;
}

}  // namespace
}  // namespace vrths

/// A host controller a plug-in wraps (opaque to the plug-in).
struct vrths_inner {
    std::unique_ptr<vrths::Controller> law;
    std::vector<std::string> names;
    vrths::Measurement y;  // reused: no allocation per sample
};

namespace vrths {
namespace {

vrths_status hostGetReal(const vrths_context* ctx, const char* key, double* value, char* err, uint32_t size) {
    return hostCall(err, size, [&] { *value = contextOf(ctx).cpp.config->getReal(key); });
}

vrths_status hostGetInt(const vrths_context* ctx, const char* key, int64_t* value, char* err, uint32_t size) {
    return hostCall(err, size, [&] { *value = contextOf(ctx).cpp.config->getInt(key); });
}

vrths_status hostGetText(const vrths_context* ctx, const char* key, char* value, uint32_t valueSize,
                         uint32_t* length, char* err, uint32_t size) {
    return hostCall(err, size, [&] {
        const std::string& text = contextOf(ctx).cpp.config->getString(key);
        *length = uint32_t(text.size());
        if (text.size() >= valueSize)
            throw std::runtime_error(std::string("the value of ") + key + " needs " +
                                     std::to_string(text.size() + 1) + " bytes");
        putMessage(text, value, valueSize);
    });
}

vrths_status hostInnerCreate(const vrths_context* ctx, const char* name, vrths_inner** inner, char* err,
                             uint32_t size) {
    return hostCall(err, size, [&] {
        auto made = std::make_unique<vrths_inner>();
        made->law = ControllerRegistry::instance().create(name, contextOf(ctx).cpp);
        *inner = made.release();
    });
}

void hostInnerDestroy(vrths_inner* inner) { delete inner; }

vrths_status hostInnerUpdate(vrths_inner* inner, double x_ref, const vrths_measurement* y, double* u,
                             char* err, uint32_t size) {
    return hostCall(err, size, [&] {
        Measurement& m = inner->y;
        m.t = y->t;
        m.x_table = y->x_table;
        m.a_table = y->a_table;
        m.F_actuator = y->F_actuator;
        // A plug-in's own measurement: its struct_size says which fields it has.
        const bool masses = VRTHS_PLUGIN_HAS(y, vrths_measurement, a_masses) && y->a_masses;
        m.a_masses.assign(y->a_masses, y->a_masses + (masses ? y->n_masses : 0));
        *u = inner->law->update(x_ref, m);
    });
}

uint32_t hostInnerSignalCount(vrths_inner* inner) {
    char err[kMessageSize];
    if (hostCall(err, sizeof err, [&] { inner->names = inner->law->signalNames(); }) != VRTHS_OK)
        inner->names.clear();
    return uint32_t(inner->names.size());
}

const char* hostInnerSignalName(vrths_inner* inner, uint32_t i) {
    return i < inner->names.size() ? inner->names[i].c_str() : "";
}

vrths_status hostInnerSignalValues(vrths_inner* inner, double* out, uint32_t n, char* err, uint32_t size) {
    return hostCall(err, size, [&] { inner->law->signalValues(out, n); });
}

uint32_t hostInnerCheckReference(vrths_inner* inner, double maxHz, char* warning, uint32_t size) {
    std::string w;
    char err[kMessageSize];
    hostCall(err, sizeof err, [&] { w = inner->law->checkReference(maxHz); });
    putMessage(w, warning, size);
    return uint32_t(w.size());
}

uint32_t hostPreviewKnown(const vrths_context* ctx, double t, double* out, uint32_t n) {
    const ReferenceSource* source = contextOf(ctx).preview;
    size_t written = 0;
    char err[kMessageSize];
    if (source) hostCall(err, sizeof err, [&] { written = source->previewKnown(t, out, n); });
    return uint32_t(written);
}

const vrths_host& host() {
    static const vrths_host h = {
        sizeof(vrths_host),   VRTHS_PLUGIN_ABI_VERSION, hostGetReal,           hostGetInt,
        hostGetText,          hostInnerCreate,          hostInnerDestroy,      hostInnerUpdate,
        hostInnerSignalCount, hostInnerSignalName,      hostInnerSignalValues, hostInnerCheckReference,
        hostPreviewKnown,
    };
    return h;
}

/// The C context of a plug-in instance built from ctx.
std::unique_ptr<InstanceContext> instanceContext(const ControllerContext& ctx) {
    auto ic = std::make_unique<InstanceContext>();
    ic->cpp = ctx;
    vrths_context& c = ic->c;
    c.struct_size = sizeof(vrths_context);
    c.abi_version = VRTHS_PLUGIN_ABI_VERSION;
    c.Ts = ctx.Ts;
    const TableParams& t = ctx.table;
    c.valve_gain = t.valveGain;
    c.kp = t.kp;
    c.supply_pressure = t.supplyPressure;
    c.oil_density = t.oilDensity;
    c.piston_area = t.pistonArea;
    c.leakage = t.leakage;
    c.volume = t.volume;
    c.bulk_modulus = t.bulkModulus;
    c.platen_mass = t.platenMass;
    // The identified model as configured (unchecked: the law that uses it checks it).
    const LinearModelParams model = LinearModelParams::params().read(*ctx.config);
    c.model_a31 = model.a31;
    c.model_a32 = model.a32;
    c.model_a33 = model.a33;
    c.model_b3 = model.b3;
    const double m = ctx.config->getReal("model.platen_mass");
    c.model_platen_mass = m > 0 ? m : t.platenMass;
    const SensorParams sensors = SensorParams::params().read(*ctx.config);
    c.sensor_noise = sensors.noise ? 1 : 0;
    c.displacement_noise_rms = sensors.noise ? sensors.displacementRms : 0;
    c.acceleration_noise_rms = sensors.noise ? sensors.accelerationRms : 0;
    c.force_noise_rms = sensors.noise ? sensors.forceRms : 0;
    if (ctx.specimen) {
        const PlantParams& p = *ctx.specimen;
        c.has_specimen = 1;
        c.specimen = p.specimen == SpecimenKind::Off ? 0 : p.isCar() ? 2 : 1;
        c.tables = p.numTables();
        if (p.specimen == SpecimenKind::Quarter) {
            c.wheel_mass = p.vehicle.wheelMass;
            ic->masses = p.vehicle.masses;
            ic->stiffnesses = p.vehicle.stiffnesses;
            ic->dampings = p.vehicle.dampings;
            c.n_masses = uint32_t(ic->masses.size());
            c.masses = ic->masses.data();
            c.stiffnesses = ic->stiffnesses.data();
            c.dampings = ic->dampings.data();
        }
    }
    c.host = &host();
    c.host_data = ic.get();
    return ic;
}

/// A plug-in's controller instance: vrths's Controller over the C table.
class PluginController : public Controller, public ReferencePreviewUser {
public:
    PluginController(std::shared_ptr<const vrths_plugin> table, std::string name,
                     const ControllerContext& ctx)
        : m_table(std::move(table)), m_name(std::move(name)), m_ctx(instanceContext(ctx)) {
        char err[kMessageSize] = "";
        void* instance = nullptr;
        const vrths_status s = m_table->create(&m_ctx->c, &instance, err, sizeof err);
        if (s == VRTHS_BAD_CONFIG) throw ConfigError(messageOf(err, s, who(), "create"));
        if (s != VRTHS_OK || !instance) throw std::runtime_error(messageOf(err, s, who(), "create"));
        m_instance = instance;
    }
    ~PluginController() override { m_table->destroy(m_instance); }
    PluginController(const PluginController&) = delete;
    PluginController& operator=(const PluginController&) = delete;

    double update(double x_ref, const Measurement& y) override {
        char err[kMessageSize] = "";
        if (!m_started) {
            m_started = true;
            if (m_table->reset) fail(m_table->reset(m_instance, err, sizeof err), err, "reset");
        }
        const vrths_measurement m = cMeasurement(y);
        double u = 0;
        fail(m_table->update(m_instance, x_ref, &m, &u, err, sizeof err), err, "update");
        return u;
    }

    std::vector<std::string> signalNames() const override {
        std::vector<std::string> names;
        const uint32_t n =
            m_table->signal_count && m_table->signal_name ? m_table->signal_count(m_instance) : 0;
        for (uint32_t i = 0; i < n; ++i) {
            const char* name = m_table->signal_name(m_instance, i);
            names.emplace_back(name ? name : "");
        }
        return names;
    }

    void signalValues(double* out, size_t n) const override {
        if (!m_table->signal_values || n == 0) return;
        char err[kMessageSize] = "";
        fail(m_table->signal_values(m_instance, out, uint32_t(n), err, sizeof err), err, "signal_values");
    }

    std::vector<std::pair<std::string, double>> signals() const override {
        const std::vector<std::string> names = signalNames();
        std::vector<double> values(names.size());
        signalValues(values.data(), values.size());
        std::vector<std::pair<std::string, double>> out;
        for (size_t i = 0; i < names.size(); ++i) out.emplace_back(names[i], values[i]);
        return out;
    }

    std::string checkReference(double maxFrequencyHz) const override {
        if (!m_table->check_reference) return "";
        char warning[kMessageSize] = "";
        m_table->check_reference(m_instance, maxFrequencyHz, warning, sizeof warning);
        return oneLine(std::string(warning, strnlen(warning, sizeof warning)));
    }

    void attachPreview(const ReferenceSource& source) override { m_ctx->preview = &source; }

private:
    std::string who() const { return "controller '" + m_name + "'"; }
    /// A failed call is the controller's failure (the loop's controller.error).
    void fail(vrths_status s, const char* err, const char* call) const {
        if (s != VRTHS_OK) throw std::runtime_error(messageOf(err, s, who(), call));
    }

    std::shared_ptr<const vrths_plugin> m_table;
    std::string m_name;
    std::unique_ptr<InstanceContext> m_ctx;
    void* m_instance = nullptr;
    bool m_started = false;
};

std::string text(const char* s) { return s ? std::string(s) : std::string(); }

/// A numeric default in the exact format (the text `vrths config` prints); as it is when it does not read.
std::string exactDefault(const std::string& value, ParamType type) {
    if (trim(value) != value) return value;  // validateControllerInfo says why
    try {
        if (type == ParamType::Real) return formatExact(parseReal("default", value));
        if (type == ParamType::RealList) return formatExact(parseRealList("default", value));
    } catch (const ConfigError&) {
    }
    return value;
}

/// Gives a tunable named as a key, or a pole-list key's coordinate, its get and set.
void resolveTunable(TunableParam& t, const std::vector<ParamSpec>& own) {
    const auto declared = [&own](const std::string& k) {
        for (const auto& p : own)
            if (p.key == k) return true;
        return findParameter(k) != nullptr;
    };
    if (declared(t.name)) {
        const TunableParam k = keyTunable(t.name, t.unit, t.help, t.scale, t.lower, t.upper);
        t.get = k.get;
        t.set = k.set;
        return;
    }
    const auto dot = t.name.rfind('.');
    if (dot == std::string::npos || !declared(t.name.substr(0, dot))) return;
    for (const TunableParam& c : poleTunables(t.name.substr(0, dot)))
        if (c.name == t.name) {
            t.get = c.get;
            t.set = c.set;
        }
}

}  // namespace

ControllerInfo pluginControllerInfo(const vrths_plugin* table, const std::string& path) {
    const std::string file = oneLine(path, 2 * kQuoteChars);
    if (!table) throw ConfigError("plugin", path, "vrths_plugin_entry returned no table");
    if (table->abi_version != VRTHS_PLUGIN_ABI_VERSION)
        throw ConfigError("--plugin " + file + ": ABI version " + std::to_string(table->abi_version) +
                          ", this vrths speaks " + std::to_string(VRTHS_PLUGIN_ABI_VERSION));
    if (table->struct_size < kMinPluginTableSize)
        throw ConfigError("--plugin " + file + ": its table is " + std::to_string(table->struct_size) +
                          " bytes, this vrths needs at least " + std::to_string(kMinPluginTableSize) +
                          " (ABI version " + std::to_string(VRTHS_PLUGIN_ABI_VERSION) + ")");
    // The fields this host knows; a newer table's appended ones are not read.
    auto copy = std::make_shared<vrths_plugin>();
    std::memcpy(copy.get(), table, sizeof(vrths_plugin));
    if (!copy->create || !copy->destroy || !copy->update)
        throw ConfigError("plugin", path, "its table lacks create, destroy or update");
    if ((copy->n_params && !copy->params) || (copy->n_tunables && !copy->tunables))
        throw ConfigError("plugin", path, "its table counts parameters or tunables it does not point to");

    ControllerInfo info;
    info.name = text(copy->name);
    info.description = text(copy->description);
    info.usesSpecimen = copy->uses_specimen != 0;
    for (uint32_t i = 0; i < copy->n_params; ++i) {
        const vrths_param& c = copy->params[i];
        ParamSpec p;
        p.key = text(c.key);
        if (c.type < VRTHS_PARAM_REAL || c.type > VRTHS_PARAM_TEXT)
            throw ConfigError("plugin", path, "parameter '" + oneLine(p.key, kQuoteChars) + "' has no type");
        if (c.check < VRTHS_CHECK_NONE || c.check > VRTHS_CHECK_NON_EMPTY)
            throw ConfigError("plugin", path, "parameter '" + oneLine(p.key, kQuoteChars) + "' has no check");
        if (c.n_choices && !c.choices)
            throw ConfigError(
                "plugin", path,
                "parameter '" + oneLine(p.key, kQuoteChars) + "' counts choices it does not point to");
        p.type = ParamType(c.type);
        p.check = ParamCheck(c.check);
        p.defaultValue = exactDefault(text(c.default_value), p.type);
        p.unit = text(c.unit);
        p.help = text(c.help);
        for (uint32_t j = 0; j < c.n_choices; ++j) p.choices.push_back(text(c.choices[j]));
        info.parameters.push_back(std::move(p));
    }
    for (uint32_t i = 0; i < copy->n_tunables; ++i) {
        const vrths_tunable& c = copy->tunables[i];
        TunableParam t;
        t.name = text(c.name);
        t.unit = text(c.unit);
        t.help = text(c.help);
        t.scale = c.scale == VRTHS_TUNE_LOG ? TuneScale::Log : TuneScale::Linear;
        t.lower = c.lower;
        t.upper = c.upper;
        t.maxRateFraction = c.max_rate_fraction;
        resolveTunable(t, info.parameters);
        info.tunables.push_back(std::move(t));
    }
    const std::string name = info.name;
    info.factory = [copy, name](const ControllerContext& ctx) -> std::unique_ptr<Controller> {
        return std::make_unique<PluginController>(copy, name, ctx);
    };
    return info;
}

void loadPlugin(const std::string& path) {
    static std::set<std::string> loaded;
    if (loaded.count(path)) return;
    // A bare file name would make dlopen search the library path: require a path.
    const std::string where = path.find('/') == std::string::npos ? "./" + path : path;
    // RTLD_LOCAL: a plug-in needs nothing of the host's symbols and two
    // plug-ins' (their C++ wrapper's inline code) stay apart.
    void* handle = dlopen(where.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) throw ConfigError("plugin", path, "cannot load: " + oneLine(dlerror(), 2 * kQuoteChars));
    auto entry = reinterpret_cast<vrths_plugin_entry_fn>(dlsym(handle, VRTHS_PLUGIN_ENTRY_NAME));
    if (!entry) {
        const bool old = dlsym(handle, "vrths_plugin_register") != nullptr;
        dlclose(handle);
        throw ConfigError("plugin", path,
                          old ? "is a plug-in of the C++ API (vrths_plugin_register): rebuild it against "
                                "controllers/plugin/vrths_plugin.hpp (C ABI version " +
                                    std::to_string(VRTHS_PLUGIN_ABI_VERSION) + ")"
                              : "has no vrths_plugin_entry entry point");
    }
    ControllerRegistry::instance().add(pluginControllerInfo(entry(), path));
    loaded.insert(path);  // the handle stays open for the life of the process
}

}  // namespace vrths
