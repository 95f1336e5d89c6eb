#include "Tune.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <nlopt.hpp>
#include <numeric>
#include <optional>
#include <random>
#include <tuple>
#include <utility>

#include "Batch.h"
#include "Robustness.h"
#include "Seismic.h"
#include "controllers/LoopAnalysis.h"
#include "controllers/loop/Interrupt.h"
#include "models/Numbers.h"
#include "models/Text.h"

namespace vrths {

namespace {

// tune.json's values: a JsonObject writes non-finite numbers as null.
using J = nlohmann::ordered_json;

/// The objective names: their metrics.json field and the case that has it.
struct ObjectiveAlias {
    const char* name;
    const char* field;
    CaseCommand runCase;
};
constexpr ObjectiveAlias kAliases[] = {
    {"J1", "J1_delay_ms", CaseCommand::Chirp},
    {"J2", "J2_nrms_percent", CaseCommand::Chirp},
    {"J3", "J3_peak_percent", CaseCommand::Chirp},
    {"wheelset_nrms", "wheelset_nrms_error_percent", CaseCommand::Vbi},
    {"wheelset_peak", "wheelset_peak_error_percent", CaseCommand::Vbi},
};

/// The margins of a design a constraint or a penalty may name.
struct MarginFigure {
    const char* name;
    double LoopMargins::*field;
};
constexpr MarginFigure kMargins[] = {{"phase_margin_deg", &LoopMargins::phaseDeg},
                                     {"gain_margin_db", &LoopMargins::gainDb},
                                     {"delay_margin_ms", &LoopMargins::delayMs},
                                     {"sensitivity_peak_db", &LoopMargins::sensitivityPeakDb}};

/// NAME and X of text = "NAME<op>X", the operator `opLength` characters at
/// `at` (npos: none); a missing name or operator is `expected`, an X that is
/// not a finite number `notNumber` (ConfigError of `key`).
std::pair<std::string, double> nameAndNumber(const std::string& text, size_t at, size_t opLength,
                                             const char* key, const char* expected, const char* notNumber) {
    if (at == std::string::npos || at == 0) throw ConfigError(key, text, expected);
    const std::optional<double> x = readReal(trim(text.substr(at + opLength)));
    if (!x) throw ConfigError(key, text, notNumber);
    return {trim(text.substr(0, at)), *x};
}

const char* scaleName(TuneScale s) { return s == TuneScale::Log ? "log" : "linear"; }

/// The unit-cube map of a box (log10 for Log coordinates).
struct UnitMap {
    const TuneBox& box;

    size_t size() const { return box.scale.size(); }
    std::vector<double> values(std::vector<double> z) const {
        for (size_t i = 0; i < size(); ++i) {
            const double lo = box.lower[i], hi = box.upper[i], t = std::clamp(z[i], 0.0, 1.0);
            z[i] = box.scale[i] == TuneScale::Log
                       ? std::pow(10.0, std::log10(lo) + t * (std::log10(hi) - std::log10(lo)))
                       : lo + t * (hi - lo);
        }
        return z;
    }
    std::vector<double> unit(std::vector<double> x) const {
        for (size_t i = 0; i < size(); ++i) {
            const double lo = box.lower[i], hi = box.upper[i], v = std::clamp(x[i], lo, hi);
            x[i] = box.scale[i] == TuneScale::Log
                       ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
                       : (v - lo) / (hi - lo);
        }
        return x;
    }
};

nlopt::algorithm localAlgorithm(const std::string& name) {
    if (name == "sbplx") return nlopt::LN_SBPLX;
    if (name == "bobyqa") return nlopt::LN_BOBYQA;
    if (name == "neldermead") return nlopt::LN_NELDERMEAD;
    if (name == "cobyla") return nlopt::LN_COBYLA;
    throw ConfigError("optimizer", name, "expected sbplx, bobyqa, neldermead or cobyla");
}

std::string resultName(nlopt::result r) {
    static const std::map<nlopt::result, std::string> names{{nlopt::SUCCESS, "success"},
                                                            {nlopt::STOPVAL_REACHED, "stopval reached"},
                                                            {nlopt::FTOL_REACHED, "ftol reached"},
                                                            {nlopt::XTOL_REACHED, "xtol reached"},
                                                            {nlopt::MAXEVAL_REACHED, "budget used"},
                                                            {nlopt::MAXTIME_REACHED, "time limit"}};
    const auto it = names.find(r);
    return it != names.end() ? it->second : "stopped (" + std::to_string(int(r)) + ")";
}

/// The objective's value in a run's metrics (J1 as |J1|); none when absent.
std::optional<double> objectiveOf(const JsonObject& metrics, const std::string& metric) {
    const auto fields = flattenNumeric(metrics.json());
    const auto it = fields.find(metric);
    if (it == fields.end()) return std::nullopt;
    return metric == "J1_delay_ms" ? std::abs(it->second) : it->second;
}

/// value(run) of case c on the perturbed plants first .. first + n - 1
/// (Robustness.h's draws), sorted, a run not ok +inf; on `workers` threads.
std::vector<double> sortedOnDraws(const Case& c, long first, long n, int workers,
                                  const std::function<double(const RunResult&)>& value) {
    const SpreadParams spreads = SpreadParams::fromConfig(c.config());
    const unsigned long seed = (unsigned long)c.config().getInt("run.seed");
    std::vector<double> v(size_t(n), INFINITY);
    parallelFor(v.size(), workers, [&](size_t i) {
        const PlantParams plant = perturbedPlant(c.plant(), spreads, seed, first + long(i));
        const RunResult r = c.runOn(plant);
        if (r.status == RunStatus::Ok) v[i] = value(r);
        return true;
    });
    std::sort(v.begin(), v.end());
    return v;
}

/// Runs one point of a controller's tuning: the configuration with the
/// coordinates set, the case, the objective (or a bad point's status).
class Evaluator {
public:
    Evaluator(const Config& base, const std::vector<TunableParam>& params, const TuneOptions& o,
              const std::string& objective, const std::string& metric)
        : m_base(base), m_params(params), m_options(o), m_objective(objective), m_metric(metric) {}

