#pragma once
// Controller interface of vrths. A controller law is a plain C++ class (Eigen
// allowed, Simbody never): at each sample instant t_k = k*T_s it receives the
// reference x_r[k] and the (possibly noisy) measurements y[k] and returns the
// command u[k] that the sampled loop holds (zero-order hold) on
// [t_k, t_{k+1}). Timing contract: update() is called exactly once per
// sample, in order, starting with k = 0 at t = 0; u[k] may depend on y[k]
// (no artificial one-sample delay is added by the loop).
//
// Controllers are found by name in the ControllerRegistry. A registration
// carries a one-line description, the controller's own configuration
// parameters (declared into the Config registry, so `vrths config` prints
// them and `--key value` sets them), and a factory.

#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "Tunable.h"
#include "models/Config.h"
#include "models/Parameters.h"
#include "models/Signals.h"

namespace vrths {

/// What a controller may know when it is built: what a laboratory knows of
/// its own table, not the specimen (docs/CONTROLLERS.md, "What a controller
/// knows"). Build it with controllerContext().
struct ControllerContext {
    double Ts = 1e-3;  ///< sample period [s]
    /// The keys the controller may read: its own, the identified table model
    /// (model.*), the table (table.*), the sample rate, the sensors' noise
    /// levels, the run's test signal and limits. Without specimenKnowledge
    /// the specimen's and the test conditions' keys (isSpecimenKey) are
    /// absent: reading one throws ConfigError.
    const Config* config = nullptr;
    TableParams table;  ///< the table's nominal parameters (Tab. 2), the platen mass m_t included
    /// The specimen's nominal parameters (vehicle, whether it is on): only
    /// for a controller registered with usesSpecimen.
    std::optional<PlantParams> specimen;
    std::shared_ptr<const Config> ownedConfig;  ///< keeps *config alive when the context made it
};

/// Keys a table controller does not know unless it declares usesSpecimen:
/// the specimen (specimen, vehicle.*, car.*, spring.*), the numerical
/// substructure and its track or record (bridge.*, seismic.*, irregularity*,
/// load*, train*, gravity) and the test's own conditions (faults.*, spread.*).
bool isSpecimenKey(const std::string& key);

class Controller {
public:
    virtual ~Controller() = default;
    /// Command u[k] [m] from reference x_r[k] [m] and measurements y[k].
    virtual double update(double x_ref, const Measurement& y) = 0;
    /// Optional named internal signals of the last update (e.g. "u_r",
    /// "d_e"); recorded as extra time-series columns when present. The
    /// names and their number are the same after every update.
    virtual std::vector<std::pair<std::string, double>> signals() const { return {}; }
    /// The names of signals(); the sampled loop reads them once, when it
    /// records the first sample. Default: the names signals() returns.
    virtual std::vector<std::string> signalNames() const { return signalNamesOf(signals()); }
    /// The values of signals() into out[0..n), n = signalNames().size(), in
    /// that order; the sampled loop calls it after every update. Default:
    /// copies signals() (throws std::logic_error if their number changed);
    /// a controller overrides it to record its signals without allocating.
    virtual void signalValues(double* out, size_t n) const { copySignalValues(signals(), out, n); }
    /// Helper of signalValues overrides: writes the first n of values to out.
    static void putSignals(double* out, size_t n, std::initializer_list<double> values) {
        for (double v : values) {
            if (n-- == 0) return;
            *out++ = v;
        }
    }
    /// A warning when a reference reaching maxFrequencyHz [Hz] violates an
    /// assumption of the design (e.g. drc's T < 1/(5 w_r)); "" when fine.
    virtual std::string checkReference(double maxFrequencyHz) const { return ""; }
};

/// A controller of several tables at once (docs/CONTROLLERS.md, "Several
/// tables"): at each sample t_k it receives every table's reference x_r[k]
/// and readings y[k] and returns every table's command u[k], each held on
/// [t_k, t_{k+1}); the timing contract is Controller's. A coupled law
/// implements it directly; the common case, one single-channel Controller
/// per table, is DecentralizedController.
class MultiChannelController {
public:
    virtual ~MultiChannelController() = default;
    /// The number of tables it controls.
    virtual size_t channels() const = 0;
    /// u[j], j < channels(), from x_ref[j] [m] and table j's readings y[j].
    virtual void update(const double* x_ref, const Measurement* y, double* u) = 0;
    /// Its named signals, read once; their values after every update (as Controller's).
    virtual std::vector<std::string> signalNames() const { return {}; }
    virtual void signalValues(double* out, size_t n) const {}
    /// As Controller::checkReference.
    virtual std::string checkReference(double maxFrequencyHz) const { return ""; }
    /// The run's reference source, attached once before sample 0 (the
    /// preview of its known part, Signals.h).
    virtual void attachReference(const ReferenceSource& source) {}
};

/// One single-channel Controller per table, law j seeing only table j's
/// sensors and reference (decentralized, as a laboratory runs its tables).
/// Law j's signals are recorded as NAME_j (j = 1..N); a law that uses the
/// preview gets its own table's (ChannelReference). Built around one law of
/// the one table it is the single-channel controller itself: its signals
/// keep their names and its preview is the source's own.
class DecentralizedController : public MultiChannelController {
public:
    /// One law per table, owned.
    explicit DecentralizedController(std::vector<std::unique_ptr<Controller>> laws);
    /// The one law of the one table (not owned).
    explicit DecentralizedController(Controller& law);

