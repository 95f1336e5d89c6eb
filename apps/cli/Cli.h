#pragma once
// Command-line and INI handling of the vrths binary (Boost.Program_options).
// Every parameter of the Config registry is an option `--key value` and an
// INI entry `key = value` in section [part before the dot]. Precedence:
// command line > --config FILE > built-in defaults. Bad input throws
// ConfigError with a one-line message naming the key and the value.

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "apps/runs/Run.h"
#include "apps/runs/RunDefaults.h"
#include "apps/runs/Tune.h"
#include "models/Config.h"

namespace vrths {

/// Set (to 1) in the environment of a sweep's --isolate case: its command
/// line carries the study's keys, which parseCommandLine then takes as a
/// --config file's (a key the case leaves unread is no refusal).
constexpr const char* kSweepCaseEnv = "VRTHS_SWEEP_CASE";

struct CommandLine {
    std::string command;                        ///< chirp, config, controllers, help
    Config config;                              ///< effective configuration
    std::string out;                            ///< --out DIR ("" = the command's default)
    std::string configFile;                     ///< --config FILE, if any
    bool help = false;                          ///< --help given
    bool version = false;                       ///< --version given
    bool compareStandard = false;               ///< vbi --compare-standard
    std::string json;                           ///< bench --json FILE
    std::vector<std::string> plugins;           ///< --plugin PATH.so, loaded already
    std::string study;                          ///< sweep --study FILE
    int workers = 0;                            ///< sweep --workers N (0 = the number of cores)
    bool isolate = false;                       ///< sweep --isolate: each case in a child process
    long samples = kRobustnessSamples;          ///< robustness --samples N
    int repeat = kBenchRepeat;                  ///< bench --repeat N
    CaseCommand caseKind = CaseCommand::Chirp;  ///< robustness, tune: --case chirp|vbi|seismic
    std::string objective;                      ///< tune --objective KEY ("" = the case's default)
    std::vector<std::string> params;            ///< tune --params k1,k2 (empty = every tunable)
    std::vector<TuneConstraint> constraints;    ///< tune --constraint NAME<=X (repeatable)
    std::vector<TunePenalty> penalties;         ///< tune --penalty NAME=W (repeatable)
    long budget = 0;  ///< tune, study --tuned: --budget N (0: kTuneBudget, kStudyTunedBudget)
    long robust = 0;  ///< tune --robust N (0 = the nominal plant only; study --tuned: kStudyTunedRobust)
    bool tunables = false;                   ///< controllers --tunables
    bool tuned = false;                      ///< study --tuned: also best against best
    long heldOut = kHeldOutPlants;           ///< study --tuned: --held-out N perturbed plants
    int pareto = 0;                          ///< tune, study --tuned: --pareto N front points (0: no front)
    double margin = 60;                      ///< --margin DEG: the equal-margin row's phase-margin bound
    int starts = kTuneStarts;                ///< tune --starts N
    std::string optimizer = kTuneOptimizer;  ///< tune --optimizer NAME
    std::set<std::string> givenKeys;         ///< parameters set by --config FILE or the command line
    std::set<std::string> commandLineKeys;   ///< parameters set on the command line itself
    /// Keys a --config FILE sets away from their defaults that the run does
    /// not read (unreadKeys), one line each for stderr before the command runs.
    std::vector<std::string> warnings;
    // Drawing options, as given ("" = default); checked by apps/RenderCommands.
    std::string run;           ///< render, plot: --run DIR
    std::string fps;           ///< render: --fps F
    std::string size;          ///< render: --size WxH (frames); plot, study: figure size
    std::string exaggeration;  ///< render: --exaggeration X
    std::string video;         ///< render: --video FILE.mp4
    bool render = false;       ///< chirp, vbi: --render after the run
    // Identification options (apps/cli/Identify.cpp).
    std::string signal = "chirp";  ///< excite: --signal chirp|multisine|prbs
    std::string data;              ///< identify: --data FILE.csv
    std::string columns;           ///< identify: --columns q=NAME,...
    std::string units;             ///< identify: --units q=UNIT,...
    std::string model = "both";    ///< identify: --model eq5|eq13|both
    // The link (apps/cli/LinkCommands.cpp, docs/LINK.md).
    std::string listen;              ///< serve: --listen udp://HOST:PORT (tcp:// for openfresco)
    std::string link;                ///< vbi: --link udp://HOST:PORT, the table to run against
    std::string protocol = "vrths";  ///< serve: --protocol vrths|openfresco
};

/// One command of the vrths binary: its name, a one-line help, the
/// non-parameter options it reads (names without "--"), which parameters it
/// reads (null: none), the function that runs it (returns the exit status)
/// and the command's own defaults (null: the keys' declared ones):
/// parseCommandLine applies them to the configuration, and the command's
/// --help shows them, so the two cannot differ. `details` (optional): what
/// the command runs, the files it writes and examples, printed by its
/// --help under the one-line help and in the man page.
struct CommandSpec {
    std::string name;
    std::string help;
    std::vector<std::string> options;
    std::function<bool(const std::string& key)> reads;
    std::function<ExitStatus(const CommandLine& cl, int argc, char** argv)> run;
    Config (*defaults)(Config cfg, const std::set<std::string>& given) = nullptr;
    std::string details = {};
};

/// The command table (Commands.cpp), in the order `vrths help` lists it.
const std::vector<CommandSpec>& commands();
/// The command of that name, or null.
const CommandSpec* findCommand(const std::string& name);

/// Parses argv (argv[0] is the program). Throws ConfigError on bad input.
CommandLine parseCommandLine(const std::vector<std::string>& args);

/// Reads an INI file into cfg (keys validated). Throws ConfigError.
void applyConfigFile(const std::string& path, Config& cfg);
/// The same, adding every key the file sets to `given`.
void applyConfigFile(const std::string& path, Config& cfg, std::set<std::string>* given);

/// An option of a command as its --help lists it: the name without "--",
/// the value's name ("" for a flag), the help line (a key's with its unit,
/// choices and default), the values it takes when they are a closed list
/// (a choice key's, the controller names), whether it is a parameter key.
struct OptionDoc {
    std::string name, value, help;
    std::vector<std::string> values;
    bool isKey = false;
};
/// The options a command reads (the generic ones, then its keys in
/// declaration order); every option and key of every command for null.
std::vector<OptionDoc> optionDocs(const CommandSpec* command);

/// `vrths --version`: the version and the Simbody build it runs with.
std::string versionText();

/// The paragraph after the command list of `vrths help` (and the man
/// page's description): options and keys, units, exit statuses, the docs.
std::string overviewNotes();

/// The --help text of a command (its options, its parameters grouped by
/// section), or the overview for "" and "help".
std::string helpText(const std::string& command);

}  // namespace vrths