    Config configOf(const std::vector<double>& x) const {
        Config c = m_base;
        for (size_t i = 0; i < m_params.size(); ++i) m_params[i].set(c, x[i]);
        return c;
    }

    Case caseOf(const Config& c) const {
        const Case k(m_options.runCase, c, m_options.runCase == CaseCommand::Vbi);
        requireSeismicLoop(k);
        return k;
    }

    /// A run of case c on its plant or on `simulated`.
    RunResult runOf(const Case& c, const PlantParams* simulated = nullptr) const {
        return simulated ? c.runOn(*simulated) : c.run();
    }

    /// The objective of a run, or NaN with why (into e: status, message). A
    /// run that ended well without the field is bad input: ConfigError on
    /// "objective".
    double metricOf(const RunResult& r, TuneEvaluation* e = nullptr) const {
        if (r.status != RunStatus::Ok) {
            if (!e) return NAN;
            e->status = r.status == RunStatus::Interlock || r.status == RunStatus::Interrupted
                            ? r.status
                            : RunStatus::Failed;
            e->message = r.message.empty() ? statusName(r.status) : r.message;
            return NAN;
        }
        const std::optional<double> v = objectiveOf(r.metrics, m_metric);
        if (!v)
            throw ConfigError(
                "objective", m_objective,
                std::string("is not a numeric field of the ") + r.command + " case's metrics.json");
        return *v;
    }

    /// Whether a search has figures besides its objective.
    bool hasFigures() const { return !m_options.constraints.empty() || !m_options.penalties.empty(); }

    /// The constraints' then the penalties' figures of a case whose nominal
    /// run is r; ConfigError (key constraint or penalty) for a name r's
    /// metrics do not hold.
    std::vector<double> figuresOf(const Case& c, const RunResult& r) const {
        const auto fields = flattenNumeric(r.metrics.json());
        std::optional<LoopMargins> margins;
        const auto figure = [&](const std::string& name, const char* key, const std::string& text) {
            for (const MarginFigure& m : kMargins) {
                if (name != m.name) continue;
                if (!margins) margins = designMarginsOf(c);
                return *margins.*m.field;
            }
            // The seismic case's law sits behind its converters: its run
            // leaves out the designed loop's noise figure, the same as this.
            if (name == "command_noise_rms" && !fields.count(name)) return designNoiseOf(c);
            const auto it = fields.find(objectiveMetric(name));
            if (it == fields.end())
                throw ConfigError(key, text,
                                  "'" + name +
                                      "' is neither a margin (phase_margin_deg, gain_margin_db, "
                                      "delay_margin_ms, sensitivity_peak_db)" +
                                      " nor a numeric field of the " + r.command + " case's metrics.json");
            return it->second;
        };
        std::vector<double> out;
        for (const auto& k : m_options.constraints) out.push_back(figure(k.name, "constraint", k.text));
        for (const auto& p : m_options.penalties) out.push_back(figure(p.name, "penalty", p.text));
        return out;
    }

    /// Adds the figures of point e (its case c, nominal run r) and its
    /// penalized objective.
    void addFigures(TuneEvaluation& e, const Case& c, const RunResult& r) const {
        e.figures = figuresOf(c, r);
        double violation = 0, weighted = 0;
        const size_t nc = m_options.constraints.size();
        for (size_t i = 0; i < nc; ++i) {
            const TuneConstraint& k = m_options.constraints[i];
            if (k.met(e.figures[i])) continue;
            e.feasible = false;
            const double over = k.atMost ? e.figures[i] - k.bound : k.bound - e.figures[i];
            violation += std::isfinite(over) ? over / std::max(std::abs(k.bound), 1e-300) : 1e3;
        }
        for (size_t i = 0; i < m_options.penalties.size(); ++i)
            weighted += m_options.penalties[i].weight * e.figures[nc + i];
        e.objective = e.value + weighted + 1e3 * (1 + std::abs(e.value)) * violation;
    }

