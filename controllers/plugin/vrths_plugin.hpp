#pragma once
// Header-only C++ over the C ABI of vrths_plugin.h: write a controller plug-in
// as a class with update(x_ref, y), declare its registration, and
// VRTHS_PLUGIN(function) produces the entry point and the C table.
//
//   class MyLaw : public vrths::plugin::Controller {
//   public:
//       explicit MyLaw(const vrths::plugin::Context& ctx) : m_gain(ctx.real("mylaw.gain")) {}
//       double update(double x_ref, const vrths::plugin::Measurement& y) override {
//           return x_ref + m_gain * (x_ref - y.x_table);
//       }
//   private:
//       double m_gain;
//   };
//   vrths::plugin::Registration myLaw() {
//       return {"mylaw", "my control law",
//               {vrths::plugin::Param::real("mylaw.gain", 2.0, "-", "the law's gain",
//                                           vrths::plugin::Check::Positive)},
//               [](const vrths::plugin::Context& ctx) { return std::make_unique<MyLaw>(ctx); }};
//   }
//   VRTHS_PLUGIN(myLaw)
//
// Everything of C++ (strings, vectors, exceptions, the classes below) stays
// inside the plug-in: at the boundary every call is caught, a ConfigError
// becomes VRTHS_BAD_CONFIG (exit 2, its message shown), any other exception
// VRTHS_FAILED (in update: the run stops with limit controller.error, as a
// built-in controller that throws). The code is compiled into the plug-in,
// so a plug-in built with one vrths runs with another that speaks its ABI.

#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "vrths_plugin.h"

