#include "Cli.h"

#include <algorithm>
#include <boost/program_options.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>

#include "Sweep.h"
#include "apps/engines/SimbodyBuild.h"
#include "apps/runs/AllParameters.h"
#include "apps/runs/Seismic.h"
#include "controllers/Controller.h"
#include "controllers/Plugin.h"
#include "models/Numbers.h"
#include "models/Text.h"

namespace po = boost::program_options;

namespace vrths {

namespace {

/// The integer 1..max given to option `key` (bad input otherwise).
long countOption(const po::variables_map& vm, const char* key, long max) {
    return parseInteger(key, vm[key].as<std::string>(), 1, max);
}

std::string commandList() {
    std::string s;
    for (const auto& c : commands()) s += (s.empty() ? "" : ", ") + c.name;
    return s;
}

/// A parameter's help line; its default as the command sets it (`defaults`
/// applied to the declared ones), else as declared.
std::string optionHelp(const ParamSpec& s, const Config* defaults = nullptr) {
    std::string h = s.help + " [" + s.unit + "]";
    if (!s.choices.empty()) {
        h += " (";
        for (size_t i = 0; i < s.choices.size(); ++i) h += (i ? "|" : "") + s.choices[i];
        h += ")";
    }
    const std::string d = defaults && defaults->has(s.key) ? defaults->getString(s.key) : s.defaultValue;
    return h + ", default " + (d.empty() ? "\"\"" : d);
}

/// A key's section: the part before its dot, "" for the run selection.
std::string sectionOf(const std::string& key) {
    const auto dot = key.find('.');
    return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

/// The sections a command's --help lists first and in full, the most used
/// first (the run selection, "", always); the others it reads are named
/// only (their texts: `vrths config`, docs/PARAMETERS.md). A command not
/// here, or reading at most kHelpAllKeys keys, has every key in full.
const std::vector<std::string>& helpSections(const std::string& command) {
    static const std::map<std::string, std::vector<std::string>> first{
        {"chirp", {"", "chirp", "table"}},
        {"vbi", {"", "run", "bridge", "train", "irregularity", "load", "table"}},
        {"serve", {"", "link", "openfresco", "realtime", "table"}},
        {"sweep", {"", "sweep", "output"}},
        {"robustness", {"", "spread", "chirp", "seismic"}},
        {"tune", {"", "spread", "chirp", "seismic"}},
        {"excite", {"", "excite", "table"}},
        {"study", {"", "spread"}},
        {"design", {"", "model", "outer", "kalman", "drc", "dob", "preview"}},
        {"seismic",
         {"", "seismic", "spring", "benchmark", "pi_lead", "actuator", "control", "sensors", "output"}},
        {"config", {""}},
    };
    static const std::vector<std::string> none;
    const auto it = first.find(command);
    return it == first.end() ? none : it->second;
}
constexpr size_t kHelpAllKeys = 30;

/// Options of the parameter registry, one group per section; only the
/// parameters a command reads when `command` is given, its help's sections
/// first (helpSections), and of its other sections only the keys whose
/// default the command sets (the rest: `brief`, section -> its keys).
std::vector<po::options_description> parameterGroups(
    const CommandSpec* command = nullptr, std::vector<std::pair<std::string, std::string>>* brief = nullptr) {
    std::vector<const ParamSpec*> specs;
    for (const auto& s : parameterSpecs())
        if (!command || (command->reads && command->reads(s.key))) specs.push_back(&s);
    const std::vector<std::string>& first =
        command && specs.size() > kHelpAllKeys ? helpSections(command->name) : std::vector<std::string>{};
    const auto rank = [&first](const ParamSpec* s) {
        return size_t(std::find(first.begin(), first.end(), sectionOf(s->key)) - first.begin());
    };
    std::stable_sort(specs.begin(), specs.end(),
                     [&rank](const ParamSpec* a, const ParamSpec* b) { return rank(a) < rank(b); });
    const std::optional<Config> defaults =
        command && command->defaults ? std::optional<Config>(command->defaults(Config(), {})) : std::nullopt;
    std::map<std::string, size_t> index;
    std::vector<po::options_description> groups;
    for (const ParamSpec* s : specs) {
        const std::string sec = sectionOf(s->key);
        const bool ownDefault =
            defaults && defaults->has(s->key) && defaults->getString(s->key) != s->defaultValue;
        if (brief && !first.empty() && rank(s) == first.size() && !ownDefault) {
            auto named =
                std::find_if(brief->begin(), brief->end(), [&sec](const auto& b) { return b.first == sec; });
            if (named == brief->end()) named = brief->insert(brief->end(), {sec, ""});
            named->second += (named->second.empty() ? "" : ", ") + s->key.substr(sec.size() + 1);
            continue;
        }
        const std::string title = sec.empty() ? "run selection" : "[" + sec + "]";
        if (!index.count(title)) {
            index[title] = groups.size();
            groups.emplace_back(title, 120, 60);
        }
        groups[index[title]].add_options()(s->key.c_str(), po::value<std::string>()->value_name("V"),
                                           optionHelp(*s, defaults ? &*defaults : nullptr).c_str());
    }
    return groups;
}

/// The options that are not parameters: name, value name ("" for a flag),
/// help. Commands name the ones they read (Commands.cpp).
struct GenericOption {
    const char* name;
    const char* value;
    std::string help;  ///< the text of `vrths help` and the man page, naming its commands
    /// The text of a command's own --help where the overview's, its
    /// commands' names cut off, would not say what it means there.
    std::vector<std::pair<std::string, std::string>> own = {};
};

std::string num(long n) { return std::to_string(n); }

const std::vector<GenericOption>& genericOptionList() {
    static const std::vector<GenericOption> list{
        {"help,h", "", "show help"},
        {"version", "", "print vrths's version and the Simbody build it runs with"},
        {"config", "FILE", "read parameters from an INI file (command-line options win)"},
        {"out",
         "DIR",
         "output directory (default: runs/<command>; render: <run>/frames, plot: <run>/plots, study: "
         "runs/study, "
         "sweep: runs/sweep; bench: runs/bench, its latency.png/.svg)",
         {{"render", "the frames' directory (default RUN/frames)"},
          {"plot", "the figures' directory (default RUN/plots)"},
          {"bench", "the directory of the paced run's latency.png/.svg (default runs/bench)"}}},
        {"json", "FILE", "bench, modes: also write the results as JSON"},
        {"repeat", "N",
         "bench: runs of each whole-run case; the fastest is reported beside the median (default " +
             num(kBenchRepeat) + ")"},
        {"study", "FILE", "sweep: the study file ([base], [axes], [sweep])"},
        {"workers",
         "N",
         "sweep: cases run at once, in this process or in each MPI worker rank; tune: runs of the objective "
         "at once; study --tuned: those of each tuning (default: the CPUs it may run on)",
         {{"sweep",
           "cases run at once, in this process or in each MPI worker rank (default: the CPUs it may run on)"},
          {"tune",
           "runs of the objective evaluated at once, threads (the global sample's points, the local searches "
           "from their starts, the held-out plants; default: the CPUs it may run on)"},
          {"study",
           "--tuned: runs of the objective evaluated at once by each tuning, threads (default: the CPUs it "
           "may run on)"}}},
        {"isolate", "", "sweep: run each case in a child process of vrths (for untrusted plug-ins; slower)"},
        {"compare-standard", "", "vbi: also run the standard model (table transfer function 1) and compare"},
        {"plugin", "PATH.so", "load a controller plug-in (repeatable; before the options are read)"},
        {"samples", "N", "robustness: number of perturbed plants (default " + num(kRobustnessSamples) + ")"},
        {"case", "chirp|vbi|seismic",
         "robustness, tune: the chirp test, the vehicle-bridge run compared with the standard model or the "
         "RTHS benchmark's seismic case with its defaults (vrths seismic's; default chirp)"},
        {"objective", "KEY",
         "tune: J1, J2, J3 (chirp), wheelset_nrms, wheelset_peak (vbi) or any numeric metrics.json field "
         "(default J2 / wheelset_nrms)"},
        {"params", "K1,K2,..", "tune: the tunable parameters to search (default: all the controller's)"},
        {"constraint", "NAME<=X",
         "tune: a bound on a figure of each point (repeatable): NAME<=X or NAME>=X on a metrics.json field "
         "(command_noise_rms, command_rate_peak, J2, ...) or a margin of the design (phase_margin_deg, "
         "gain_margin_db, delay_margin_ms, sensitivity_peak_db)"},
        {"pareto",
         "N",
         "tune, study --tuned: trace the front of the objective against the command's noise: N tunings under "
         "noise bounds (one unconstrained, N-1 over a decade below the noisiest), each run on the held-out "
         "plants, and one under the --margin bound (pareto.json, pareto.csv, pareto.png)",
         {{"study",
           "--tuned: trace each controller's front of the objective against the command's noise: N tunings "
           "under noise bounds, each run on the held-out plants, and one under the --margin bound"}}},
        {"margin",
         "DEG",
         "tune --pareto, study --tuned --pareto: the phase-margin bound of the equal-margin row (default "
         "60)",
         {{"tune", "--pareto: the phase-margin bound of the equal-margin row (default 60)"},
          {"study", "--tuned --pareto: the phase-margin bound of the equal-margin row (default 60)"}}},
        {"penalty", "NAME=W",
         "tune: add W times the figure NAME (as --constraint's) to the objective (repeatable)"},
        {"budget",
         "N",
         "tune: runs of the objective in all (default " + num(kTuneBudget) +
             "; study --tuned: " + num(kStudyTunedBudget) + " per tuning)",
         {{"tune", "runs of the objective in all (default " + num(kTuneBudget) + ")"},
          {"study", "--tuned: runs of the objective per tuning (default " + num(kStudyTunedBudget) + ")"}}},
        {"robust",
         "N",
         "tune: minimize the 95th percentile over N perturbed plants (spread.* keys) instead of the nominal "
         "plant's value (study --tuned: default " +
             num(kStudyTunedRobust) + ")",
         {{"tune",
           "minimize the 95th percentile over N perturbed plants (spread.* keys) instead of the nominal "
           "plant's value (default: the nominal plant only)"},
          {"study", "--tuned: the robust tunings' perturbed plants (spread.* keys; default " +
                        num(kStudyTunedRobust) + ")"}}},
        {"tunables", "", "controllers: list each controller's tunable parameters, scales and bounds"},
        {"tuned", "",
         "study: also tune outer, drc and dob (nominal and robust) and compare best against best (slow: "
         "minutes)"},
        {"held-out",
         "N",
         "study --tuned, tune --pareto: perturbed plants, never used by a tuning, to compare on (default " +
             num(kHeldOutPlants) + ")",
         {{"tune", "--pareto: perturbed plants, never used by a tuning, to compare on (default " +
                       num(kHeldOutPlants) + ")"},
          {"study", "--tuned: perturbed plants, never used by a tuning, to compare on (default " +
                        num(kHeldOutPlants) + ")"}}},
        {"starts", "N",
         "tune: local searches from the best points of the global sample (default " + num(kTuneStarts) + ")"},
        {"optimizer", "NAME",
         std::string("tune: the local search: sbplx, bobyqa, neldermead, cobyla (default ") + kTuneOptimizer +
             ")"},
        {"run", "DIR", "render, plot: the run directory to draw"},
        {"fps",
         "F",
         "render: frames per second of simulated time (default 30)",
         {{"chirp", "--render: frames per second of simulated time (default 30)"},
          {"vbi", "--render: frames per second of simulated time (default 30)"}}},
        {"size",
         "WxH",
         "render: frame size in pixels (default 1280x720); plot, study: figure size",
         {{"render", "frame size in pixels (default 1280x720)"},
          {"chirp", "--render: frame size in pixels (default 1280x720)"},
          {"vbi", "--render: frame size in pixels (default 1280x720)"},
          {"plot", "figure size in pixels (default: each figure's own)"},
          {"study", "figure size in pixels (default: each figure's own)"},
          {"track", "figure size in pixels (default: the figure's own)"}}},
        {"exaggeration",
         "X",
         "render: table displacement factor (default auto: the run's largest displacement drawn as 0.25 m)",
         {{"chirp", "--render: table displacement factor (default auto: the largest drawn as 0.25 m)"},
          {"vbi", "--render: table displacement factor (default auto: the largest drawn as 0.25 m)"}}},
        {"video", "FILE.mp4", "render: also assemble a video (needs ffmpeg)"},
        {"render", "", "chirp, vbi: render the animation frames (RUN/frames) right after the run"},
        {"signal", "chirp|multisine|prbs", "excite: the excitation signal (default chirp; excite.* keys)"},
        {"record", "NAME", "seismic, --case seismic: the ground motion, --seismic.record NAME"},
        {"partition", "CASE", "seismic, --case seismic: the partitioning case, --seismic.partition CASE"},
        {"data", "FILE.csv",
         "identify: the recording (a CSV with a header row; vrths's timeseries.csv names)"},
        {"columns", "q=NAME,...",
         "identify: the columns of t, u, x, a, F, p (defaults t, u_cmd, x_table_meas, a_table_meas, "
         "F_actuator_meas; p none)"},
        {"units", "q=UNIT,...",
         "identify: units of the columns (t: s|ms, u,x: m|cm|mm|um, a: m/s^2|mm/s^2|g, F: N|kN, p: "
         "Pa|kPa|MPa|bar, or a factor to SI)"},
        {"model", "eq5|eq13|both", "identify: the models to fit (default both)"},
        {"listen", "URL",
         "serve: where to wait for the peer, udp://HOST:PORT (--protocol openfresco: also tcp://); port 0 "
         "picks a free one, printed first as `listening on URL`"},
        {"link", "URL",
         "vbi: run the numerical substructure against the table served at udp://HOST:PORT (vrths serve)"},
        {"protocol", "vrths|openfresco",
         "serve: the vrths link (a numerical substructure: vrths vbi --link) or an OpenFresco client "
         "(OpenSees GenericClient; openfresco.* keys); default vrths"},
    };
    return list;
}

/// An option's text in `command`'s --help: its own text there, else the
/// overview's with the names of the commands it is for cut off ("tune: the
/// local search" -> "the local search"); the overview's for null. --out
/// names the command's default directory only (RunSupport's outputDir).
std::string optionText(const GenericOption& o, const CommandSpec* command) {
    if (!command) return o.help;
    for (const auto& [name, text] : o.own)
        if (name == command->name) return text;
    if (std::string(o.name) == "out") return "output directory (default runs/" + command->name + ")";
    if (const ParamSpec* key = findParameter(command->name + "." + o.name)) {  // a shorthand of the key
        std::string text = o.help.substr(o.help.find(": ") + 2) + " (";
        for (size_t i = 0; i < key->choices.size(); ++i) text += (i ? "|" : "") + key->choices[i];
        return text + "), default " + key->defaultValue;
    }
    const size_t colon = o.help.find(": ");
    if (colon == std::string::npos) return o.help;
    for (const std::string& piece : split(o.help.substr(0, colon), ','))
        if (!findCommand(split(trim(piece), ' ').front())) return o.help;
    return o.help.substr(colon + 2);
}

/// The generic options; only those a command reads when `command` is given.
po::options_description genericOptions(const CommandSpec* command = nullptr) {
    po::options_description g(command ? "options" : "general", 120, 60);
    for (const auto& o : genericOptionList()) {
        const std::string name = o.name;
        const std::string key = name.substr(0, name.find(','));
        if (command && key != "help" &&
            std::find(command->options.begin(), command->options.end(), key) == command->options.end())
            continue;
        const std::string help = optionText(o, command);
        if (!*o.value)
            g.add_options()(o.name, help.c_str());
        else if (key == "plugin" || key == "constraint" || key == "penalty")  // repeatable
            g.add_options()(o.name, po::value<std::vector<std::string>>()->value_name(o.value)->composing(),
                            help.c_str());
        else
            g.add_options()(o.name, po::value<std::string>()->value_name(o.value), help.c_str());
    }
    return g;
}

/// The names --NAME may take: `first`'s options and keys first (of equally
/// near names the command's own is suggested), then every other.
std::vector<std::string> optionNames(const CommandSpec* first) {
    std::vector<std::string> mine, others;
    for (const auto& o : genericOptionList()) {
        const std::string name = std::string(o.name).substr(0, std::string(o.name).find(','));
        const bool own =
            first && std::find(first->options.begin(), first->options.end(), name) != first->options.end();
        (own ? mine : others).push_back(name);
    }
    for (const auto& s : parameterSpecs())
        (first && first->reads && first->reads(s.key) ? mine : others).push_back(s.key);
    mine.insert(mine.end(), others.begin(), others.end());
    return mine;
}

/// "unknown key 'NAME'" for --NAME (or NAME=VALUE), with the nearest option
/// or key of the command line (an option as --OPTION, a key as KEY).
ConfigError unknownOption(const std::string& name, const CommandSpec* command) {
    const std::string clipped = oneLine(name, kQuoteChars);
    const std::string near = nearestName(name, optionNames(command));
    if (near.empty() || findParameter(near)) return unknownKeyError(name);
    return ConfigError("unknown option '--" + clipped + "'" + didYouMean(name, {near}, "--"));
}

/// Turns a program_options error into a ConfigError naming the key.
[[noreturn]] void rethrow(const po::error& e, const CommandSpec* command) {
    // Quoted input (an invalid line of a file of random bytes) is shortened
    // and made printable: the message stays one line.
    if (const auto* u = dynamic_cast<const po::unknown_option*>(&e)) {
        std::string key = u->get_option_name();
        while (!key.empty() && key[0] == '-') key.erase(0, 1);
        throw unknownOption(key, command);
    }
    throw ConfigError(oneLine(e.what(), kQuoteChars));
}

/// Words that are not options (`vrths chirp controller=drc`) would be
/// dropped unseen: refused, with the option meant.
void refuseArguments(const po::parsed_options& parsed, const CommandSpec* command) {
    for (const auto& o : parsed.options) {
        if (o.position_key < 0 || o.original_tokens.empty()) continue;
        const std::string& word = o.original_tokens.front();
        const auto eq = word.find('=');
        if (eq == std::string::npos || eq == 0)
            throw ConfigError("unexpected argument '" + oneLine(word, kQuoteChars) +
                              "': options only, as --name value");
        const std::string key = word.substr(0, eq);
        if (!findParameter(key)) throw unknownOption(key, command);
        throw ConfigError("unexpected argument '" + oneLine(word, kQuoteChars) + "' \u2014 did you mean '--" +
                          key + " " + oneLine(word.substr(eq + 1), kQuoteChars) + "'?");
    }
}

/// The commands that read an option or a key (`reads`); of a key, not
/// config and sweep, which take every key, unless no other command reads it.
std::string commandsReading(const std::function<bool(const CommandSpec&)>& reads, bool isKey) {
    std::string named, catchAll;
    for (const CommandSpec& c : commands()) {
        if (!reads(c)) continue;
        std::string& list = isKey && (c.name == "config" || c.name == "sweep") ? catchAll : named;
        list += (list.empty() ? "" : ", ") + c.name;
    }
    return named.empty() ? catchAll : named;
}

/// An option or key given on the command line that the command does not
/// read would be accepted silently and change nothing (`vrths chirp
/// --robust 10`): refused, naming the commands it belongs to. A --config
/// FILE may set any key (a run's config.ini sets them all).
void refuseOptionsOfOtherCommands(const CommandSpec& spec, const po::variables_map& vm) {
    for (const auto& [name, value] : vm) {
        if (value.defaulted() || name == "help" || name == "version") continue;
        const bool isKey = findParameter(name) != nullptr;
        const auto reads = [&name, isKey](const CommandSpec& c) {
            return isKey ? c.reads && c.reads(name)
                         : std::find(c.options.begin(), c.options.end(), name) != c.options.end();
        };
        if (reads(spec)) continue;
        const std::string others = commandsReading(reads, isKey);
        throw ConfigError("option '--" + name + "' is not read by vrths " + spec.name +
                          (others.empty() ? std::string() : " (it belongs to: " + others + ")"));
    }
}

/// A key the configuration leaves unread (unreadKeys) changes nothing: given
/// on the command line it is refused, naming the key that makes it unread;
/// set away from its default by a --config FILE (which may carry every key:
/// a run's config.ini does) it is a warning. Not for `config`, which only
/// prints, nor `sweep`, whose cases set keys of their own, nor a sweep's
/// --isolate case (kSweepCaseEnv), whose command line is its study's.
void checkUnreadKeys(CommandLine& cl) {
    if (cl.command == "config" || cl.command == "sweep" || std::getenv(kSweepCaseEnv)) return;
    const Config& cfg = cl.config;
    for (const UnreadKey& u : unreadKeys(cfg)) {
        const std::string value = cfg.getString(u.key);
        const std::string because = u.because + " = " + cfg.getString(u.because);
        if (cl.commandLineKeys.count(u.key))
            throw ConfigError(u.key, value, "changes nothing with " + because + " (" + u.why + ")");
        const ParamSpec* spec = findParameter(u.key);
        if (cl.givenKeys.count(u.key) && spec && value != spec->defaultValue)
            cl.warnings.push_back(u.key + " = " + value + " (from " + oneLine(cl.configFile, kQuoteChars) +
                                  ") changes nothing with " + because + " (" + u.why + ")");
    }
}

/// robustness and tune read the seismic.* keys (and --record, --partition)
/// with --case seismic only: given on the command line otherwise they
/// would change nothing, and are refused.
void refuseSeismicKeysOffTheSeismicCase(const CommandLine& cl) {
    if (cl.caseKind == CaseCommand::Seismic || (cl.command != "robustness" && cl.command != "tune")) return;
    for (const std::string& key : cl.commandLineKeys)
        if (key.rfind("seismic.", 0) == 0)
            throw ConfigError(
                key, cl.config.getString(key),
                std::string("is read with --case seismic only (--case ") + commandName(cl.caseKind) + ")");
}

void applyValues(const po::variables_map& vm, Config& cfg, std::set<std::string>* given = nullptr) {
    for (const auto& s : parameterSpecs())
        if (vm.count(s.key)) {
            cfg.set(s.key, vm[s.key].as<std::string>());
            if (given) given->insert(s.key);
        }
}

}  // namespace

void applyConfigFile(const std::string& path, Config& cfg) { applyConfigFile(path, cfg, nullptr); }

void applyConfigFile(const std::string& path, Config& cfg, std::set<std::string>* given) {
    applyIniFile(path, cfg, given);
}

CommandLine parseCommandLine(const std::vector<std::string>& args) {
    declareAllParameters();
    // Plug-ins register controllers and parameters: load them before parsing.
    for (size_t a = 1; a < args.size(); ++a) {
        if (args[a] == "--plugin") {
            if (a + 1 >= args.size()) throw ConfigError("option '--plugin' needs a PATH.so");
            loadPlugin(args[++a]);
        } else if (args[a].rfind("--plugin=", 0) == 0) {
            loadPlugin(args[a].substr(9));
        }
    }
    CommandLine cl;
    std::vector<std::string> rest;
    size_t i = 1;
    if (i < args.size() && !args[i].empty() && args[i][0] != '-') {
        cl.command = args[i++];
        if (!findCommand(cl.command)) {
            std::vector<std::string> names;
            for (const auto& c : commands()) names.push_back(c.name);
            throw ConfigError("unknown command '" + oneLine(cl.command, kQuoteChars) +
                              "' (commands: " + commandList() + ")" + didYouMean(cl.command, names));
        }
    }
    rest.assign(args.begin() + long(i), args.end());

    po::options_description all;
    all.add(genericOptions());
    for (const auto& g : parameterGroups()) all.add(g);
    po::variables_map vm;
    const CommandSpec* named = findCommand(cl.command);
    try {
        const po::parsed_options parsed =
            po::command_line_parser(rest)
                .options(all)
                .style(po::command_line_style::unix_style & ~po::command_line_style::allow_guessing)
                .run();
        refuseArguments(parsed, named);
        po::store(parsed, vm);
    } catch (const po::error& e) {
        rethrow(e, named);
    }
    cl.version = vm.count("version") != 0;
    cl.help = vm.count("help") != 0 || cl.command == "help";
    if (cl.command.empty()) cl.command = "help";
    if (vm.count("out")) {
        cl.out = vm["out"].as<std::string>();
        if (cl.out.empty()) throw ConfigError("out", "", "must name a directory");
    }
    cl.compareStandard = vm.count("compare-standard") != 0;
    cl.isolate = vm.count("isolate") != 0;
    if (vm.count("json")) cl.json = vm["json"].as<std::string>();
    if (vm.count("study")) cl.study = vm["study"].as<std::string>();
    if (vm.count("workers")) cl.workers = int(countOption(vm, "workers", kMaxWorkers));
    for (auto [key, field] : {std::pair{"run", &cl.run},
                              {"fps", &cl.fps},
                              {"size", &cl.size},
                              {"exaggeration", &cl.exaggeration},
                              {"video", &cl.video}})
        if (vm.count(key)) *field = vm[key].as<std::string>();
    cl.render = vm.count("render") != 0;
    for (auto [key, field] : {std::pair{"signal", &cl.signal},
                              {"data", &cl.data},
                              {"columns", &cl.columns},
                              {"units", &cl.units},
                              {"model", &cl.model}})
        if (vm.count(key)) *field = vm[key].as<std::string>();
    for (auto [key, field] :
         {std::pair{"listen", &cl.listen}, {"link", &cl.link}, {"protocol", &cl.protocol}})
        if (vm.count(key)) *field = vm[key].as<std::string>();
    if (cl.protocol != "vrths" && cl.protocol != "openfresco")
        throw ConfigError("protocol", cl.protocol, "expected vrths or openfresco");
    if (vm.count("plugin")) cl.plugins = vm["plugin"].as<std::vector<std::string>>();
    if (vm.count("samples")) cl.samples = countOption(vm, "samples", kMaxRobustnessSamples);
    if (vm.count("objective")) cl.objective = vm["objective"].as<std::string>();
    if (vm.count("constraint"))
        for (const auto& text : vm["constraint"].as<std::vector<std::string>>())
            cl.constraints.push_back(TuneConstraint::parse(text));
    if (vm.count("penalty"))
        for (const auto& text : vm["penalty"].as<std::vector<std::string>>())
            cl.penalties.push_back(TunePenalty::parse(text));
    if (vm.count("params")) {
        const std::string text = vm["params"].as<std::string>();
        for (const std::string& p : split(text, ','))
            if (!trim(p).empty()) cl.params.push_back(trim(p));
        if (cl.params.empty())
            throw ConfigError("params", text, "expected tunable names separated by commas");
    }
    if (vm.count("budget")) cl.budget = countOption(vm, "budget", kMaxTuneBudget);
    if (vm.count("robust")) cl.robust = countOption(vm, "robust", kMaxTuneRobust);
    cl.tuned = vm.count("tuned") != 0;
    cl.tunables = vm.count("tunables") != 0;
    if (vm.count("held-out")) cl.heldOut = countOption(vm, "held-out", kMaxHeldOutPlants);
    if (vm.count("pareto")) cl.pareto = int(countOption(vm, "pareto", 12));
    if (vm.count("margin")) cl.margin = parseReal("margin", vm["margin"].as<std::string>());
    if (vm.count("starts")) cl.starts = int(countOption(vm, "starts", kMaxTuneStarts));
    if (vm.count("optimizer")) cl.optimizer = vm["optimizer"].as<std::string>();
    if (vm.count("repeat")) cl.repeat = int(countOption(vm, "repeat", kMaxBenchRepeat));
    if (vm.count("case")) cl.caseKind = caseCommandOf(vm["case"].as<std::string>(), "case");
    if (vm.count("config")) {
        cl.configFile = vm["config"].as<std::string>();
        applyConfigFile(cl.configFile, cl.config, &cl.givenKeys);
    }
    applyValues(vm, cl.config, &cl.givenKeys);
    applyValues(vm, cl.config, &cl.commandLineKeys);
    // seismic's shorthands: the keys themselves, set as if given.
    for (const char* name : {"record", "partition"}) {
        if (!vm.count(name)) continue;
        const std::string key = std::string("seismic.") + name, value = vm[name].as<std::string>();
        if (cl.commandLineKeys.count(key))
            throw ConfigError(name, value, "--" + key + " is given too: give one of them");
        cl.config.set(key, value);
        cl.givenKeys.insert(key);
        cl.commandLineKeys.insert(key);
    }
    const CommandSpec* spec = findCommand(cl.command);
    // After the values' own checks: a bad value is named as such first.
    if (!cl.help && !cl.version) refuseOptionsOfOtherCommands(*spec, vm);
    if (spec->defaults) cl.config = spec->defaults(cl.config, cl.givenKeys);
    cl.config = withCaseDefaults(cl.caseKind, cl.config, cl.givenKeys);
    if (!cl.help && !cl.version) refuseSeismicKeysOffTheSeismicCase(cl);
    if (!cl.help && !cl.version) checkUnreadKeys(cl);
    return cl;
}

std::vector<OptionDoc> optionDocs(const CommandSpec* command) {
    std::vector<OptionDoc> docs;
    for (const auto& o : genericOptionList()) {
        const std::string name = std::string(o.name).substr(0, std::string(o.name).find(','));
        if (command && name != "help" &&
            std::find(command->options.begin(), command->options.end(), name) == command->options.end())
            continue;
        docs.push_back({name, o.value, optionText(o, command), {}, false});
    }
    const std::optional<Config> defaults =
        command && command->defaults ? std::optional<Config>(command->defaults(Config(), {})) : std::nullopt;
    for (const auto& s : parameterSpecs()) {
        if (command && !(command->reads && command->reads(s.key))) continue;
        OptionDoc d{s.key, "V", optionHelp(s, defaults ? &*defaults : nullptr), s.choices, true};
        if (s.key == "controller") {  // a text key: the registry's names (and the plug-ins' loaded)
            for (const auto& c : ControllerRegistry::instance().all()) d.values.push_back(c.name);
            for (const auto& m : standardModels()) d.values.push_back(m.name);
        }
        docs.push_back(std::move(d));
    }
    return docs;
}

namespace {
/// The MATLAB/Octave toolbox beside the binary: BIN/../share/vrths/matlab,
/// where `cmake --install` puts it (PREFIX/bin, PREFIX/share) and the build
/// copies it (build/apps/vrths, build/share); "" if it is not there.
std::string toolboxDir() {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::canonical("/proc/self/exe", ec);
    if (ec) return "";
    const std::filesystem::path dir = exe.parent_path().parent_path() / "share" / "vrths" / "matlab";
    return std::filesystem::exists(dir / "vrths_run.m", ec) ? dir.string() : "";
}
}  // namespace

std::string versionText() {
    const SimbodyBuild& b = simbodyBuild();
    const std::string toolbox = toolboxDir();
    return std::string("vrths ") + VRTHS_VERSION + "\n" + b.describe() + "\n" +
           (toolbox.empty() ? std::string() : "MATLAB/Octave toolbox: " + toolbox + "\n") +
           (b.consistent() ? std::string()
                           : std::string("warning: vrths was built ") + (b.codeNdebug ? "with" : "without") +
                                 " NDEBUG: the Simbody engine will refuse to run\n");
}

std::string overviewNotes() {
    return "`vrths COMMAND --help` lists the options of a command. Every parameter has one dotted "
           "name,\n"
           "used on the command line (--table.kp 0.25) and in INI files (--config FILE,\n"
           "section [table], key kp). SI units. Exit status: 0 ok, 2 bad input, 3 run stopped\n"
           "early by an interlock or a numerical failure (the recorded samples are kept),\n"
           "130/143 interrupted by SIGINT/SIGTERM (outputs written), 1 other errors.\n"
           "Equations and parameters: docs/MODEL.md, docs/PARAMETERS.md.\n"
           "`vrths --version` prints the version and the Simbody build it runs with.\n";
}

std::string helpText(const std::string& command) {
    std::ostringstream os;
    const CommandSpec* spec = findCommand(command);
    if (command.empty() || command == "help" || !spec) {
        os << "vrths: virtual real-time hybrid simulation of vehicle-bridge coupling on a\n"
              "hydraulic shaking table (Simbody plant, Eigen reference model).\n\n"
              "usage: vrths COMMAND [options]\n\ncommands:\n";
        for (const auto& c : commands()) {
            os << "  " << c.name << std::string(c.name.size() < 14 ? 14 - c.name.size() : 1, ' ') << c.help
               << "\n";
        }
        os << "\n" << overviewNotes();
        return os.str();
    }
    os << "usage: vrths " << command << " [options]\n"
       << spec->help << "\n\n"
       << (spec->details.empty() ? "" : spec->details + "\n") << genericOptions(spec) << "\n";
    std::vector<std::pair<std::string, std::string>> brief;
    const auto groups = parameterGroups(spec, &brief);
    if (!groups.empty()) os << "parameters (every key also as `key = value` in --config FILE):\n\n";
    for (const auto& g : groups) os << g << "\n";
    if (!brief.empty()) os << "also read (--SECTION.KEY V):\n";
    for (const auto& [section, keys] : brief) {
        // Wrapped at 110 columns under the keys' column.
        std::string line = "  [" + section + "]";
        line.resize(std::max<size_t>(line.size() + 1, 16), ' ');
        const size_t indent = line.size();
        size_t width = line.size();
        for (const std::string& k : split(keys, ',')) {
            const std::string word = trim(k) + ",";
            if (width + word.size() + 1 > 110) {
                line += "\n" + std::string(indent, ' ');
                width = indent;
            } else if (width > indent) {
                line += ' ';
                ++width;
            }
            line += word;
            width += word.size();
        }
        line.pop_back();  // the last comma
        os << line << "\n";
    }
    if (groups.size() + brief.size() > 0)
        os << (brief.empty() ? "" : "\n")
           << "Every key with its text, unit and default: `vrths config` (as INI), docs/PARAMETERS.md.\n";
    return os.str();
}

}  // namespace vrths