    TuneEvaluation evaluate(const std::vector<double>& x, const std::string& stage) const {
        TuneEvaluation e;
        e.stage = stage;
        e.values = x;
        e.status = RunStatus::Ok;
        std::optional<Case> c;
        try {
            c.emplace(caseOf(configOf(x)));
        } catch (const std::exception& err) {  // a design that cannot be made is a bad point
            e.status = RunStatus::Failed;
            e.message = err.what();
            return e;
        }
        if (m_options.robust <= 0) {
            const RunResult r = runOf(*c);
            e.objective = e.value = metricOf(r, &e);
            if (hasFigures() && std::isfinite(e.value)) addFigures(e, *c, r);
            return e;
        }
        const std::vector<double> draws =
            sortedOnDraws(*c, 1, m_options.robust, 1, [this](const RunResult& r) { return metricOf(r); });
        if (interruptSignal() != 0) {  // a stop request ended a draw
            e.status = RunStatus::Interrupted;
            e.message = "interrupted by " + signalName(interruptSignal());
            return e;
        }
        const long trips = long(std::count(draws.begin(), draws.end(), INFINITY));
        e.objective = e.value = quantileOfSorted(draws, 0.95);
        if (!std::isfinite(e.objective)) {
            e.objective = e.value = NAN;
            e.status = RunStatus::Interlock;
            e.message = std::to_string(trips) + " of " + std::to_string(m_options.robust) +
                        " perturbed plants stopped: the 95th percentile is unbounded";
        } else if (hasFigures()) {
            const RunResult r = runOf(*c);  // the figures are the nominal plant's
            if (r.status == RunStatus::Ok) {
                addFigures(e, *c, r);
            } else {
                e.feasible = false;
                e.objective = NAN;
                e.status = r.status == RunStatus::Interrupted ? r.status : RunStatus::Interlock;
                e.message = "the nominal plant's run (for the constraints): " + r.message;
            }
        }
        return e;
    }

private:
    const Config& m_base;
    const std::vector<TunableParam>& m_params;
    const TuneOptions& m_options;
    std::string m_objective, m_metric;
};

/// A Latin-hypercube sample of n points in the unit cube of dimension d.
std::vector<std::vector<double>> latinHypercube(size_t n, size_t d, unsigned long seed) {
    std::seed_seq seq{seed, 0x7e5eUL};
    std::mt19937_64 rng(seq);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<std::vector<double>> z(n, std::vector<double>(d));
    std::vector<size_t> order(n);
    for (size_t j = 0; j < d; ++j) {
        std::iota(order.begin(), order.end(), size_t(0));
        std::shuffle(order.begin(), order.end(), rng);
        for (size_t i = 0; i < n; ++i) z[i][j] = (double(order[i]) + u(rng)) / double(n);
    }
    return z;
}

/// a before b: any finite objective before a bad point, a point that meets
/// every constraint before one that does not, then the lower objective.
bool better(const TuneEvaluation& a, const TuneEvaluation& b) {
    if (!std::isfinite(b.objective)) return std::isfinite(a.objective);
    if (!std::isfinite(a.objective)) return false;
    if (a.feasible != b.feasible) return a.feasible;
    return a.objective < b.objective;
}

using EvaluateFn = std::function<TuneEvaluation(const std::vector<double>&, const std::string&)>;

/// One local search from z0 (unit coordinates) with at most n evaluations
/// into list; returns its stop reason.
std::string localSearch(nlopt::algorithm algorithm, const UnitMap& map, std::vector<double> z, long n,
                        const std::string& stage, const EvaluateFn& evaluate,
                        std::vector<TuneEvaluation>& list) {
    nlopt::opt opt(algorithm, unsigned(map.size()));
    opt.set_lower_bounds(std::vector<double>(map.size(), 0.0));
    opt.set_upper_bounds(std::vector<double>(map.size(), 1.0));
    opt.set_maxeval(int(n));
    opt.set_xtol_abs(1e-4);      // 1e-4 of the box: far below what a run can tell apart
    opt.set_initial_step(0.05);  // 5 % of the box around a point the global sample found good
    auto objective = [&](const std::vector<double>& zz) {
        if (interruptSignal() != 0 || long(list.size()) >= n) {
            opt.force_stop();
            return kBadPoint;
        }
        list.push_back(evaluate(map.values(zz), stage));
        const double v = list.back().objective;
        return std::isfinite(v) ? v : kBadPoint;
    };
    opt.set_min_objective([](const std::vector<double>& zz, std::vector<double>&,
                             void* f) { return (*static_cast<decltype(objective)*>(f))(zz); },
                          &objective);
    double f = 0;
    try {
        return resultName(opt.optimize(z, f));
    } catch (const nlopt::forced_stop&) {
        return interruptSignal() != 0 ? "interrupted" : "budget used";
    } catch (const nlopt::roundoff_limited&) {
        return "roundoff limited";
    } catch (const ConfigError&) {
        throw;
    } catch (const std::exception& e) {
        return std::string("failed: ") + e.what();
    }
}

J valuesJson(const std::vector<TunableParam>& params, const std::vector<double>& x) {
    J v = J::object();
    for (size_t i = 0; i < params.size(); ++i) v[params[i].name] = x[i];
    return v;
}

/// The nominal case's controller, when it has a table controller with
/// tunable parameters (ConfigError on "controller" otherwise).
const ControllerInfo& tunableController(const Case& nominal) {
    if (nominal.vbiModel() != VbiModel::Rths)
        throw ConfigError("controller", nominal.controllerName(),
                          "the standard models have no table controller to tune");
    const ControllerInfo* info = ControllerRegistry::instance().find(nominal.controllerName());
    if (!info || info->tunables.empty())
        throw ConfigError(
            "controller", nominal.controllerName(),
            "declares no tunable parameters (vrths controllers --tunables lists what each can tune)");
    return *info;
}

/// The search's counts in their ranges and its optimizer known.
void checkSearchOptions(const TuneOptions& o) {
    parseInteger("budget", std::to_string(o.budget), kMinTuneBudget, kMaxTuneBudget);
    parseInteger("robust", std::to_string(o.robust), 0, kMaxTuneRobust);
    parseInteger("starts", std::to_string(o.starts), 1, kMaxTuneStarts);
    localAlgorithm(o.optimizer);
}

/// An objective alias of the other case is refused.
void checkObjectiveCase(const std::string& objective, CaseCommand runCase) {
    for (const ObjectiveAlias& a : kAliases)
        if (objective == a.name && a.runCase != runCase)
            throw ConfigError("objective", objective,
                              std::string("is a metric of the ") + commandName(a.runCase) + " case");
}

/// The parameters named by --params (each once, each a tunable of the
/// controller), or all of the controller's.
std::vector<TunableParam> tunedParams(const ControllerInfo& info, const TuneOptions& o) {
    std::vector<TunableParam> params;
    std::string names;
    for (const auto& t : info.tunables) names += (names.empty() ? "" : ", ") + t.name;
    for (const std::string& p : o.params) {
        const auto named = [&p](const TunableParam& t) { return t.name == p; };
        const auto it = std::find_if(info.tunables.begin(), info.tunables.end(), named);
        if (it == info.tunables.end())
            throw ConfigError("params", p,
                              "not a tunable parameter of " + info.name + " (tunable: " + names + ")");
        if (std::any_of(params.begin(), params.end(), named)) throw ConfigError("params", p, "named twice");
        params.push_back(*it);
    }
    if (params.empty()) params = info.tunables;
    return params;
}

/// The parameters' box at the control rate and the start x0 (the
/// configuration's values clamped into it).
TuneBox tuneBox(const std::vector<TunableParam>& params, const Config& cfg, double rateHz,
                std::vector<double>& x0) {
    TuneBox box;
    for (const auto& t : params) {
        box.scale.push_back(t.scale);
        box.lower.push_back(t.lower);
        box.upper.push_back(t.upperAt(rateHz));
        if (!(box.upper.back() > box.lower.back()))
            throw ConfigError("control.rate_hz", cfg.getString("control.rate_hz"),
                              "leaves no room for " + t.name + " (its bounds are empty at this rate)");
        x0.push_back(std::clamp(t.get(cfg), box.lower.back(), box.upper.back()));  // ConfigError if undefined
    }
    return box;
}

/// A metrics.json field by name, a constraint's or a penalty's figure: one
/// nominal run shows whether the case has it (ConfigError if not).
void checkFiguresExist(const Case& nominal, const Evaluator& evaluator, const std::string& objective,
                       const std::string& metric) {
    if (objective != metric && !evaluator.hasFigures()) return;
    const RunResult r = evaluator.runOf(nominal);
    if (objective == metric) evaluator.metricOf(r);
    if (r.status == RunStatus::Ok) evaluator.figuresOf(nominal, r);
}

/// result.best (the lowest finite objective), its configuration and its
/// nominal objective (run again when robust, unless interrupted).
void takeBest(TuneResult& result, const Evaluator& evaluator, const TuneOptions& o,
              const std::vector<double>& x0, bool interrupted) {
    const auto& evals = result.evaluations;
    const auto lowest = std::min_element(evals.begin(), evals.end(), better);
    if (lowest != evals.end() && std::isfinite(lowest->objective)) result.best = long(lowest - evals.begin());
    const TuneEvaluation* best = result.best >= 0 ? &evals[size_t(result.best)] : nullptr;
    const std::vector<double>& bestX = best ? best->values : x0;
    result.bestConfig = evaluator.configOf(bestX);
    if (best && o.robust <= 0) {
        result.bestNominal = best->value;
    } else if (best && !interrupted) {
        result.bestNominal = evaluator.metricOf(evaluator.runOf(evaluator.caseOf(result.bestConfig)));
    }
}

/// Whether the best point converged, and what decided it: the constraints
/// it meets within 2 % or violates, the parameters at a bound.
void describeBest(TuneResult& result, const TuneEvaluation& best, const TuneBox& box, const TuneOptions& o) {
    result.converged = searchConverged(best, result.stopReasons);
    for (size_t i = 0; i < o.constraints.size(); ++i) {
        const TuneConstraint& k = o.constraints[i];
        const double g = best.figures[i];
        if (!(std::abs(g - k.bound) <= 0.02 * std::abs(k.bound)) && k.met(g)) continue;
        result.active.push_back(k.text + (k.met(g) ? "" : " (violated)"));
    }
    const UnitMap map{box};
    const std::vector<double> z = map.unit(best.values);
    for (size_t i = 0; i < result.params.size(); ++i) {
        if (z[i] <= 1e-3)
            result.active.push_back(result.params[i].name + " at lower bound " + formatTable(box.lower[i]));
        if (z[i] >= 1 - 1e-3)
            result.active.push_back(result.params[i].name + " at upper bound " + formatTable(box.upper[i]));
    }
}

/// best.ini: the keys set for the search, the engine and the controller,
/// and every key whose value is not the default; run again it reproduces
/// the best.
std::string bestIniOf(const TuneResult& result, const std::set<std::string>& given, const TuneOptions& o) {
    const auto& evals = result.evaluations;
    const TuneEvaluation* best = result.best >= 0 ? &evals[size_t(result.best)] : nullptr;
    std::set<std::string> keys = given;
    keys.insert("controller");
    keys.insert("engine");
    const Config defaults;
    for (const auto& [k, v] : result.bestConfig.values())
        if (!defaults.has(k) || defaults.getString(k) != v) keys.insert(k);
    const std::string rerun = o.runCase == CaseCommand::Seismic ? "vrths seismic --config best.ini"
                              : o.runCase == CaseCommand::Vbi
                                  ? "vrths vbi --compare-standard --config best.ini"
                                  : "vrths chirp --config best.ini";
    const std::string robustText =
        o.robust > 0 ? " (95th percentile over " + std::to_string(o.robust) + " perturbed plants)" : "";
    char head[640];
    std::snprintf(head, sizeof head,
                  "# vrths tune: %s, %s case, objective %s%s = %.6g (evaluation %ld of %zu)\n"
                  "# `%s` reproduces %s = %.17g on the nominal plant\n",
                  result.controller.c_str(), commandName(o.runCase), result.objective.c_str(),
                  robustText.c_str(), best ? best->objective : NAN, result.best, evals.size(), rerun.c_str(),
                  result.metric.c_str(), result.bestNominal);
    return std::string(head) + (best ? "" : "# (no point ran to the end: these are the start values)\n") +
           result.bestConfig.toIni([&keys](const std::string& k) { return keys.count(k) != 0; });
}

/// tune.json's constraints and penalties with the best point's figures
/// (into j["best"] and j).
void figuresJson(J& j, const TuneEvaluation* best, const TuneOptions& o) {
    J ks = J::array();
    for (size_t i = 0; i < o.constraints.size(); ++i) {
        const double g = best ? best->figures[i] : NAN;
        ks.push_back(
            {{"constraint", o.constraints[i].text}, {"value", g}, {"satisfied", o.constraints[i].met(g)}});
    }
    J pe = J::array();
    for (size_t i = 0; i < o.penalties.size(); ++i)
        pe.push_back({{"penalty", o.penalties[i].text},
                      {"value", best ? best->figures[o.constraints.size() + i] : NAN}});
    j["best"]["value"] = best ? best->value : NAN;
    j["best"]["feasible"] = best ? best->feasible : false;
    j["constraints"] = ks;
    j["penalties"] = pe;
}

/// tune.json's list of every evaluation.
J evaluationsJson(const TuneResult& result, bool figures) {
    J rows = J::array();
    for (size_t i = 0; i < result.evaluations.size(); ++i) {
        const TuneEvaluation& e = result.evaluations[i];
        J row = {{"index", long(i)},
                 {"stage", e.stage},
                 {"values", valuesJson(result.params, e.values)},
                 {"objective", e.objective},
                 {"status", statusName(e.status)}};
        if (!e.message.empty()) row["message"] = e.message;
        if (figures) {
            row["value"] = e.value;
            row["figures"] = e.figures;
            row["feasible"] = e.feasible;
        }
        rows.push_back(row);
    }
    return rows;
}

/// tune.json (docs/OUTPUTS.md).
JsonObject tuneJson(const TuneResult& result, const ControllerInfo& info, const TuneOptions& o,
                    long globalPoints, const std::vector<double>& x0, const Config& cfg, bool figures) {
    const auto& evals = result.evaluations;
    const TuneEvaluation* best = result.best >= 0 ? &evals[size_t(result.best)] : nullptr;
    const std::vector<double>& bestX = best ? best->values : x0;
    const std::vector<TunableParam>& params = result.params;
    J j = J::object();
    j["command"] = "tune";
    j["status"] = statusName(result.status);
    j["controller"] = result.controller;
    j["controller_uses_specimen"] = info.usesSpecimen;
    j["case"] = commandName(o.runCase);
    j["engine"] = result.engine;
    j["objective"] = result.objective;
    j["metric"] = result.metric;
    j["robust"] = o.robust;
    if (o.robust > 0) j["robust_statistic"] = "p95";
    j["budget"] = o.budget;
    j["evaluations_run"] = long(evals.size());
    j["optimizer"] = {{"global", "latin-hypercube"},
                      {"global_points", globalPoints},
                      {"local", o.optimizer},
                      {"starts", long(result.stopReasons.size())},
                      {"stop_reasons", result.stopReasons}};
    j["wall_time_s"] = result.wallSeconds;
    J ps = J::array();
    for (size_t i = 0; i < params.size(); ++i)
        ps.push_back({{"name", params[i].name},
                      {"unit", params[i].unit},
                      {"scale", scaleName(params[i].scale)},
                      {"lower", result.lower[i]},
                      {"upper", result.upper[i]},
                      {"start", x0[i]}});
    j["parameters"] = ps;
    j["start"] = {{"objective", evals.empty() ? NAN : evals[0].objective},
                  {"values", valuesJson(params, x0)}};
    J changed = J::object();
    for (const auto& [k, v] : result.bestConfig.values())
        if (cfg.getString(k) != v) changed[k] = v;
    j["best"] = {{"evaluation", result.best},
                 {"objective", best ? best->objective : NAN},
                 {"nominal_objective", result.bestNominal},
                 {"values", valuesJson(params, bestX)},
                 {"config", changed}};
    if (figures) figuresJson(j, best, o);
    j["active"] = result.active;
    j["converged"] = result.converged;
    j["evaluations"] = evaluationsJson(result, figures);
    return JsonObject(j);
}

}  // namespace

std::string objectiveName(const TuneOptions& o, CaseCommand runCase) {
    if (!o.objective.empty()) return o.objective;
    return runCase == CaseCommand::Vbi ? "wheelset_nrms" : "J2";
}

std::string objectiveMetric(const std::string& objective) {
    for (const ObjectiveAlias& a : kAliases)
        if (objective == a.name) return a.field;
    return objective;
}

namespace {

/// The seismic case's J1 .. J9: the benchmark's criteria of its metrics.json.
bool isCriterion(const std::string& objective, CaseCommand runCase) {
    return runCase == CaseCommand::Seismic && objective.size() == 2 && objective[0] == 'J' &&
           objective[1] >= '1' && objective[1] <= '9';
}

}  // namespace

std::string objectiveMetric(const std::string& objective, CaseCommand runCase) {
    return isCriterion(objective, runCase) ? "benchmark." + objective : objectiveMetric(objective);
}

TuneConstraint TuneConstraint::parse(const std::string& text) {
    TuneConstraint c;
    c.text = text;
    size_t at = text.find("<=");
    if (at == std::string::npos) {
        at = text.find(">=");
        c.atMost = false;
    }
    std::tie(c.name, c.bound) =
        nameAndNumber(text, at, 2, "constraint", "expected NAME<=X or NAME>=X (e.g. phase_margin_deg>=45)",
                      "the bound is not a finite number");
    return c;
}

TunePenalty TunePenalty::parse(const std::string& text) {
    TunePenalty p;
    p.text = text;
    std::tie(p.name, p.weight) =
        nameAndNumber(text, text.find('='), 1, "penalty", "expected NAME=WEIGHT (e.g. command_noise_rms=1e5)",
                      "the weight is not a finite number");
    return p;
}

bool searchConverged(const TuneEvaluation& best, const std::vector<std::string>& stopReasons) {
    const std::string prefix = "local-";
    if (best.stage.compare(0, prefix.size(), prefix) != 0) return false;
    const size_t s = size_t(std::strtoul(best.stage.c_str() + prefix.size(), nullptr, 10));
    if (s < 1 || s > stopReasons.size()) return false;
    const std::string& why = stopReasons[s - 1];
    return why == "success" || why == "ftol reached" || why == "xtol reached" || why == "stopval reached";
}

TuneSearch searchBox(const TuneBox& box, const std::vector<double>& start, const TuneOptions& o,
                     unsigned long seed, const EvaluateFn& evaluatePoint, const TuneProgress& progress) {
    const nlopt::algorithm algorithm = localAlgorithm(o.optimizer);
    const UnitMap map{box};
    TuneSearch search;
    std::mutex mutex;  // progress: the evaluations done and the best so far
    long done = 0;
    double best = INFINITY;
    const EvaluateFn evaluate = [&](const std::vector<double>& x, const std::string& stage) {
        TuneEvaluation e = evaluatePoint(x, stage);
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
        if (std::isfinite(e.objective) && e.objective < best) best = e.objective;
        if (progress) progress(done, o.budget, best);
        return e;
    };

    // 1. The start point and the global sample, in parallel.
    search.globalPoints = std::max(1L, o.budget / 3) - 1;
    std::vector<double> x0 = start;
    for (size_t i = 0; i < x0.size(); ++i) x0[i] = std::clamp(x0[i], box.lower[i], box.upper[i]);
    std::vector<std::vector<double>> points{x0};
    for (const auto& z : latinHypercube(size_t(search.globalPoints), map.size(), seed))
        points.push_back(map.values(z));
    std::vector<std::optional<TuneEvaluation>> first(points.size());  // none: not run (a stop request)
    parallelFor(points.size(), o.workers, [&](size_t i) {
        first[i] = evaluate(points[i], i == 0 ? "start" : "global");
        return true;
    });
    for (auto& e : first)
        if (e) search.evaluations.push_back(std::move(*e));

    // 2. Local searches from the best points so far (bad points only when
    // nothing better exists), the rest of the budget split between them.
    std::vector<size_t> order(search.evaluations.size());
    std::iota(order.begin(), order.end(), size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return better(search.evaluations[a], search.evaluations[b]);
    });
    std::vector<std::vector<double>> from;
    for (size_t i : order) {
        if (int(from.size()) == o.starts) break;
        if (!std::isfinite(search.evaluations[i].objective) && !from.empty()) break;
        from.push_back(map.unit(search.evaluations[i].values));
    }
    const long rest = o.budget - long(points.size());
    std::vector<std::vector<TuneEvaluation>> local(from.size());
    search.stopReasons.assign(from.size(), "not run");
    if (interruptSignal() == 0 && rest > 0)
        parallelFor(from.size(), o.workers, [&](size_t s) {
            const long n = rest / long(from.size()) + (long(s) < rest % long(from.size()) ? 1 : 0);
            if (n > 0)
                search.stopReasons[s] = localSearch(algorithm, map, from[s], n,
                                                    "local-" + std::to_string(s + 1), evaluate, local[s]);
            return true;
        });
    for (auto& list : local)
        for (auto& e : list) search.evaluations.push_back(std::move(e));
    return search;
}