    size_t channels() const override { return m_laws.size(); }
    void update(const double* x_ref, const Measurement* y, double* u) override {
        for (size_t j = 0; j < m_laws.size(); ++j) u[j] = m_laws[j]->update(x_ref[j], y[j]);
    }
    std::vector<std::string> signalNames() const override;
    void signalValues(double* out, size_t n) const override;
    std::string checkReference(double maxFrequencyHz) const override;
    void attachReference(const ReferenceSource& source) override;
    Controller& law(size_t j) { return *m_laws[j]; }

private:
    std::vector<std::unique_ptr<Controller>> m_owned;
    std::vector<Controller*> m_laws;
    bool m_numbered;
    mutable std::vector<size_t> m_signalCounts;  // each law's number of signals, read by signalNames()
    std::vector<std::unique_ptr<ChannelReference>> m_views;
};

using ControllerFactory = std::function<std::unique_ptr<Controller>(const ControllerContext&)>;
/// Builds a coupled controller of `channels` tables (ControllerInfo::multiFactory).
using MultiChannelFactory =
    std::function<std::unique_ptr<MultiChannelController>(const ControllerContext&, size_t channels)>;

struct ControllerInfo {
    std::string name;
    std::string description;  ///< one line
    std::vector<ParamSpec> parameters;
    ControllerFactory factory;  ///< the single-channel law (one instance per table)
    /// The coordinates `vrths tune` may search (empty: nothing to tune).
    std::vector<TunableParam> tunables = {};
    /// true: the controller is built with the specimen's parameters
    /// (ControllerContext::specimen and every key); `vrths controllers`,
    /// metrics.json ("controller_uses_specimen") and the study say so.
    bool usesSpecimen = false;
    /// A coupled law of several tables (built-ins only); when set, a run of
    /// several tables builds one of these instead of one `factory` law per
    /// table. A registration has `factory`, `multiFactory` or both.
    MultiChannelFactory multiFactory = {};
};

/// a followed by the specs of b (a shared list, e.g. model.*, goes into
/// several controllers' declarations; re-declaring a key is harmless).
inline std::vector<ParamSpec> concatSpecs(std::vector<ParamSpec> a, const std::vector<ParamSpec>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

/// Longest controller name and parameter key a registration may use.
constexpr std::size_t kMaxRegisteredName = 64;

/// The checks of a registration (a built-in's or a plug-in's) before it is
/// added: the name is a word (A-Z a-z 0-9 _ -, at most kMaxRegisteredName)
/// and not the standard model's; the description, units and helps are one
/// printable line each (they are written into config.ini's comments); each
/// parameter key is a dotted word, declared once here and with the type of
/// an existing declaration; a choice has distinct word choices; the default
/// is a value its key accepts (checkParameterValue); each tunable names a
/// declared key or key.coordinate, once, with finite bounds lower < upper
/// (lower > 0 for Log) and get and set; there is a factory or a
/// multiFactory. Throws
/// ConfigError "controller 'NAME': why" (one printable line).
void validateControllerInfo(const ControllerInfo& info);

/// Process-wide registry of controllers by name. Built-in controllers are
/// registered on first use.
class ControllerRegistry {
public:
    static ControllerRegistry& instance();
    /// Adds a controller; declares its parameters. Throws ConfigError when
    /// validateControllerInfo refuses it, std::runtime_error if the name is
    /// taken (nothing is declared then).
    void add(ControllerInfo info);
    const ControllerInfo* find(const std::string& name) const;
    /// The controller called name; ConfigError naming the registered ones
    /// and the nearest to name (a slip of the keyboard) otherwise.
    const ControllerInfo& require(const std::string& name) const;
    const std::vector<ControllerInfo>& all() const { return m_infos; }
    /// Builds the named controller; throws ConfigError("controller", name, ..)
    /// for an unknown name.
    std::unique_ptr<Controller> create(const std::string& name, const ControllerContext& ctx) const;
    /// The named controller of `tables` tables: its multiFactory's coupled
    /// law, or one `factory` law per table (DecentralizedController).
    /// ConfigError as create(), and for a single-channel call (create) of a
    /// controller that has only a multiFactory.
    std::unique_ptr<MultiChannelController> createForTables(const std::string& name,
                                                            const ControllerContext& ctx,
                                                            size_t tables) const;

private:
    ControllerRegistry();
    std::vector<ControllerInfo> m_infos;
};

/// The context of the controller registered as `name` (an unknown name gets
/// the table-only context) for a run configured by cfg at sample period Ts [s].
ControllerContext controllerContext(const std::string& name, const Config& cfg, double Ts);

/// Registers the built-in controllers (called by ControllerRegistry's constructor).
void registerBuiltinControllers(ControllerRegistry& registry);

}  // namespace vrths