namespace vrths::plugin {

/// Bad input: a key's value, a missing key (vrths's ConfigError, exit 2).
class ConfigError : public std::runtime_error {
public:
    /// "invalid value 'VALUE' for KEY: reason", as vrths words it.
    ConfigError(const std::string& key, const std::string& value, const std::string& reason)
        : std::runtime_error("invalid value '" + value + "' for " + key + ": " + reason) {}
    explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
};

/// The readings of one sample (SI units; vrths_plugin.h).
using Measurement = vrths_measurement;

enum class Check {
    None = VRTHS_CHECK_NONE,
    Positive = VRTHS_CHECK_POSITIVE,
    NonNegative = VRTHS_CHECK_NON_NEGATIVE,
    NonEmpty = VRTHS_CHECK_NON_EMPTY
};
enum class Scale { Linear = VRTHS_TUNE_LINEAR, Log = VRTHS_TUNE_LOG };

namespace detail {

constexpr uint32_t kMessage = 512;  // the wrapper's buffers for the host's messages

/// The shortest %g text that reads back as v (vrths spells it in its own format).
inline std::string number(double v) {
    char buf[40];
    for (int p = 1; p <= 17; ++p) {
        std::snprintf(buf, sizeof buf, "%.*g", p, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

/// Copies message into err[0..size), NUL-terminated.
inline void put(const std::string& message, char* err, uint32_t size) {
    if (!err || size == 0) return;
    const size_t n = message.size() < size - 1 ? message.size() : size - 1;
    std::memcpy(err, message.data(), n);
    err[n] = '\0';
}

/// Runs f, turning an exception into a status and its message.
template <class F>
vrths_status guard(char* err, uint32_t size, F&& f) noexcept {
    try {
        f();
        return VRTHS_OK;
    } catch (const ConfigError& e) {
        put(e.what(), err, size);
        return VRTHS_BAD_CONFIG;
    } catch (const std::exception& e) {
        put(e.what(), err, size);
        return VRTHS_FAILED;
    } catch (...) {
        put("unknown exception", err, size);
        return VRTHS_FAILED;
    }
}

/// Throws the host's failure status with its message.
inline void check(vrths_status status, const char* message) {
    if (status == VRTHS_OK) return;
    if (status == VRTHS_BAD_CONFIG) throw ConfigError(message);
    throw std::runtime_error(message);
}

}  // namespace detail

/// One configuration key of the controller (vrths's ParamSpec builder).
struct Param {
    std::string key;
    vrths_param_type type = VRTHS_PARAM_REAL;
    std::string defaultValue, unit, help;
    Check check = Check::None;
    std::vector<std::string> choices;

    static Param real(std::string key, double def, std::string unit, std::string help,
                      Check check = Check::None) {
        return {std::move(key),
                VRTHS_PARAM_REAL,
                detail::number(def),
                std::move(unit),
                std::move(help),
                check,
                {}};
    }
    static Param integer(std::string key, long def, std::string unit, std::string help,
                         Check check = Check::None) {
        return {std::move(key),
                VRTHS_PARAM_INT,
                std::to_string(def),
                std::move(unit),
                std::move(help),
                check,
                {}};
    }
    static Param realList(std::string key, const std::vector<double>& def, std::string unit, std::string help,
                          Check check = Check::None) {
        std::string text;
        for (double v : def) text += (text.empty() ? "" : ",") + detail::number(v);
        return {std::move(key), VRTHS_PARAM_REAL_LIST, text, std::move(unit), std::move(help), check, {}};
    }
    static Param text(std::string key, std::string def, std::string unit, std::string help,
                      Check check = Check::None) {
        return {
            std::move(key), VRTHS_PARAM_TEXT, std::move(def), std::move(unit), std::move(help), check, {}};
    }
    static Param choice(std::string key, std::string def, std::vector<std::string> choices,
                        std::string help) {
        return {std::move(key),  VRTHS_PARAM_CHOICE, std::move(def),    "-",
                std::move(help), Check::None,        std::move(choices)};
    }
    static Param flag(std::string key, bool def, std::string help) {
        return choice(std::move(key), def ? "on" : "off", {"on", "off"}, std::move(help));
    }
};

/// A coordinate `vrths tune` may search (vrths_tunable).
struct Tunable {
    std::string name, unit, help;
    Scale scale = Scale::Linear;
    double lower = 0, upper = 0;
    double maxRateFraction = 0;
};

/// A controller the host built by name (a built-in or another plug-in's):
/// a plug-in may wrap one, as `extrap` wraps drc.
class Inner {
public:
    Inner(const vrths_context* ctx, const std::string& name) : m_host(ctx->host) {
        char err[detail::kMessage] = "";
        vrths_inner* inner = nullptr;
        detail::check(m_host->inner_create(ctx, name.c_str(), &inner, err, sizeof err), err);
        m_inner = inner;
    }
    Inner(const Inner&) = delete;
    Inner& operator=(const Inner&) = delete;
    ~Inner() {
        if (m_inner) m_host->inner_destroy(m_inner);
    }

    double update(double x_ref, const Measurement& y) {
        char err[detail::kMessage] = "";
        double u = 0;
        detail::check(m_host->inner_update(m_inner, x_ref, &y, &u, err, sizeof err), err);
        return u;
    }
    std::vector<std::string> signalNames() const {
        std::vector<std::string> names;
        const uint32_t n = m_host->inner_signal_count(m_inner);
        for (uint32_t i = 0; i < n; ++i) names.emplace_back(m_host->inner_signal_name(m_inner, i));
        return names;
    }
    void signalValues(double* out, size_t n) const {
        char err[detail::kMessage] = "";
        detail::check(m_host->inner_signal_values(m_inner, out, uint32_t(n), err, sizeof err), err);
    }
    std::string checkReference(double maxFrequencyHz) const {
        char warning[detail::kMessage] = "";
        m_host->inner_check_reference(m_inner, maxFrequencyHz, warning, sizeof warning);
        return warning;
    }

private:
    const vrths_host* m_host;
    vrths_inner* m_inner = nullptr;
};

/// What an instance knows when it is built (vrths_context): the table, the
/// sample period, the keys it may read, the host's controllers.
class Context {
public:
    explicit Context(const vrths_context* ctx) : m_ctx(ctx) {}
    const vrths_context& raw() const { return *m_ctx; }
    double Ts() const { return m_ctx->Ts; }
    /// A key's value; ConfigError when the key is unknown, not a number or specimen knowledge.
    double real(const std::string& key) const {
        char err[detail::kMessage] = "";
        double v = 0;
        detail::check(m_ctx->host->get_real(m_ctx, key.c_str(), &v, err, sizeof err), err);
        return v;
    }
    long integer(const std::string& key) const {
        char err[detail::kMessage] = "";
        int64_t v = 0;
        detail::check(m_ctx->host->get_int(m_ctx, key.c_str(), &v, err, sizeof err), err);
        return long(v);
    }
    std::string text(const std::string& key) const {
        char err[detail::kMessage] = "";
        std::string value(64, '\0');
        uint32_t length = 0;
        vrths_status s = m_ctx->host->get_text(m_ctx, key.c_str(), &value[0], uint32_t(value.size()), &length,
                                               err, sizeof err);
        if (s == VRTHS_FAILED && length >= value.size()) {  // too short: once more with room
            value.assign(size_t(length) + 1, '\0');
            s = m_ctx->host->get_text(m_ctx, key.c_str(), &value[0], uint32_t(value.size()), &length, err,
                                      sizeof err);
        }
        detail::check(s, err);
        value.resize(length);
        return value;
    }
    /// The controller registered as name, built with this context.
    std::unique_ptr<Inner> controller(const std::string& name) const {
        return std::make_unique<Inner>(m_ctx, name);
    }
    /// The known part of the reference ahead into out[0..n); the number written.
    size_t previewKnown(double t, double* out, size_t n) const {
        return m_ctx->host->preview_known(m_ctx, t, out, uint32_t(n));
    }

private:
    const vrths_context* m_ctx;
};

/// A control law: update() once per sample, in order from k = 0, returns
/// u[k] [m] held until the next sample (vrths's Controller contract).
class Controller {
public:
    virtual ~Controller() = default;
    virtual double update(double x_ref, const Measurement& y) = 0;
    /// Named internal signals (extra columns): names read once, values after every update.
    virtual std::vector<std::string> signalNames() const { return {}; }
    virtual void signalValues(double* out, size_t n) const {}
    /// A warning when a reference up to maxFrequencyHz violates the design; "" when fine.
    virtual std::string checkReference(double maxFrequencyHz) const { return ""; }
    /// Back to the state just after construction (called before sample 0).
    virtual void reset() {}
};

using Factory = std::function<std::unique_ptr<Controller>(const Context&)>;

/// The controller's registration (vrths_plugin's fields; the host checks it
/// as a built-in's).
struct Registration {
    std::string name;
    std::string description;  ///< one line
    std::vector<Param> params;
    Factory factory;
    std::vector<Tunable> tunables = {};
    bool usesSpecimen = false;
};

namespace detail {

/// The C table of one registration and the storage its pointers point into.
class Table {
public:
    explicit Table(Registration (*make)()) : m_reg(make()) {
        for (const Param& p : m_reg.params) {
            std::vector<const char*> c;
            for (const auto& s : p.choices) c.push_back(s.c_str());
            m_choices.push_back(std::move(c));
        }
        for (size_t i = 0; i < m_reg.params.size(); ++i) {
            const Param& p = m_reg.params[i];
            m_params.push_back({p.key.c_str(), p.type, p.defaultValue.c_str(), p.unit.c_str(), p.help.c_str(),
                                int32_t(p.check), m_choices[i].data(), uint32_t(m_choices[i].size())});
        }
        for (const Tunable& t : m_reg.tunables)
            m_tunables.push_back({t.name.c_str(), t.unit.c_str(), t.help.c_str(), int32_t(t.scale), t.lower,
                                  t.upper, t.maxRateFraction});
        m_table.abi_version = VRTHS_PLUGIN_ABI_VERSION;
        m_table.struct_size = sizeof(vrths_plugin);
        m_table.name = m_reg.name.c_str();
        m_table.description = m_reg.description.c_str();
        m_table.params = m_params.data();
        m_table.n_params = uint32_t(m_params.size());
        m_table.tunables = m_tunables.data();
        m_table.n_tunables = uint32_t(m_tunables.size());
        m_table.uses_specimen = m_reg.usesSpecimen ? 1 : 0;
        m_table.create = &Table::create;
        m_table.destroy = &Table::destroy;
        m_table.reset = &Table::reset;
        m_table.update = &Table::update;
        m_table.signal_count = &Table::signalCount;
        m_table.signal_name = &Table::signalName;
        m_table.signal_values = &Table::signalValues;
        m_table.check_reference = &Table::checkReference;
    }
    const vrths_plugin* table() const { return &m_table; }
    static Table*& current() {
        static Table* t = nullptr;
        return t;
    }

private:
    struct Instance {
        std::unique_ptr<Controller> law;
        std::vector<std::string> names;
    };
    static Instance& of(void* p) { return *static_cast<Instance*>(p); }

    static vrths_status create(const vrths_context* ctx, void** instance, char* err, uint32_t size) {
        return guard(err, size, [&] {
            auto law = current()->m_reg.factory(Context(ctx));
            if (!law) throw std::runtime_error(current()->m_reg.name + ": the factory built no controller");
            *instance = new Instance{std::move(law), {}};
        });
    }
    static void destroy(void* instance) { delete static_cast<Instance*>(instance); }
    static vrths_status reset(void* instance, char* err, uint32_t size) {
        return guard(err, size, [&] { of(instance).law->reset(); });
    }
    static vrths_status update(void* instance, double x_ref, const vrths_measurement* y, double* u, char* err,
                               uint32_t size) {
        return guard(err, size, [&] { *u = of(instance).law->update(x_ref, *y); });
    }
    static uint32_t signalCount(void* instance) {
        Instance& in = of(instance);
        char err[kMessage];
        if (guard(err, sizeof err, [&] { in.names = in.law->signalNames(); }) != VRTHS_OK) in.names.clear();
        return uint32_t(in.names.size());
    }
    static const char* signalName(void* instance, uint32_t i) {
        const Instance& in = of(instance);
        return i < in.names.size() ? in.names[i].c_str() : "";
    }
    static vrths_status signalValues(void* instance, double* out, uint32_t n, char* err, uint32_t size) {
        return guard(err, size, [&] { of(instance).law->signalValues(out, n); });
    }
    static uint32_t checkReference(void* instance, double maxHz, char* warning, uint32_t size) {
        std::string w;
        char err[kMessage];
        guard(err, sizeof err, [&] { w = of(instance).law->checkReference(maxHz); });
        put(w, warning, size);
        return uint32_t(w.size());
    }

    Registration m_reg;
    std::vector<std::vector<const char*>> m_choices;
    std::vector<vrths_param> m_params;
    std::vector<vrths_tunable> m_tunables;
    vrths_plugin m_table{};
};

/// The table of make's registration, built once; nullptr when building it threw.
inline const vrths_plugin* entry(Registration (*make)()) noexcept {
    try {
        static Table table(make);
        Table::current() = &table;
        return table.table();
    } catch (...) {
        return nullptr;
    }
}

}  // namespace detail
}  // namespace vrths::plugin

/// The plug-in's entry point for the registration that make() returns (one
/// controller per plug-in).
#define VRTHS_PLUGIN(make)                                                        \
    extern "C" VRTHS_PLUGIN_EXPORT const vrths_plugin* vrths_plugin_entry(void) { \
        return ::vrths::plugin::detail::entry(&make);                             \
    }