TuneResult runTune(const Config& cfg, const std::set<std::string>& given, const TuneOptions& o,
                   const RunOutput& out, const TuneProgress& progress) {
    // 1. Validate everything before running or writing anything.
    const Case nominal(o.runCase, cfg, o.runCase == CaseCommand::Vbi);
    requireSeismicLoop(nominal);
    const ControllerInfo& info = tunableController(nominal);
    checkSearchOptions(o);
    if (o.robust > 0) SpreadParams::fromConfig(nominal.config());  // the draws' spreads (refused ones throw)
    const std::string objective = objectiveName(o, o.runCase);
    const std::string metric = objectiveMetric(objective, o.runCase);
    // The seismic case's aliases are its criteria; the chirp's tracking errors are beneath them.
    if (!isCriterion(objective, o.runCase))
        checkObjectiveCase(objective, o.runCase == CaseCommand::Seismic ? CaseCommand::Chirp : o.runCase);
    const std::vector<TunableParam> params = tunedParams(info, o);
    std::vector<double> x0;
    const TuneBox box = tuneBox(params, cfg, nominal.engine().rateHz, x0);
    const Evaluator evaluator(cfg, params, o, objective, metric);
    checkFiguresExist(nominal, evaluator, objective, metric);
    if (!out.dir.empty()) prepareOutputDir(out.dir);

    // 2. The search.
    const auto t0 = std::chrono::steady_clock::now();
    TuneSearch search = searchBox(
        box, x0, o, (unsigned long)cfg.getInt("run.seed"),
        [&evaluator](const std::vector<double>& x, const std::string& stage) {
            return evaluator.evaluate(x, stage);
        },
        progress);

    // 3. The best point, its nominal objective, the outputs.
    TuneResult result;
    result.controller = nominal.controllerName();
    result.engine = nominal.engine().engine;
    result.objective = objective;
    result.metric = metric;
    result.runCase = o.runCase;
    result.robust = o.robust;
    result.budget = o.budget;
    result.params = params;
    result.lower = box.lower;
    result.upper = box.upper;
    result.optimizer = o.optimizer;
    result.stopReasons = search.stopReasons;
    result.evaluations = std::move(search.evaluations);
    const auto& evals = result.evaluations;
    const bool interrupted =
        interruptSignal() != 0 || std::any_of(evals.begin(), evals.end(), [](const TuneEvaluation& e) {
            return e.status == RunStatus::Interrupted;
        });
    if (interrupted) result.status = RunStatus::Interrupted;
    takeBest(result, evaluator, o, x0, interrupted);
    result.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.constraints = o.constraints;
    result.penalties = o.penalties;
    if (result.best >= 0) describeBest(result, evals[size_t(result.best)], box, o);
    result.bestIni = bestIniOf(result, given, o);
    result.json = tuneJson(result, info, o, search.globalPoints, x0, cfg, evaluator.hasFigures());
    if (!out.dir.empty()) {
        writeFileAtomically(out.dir + "/best.ini", out.configHeader + result.bestIni);
        result.json.write(out.dir + "/tune.json");
    }
    return result;
}

TunedRow tunedRowOf(const TuneResult& t, const std::string& settings) {
    TunedRow row;
    row.settings = settings;
    row.config = t.bestConfig;
    for (size_t i = 0; i < t.params.size(); ++i)
        row.tuned.emplace_back(t.params[i].name, t.evaluations[size_t(t.best)].values[i]);
    row.active = t.active;
    return row;
}

void measureTunedRow(TunedRow& row, CaseCommand runCase, const std::string& metric, long heldOut, long first,
                     int workers) {
    const Case c(runCase, row.config, runCase == CaseCommand::Vbi);
    const auto value = [&metric](const RunResult& r) {
        const std::optional<double> v =
            r.status == RunStatus::Ok ? objectiveOf(r.metrics, metric) : std::nullopt;
        return v ? *v : double(INFINITY);
    };
    const auto finiteOrNan = [](double x) { return std::isfinite(x) ? x : NAN; };
    row.nominal = finiteOrNan(value(c.run()));
    const std::vector<double> v = sortedOnDraws(c, first, heldOut, workers, value);
    row.heldOutTrips = long(std::count(v.begin(), v.end(), INFINITY));
    row.heldOutMedian = finiteOrNan(quantileOfSorted(v, 0.5));
    row.heldOutP95 = finiteOrNan(quantileOfSorted(v, 0.95));
}

TunedComparison compareTuned(const Config& cfg, CaseCommand runCase,
                             const std::vector<std::string>& controllers, const TuneOptions& o, long heldOut,
                             const std::string& dir, const std::function<void(const std::string&)>& progress,
                             const TuneProgress& evaluations) {
    parseInteger("held-out", std::to_string(heldOut), 1, kMaxHeldOutPlants);
    SpreadParams::fromConfig(cfg);  // the robust tunings' and held-out draws' spreads (refused ones throw)
    const auto t0 = std::chrono::steady_clock::now();
    TunedComparison cmp;
    cmp.runCase = runCase;
    cmp.budget = o.budget;
    cmp.robust = o.robust;
    cmp.heldOut = heldOut;
    cmp.objective = objectiveName(o, runCase);
    cmp.metric = objectiveMetric(cmp.objective, runCase);
    cmp.engine = cfg.getString("engine");
    // Each tuning's evaluations counted on from the tunings before it.
    const long total = long(controllers.size()) * 2 * o.budget;
    long before = 0;
    const TuneProgress counted = [&](long done, long, double best) {
        if (evaluations) evaluations(before + done, total, best);
    };
    for (const std::string& name : controllers) {
        Config base = cfg;
        base.set("controller", name);
        std::vector<TunedRow> rows(1);  // the paper's settings, then each tuning's best
        rows[0].settings = "paper";
        rows[0].config = base;
        for (const bool robust : {false, true}) {
            if (interruptSignal() != 0) break;
            TuneOptions to = o;
            to.runCase = runCase;
            to.robust = robust ? std::max(1L, o.robust) : 0;
            const std::string label = robust ? "tuned-robust" : "tuned";
            RunOutput out;
            if (!dir.empty()) out.dir = dir + "/" + commandName(runCase) + "_" + name + "_" + label;
            TuneResult t = runTune(base, {}, to, out, counted);
            before += o.budget;
            if (progress) {
                char text[256];
                std::snprintf(text, sizeof text, "%s %s %s: %zu evaluations, %.1f s", commandName(runCase),
                              name.c_str(), label.c_str(), t.evaluations.size(), t.wallSeconds);
                progress(text);
            }
            if (t.best >= 0 && t.status == RunStatus::Ok) rows.push_back(tunedRowOf(t, label));
            cmp.tunings.push_back(std::move(t));
        }
        for (TunedRow& row : rows) {
            if (interruptSignal() != 0) break;
            row.controller = name;
            measureTunedRow(row, runCase, cmp.metric, heldOut, cmp.heldOutFirst, o.workers);
            cmp.rows.push_back(std::move(row));
        }
    }
    cmp.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return cmp;
}

}  // namespace vrths