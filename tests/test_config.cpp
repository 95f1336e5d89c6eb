// Configuration: one dotted name per parameter in INI files and on the
// command line; defaults are the paper's; bad input is a ConfigError naming
// the key and the value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "TestSupport.h"
#include "apps/cli/Cli.h"
#include "apps/runs/AllParameters.h"
#include "bridge/BridgeParams.h"
#include "bridge/TrackIrregularity.h"
#include "models/Parameters.h"
#include "models/Text.h"

using namespace vrths;

namespace {
CommandLine parse(std::vector<std::string> args) {
    args.insert(args.begin(), "vrths");
    return parseCommandLine(args);
}
std::string errorOf(std::vector<std::string> args) {
    try {
        parse(std::move(args));
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(Config, DefaultsAreThePapersValues) {
    const PlantParams p = PlantParams::fromConfig(Config());
    EXPECT_DOUBLE_EQ(p.table.valveGain, 0.0024);
    EXPECT_DOUBLE_EQ(p.table.kp, 0.25);
    EXPECT_DOUBLE_EQ(p.table.supplyPressure, 270e5);  // 270 bar
    EXPECT_DOUBLE_EQ(p.table.oilDensity, 860);
    EXPECT_DOUBLE_EQ(p.table.pistonArea, 3225e-6);  // 3225 mm^2
    EXPECT_DOUBLE_EQ(p.table.leakage, 2.87e-10);
    EXPECT_DOUBLE_EQ(p.table.volume, 1.116e-3);  // 1.116 L
    EXPECT_DOUBLE_EQ(p.table.bulkModulus, 7.8e8);
    // m_t = 4 beta_e A_p^2 / (V_t * 5.0257e4), Eq. 5 (docs/MODEL.md section 1)
    EXPECT_NEAR(p.table.platenMass, 4 * 7.8e8 * 3.225e-3 * 3.225e-3 / (1.116e-3 * 5.0257e4), 0.01);
    EXPECT_DOUBLE_EQ(p.vehicle.wheelMass, 633.5);
    EXPECT_EQ(p.vehicle.masses, (std::vector<double>{514, 4223.25}));
    EXPECT_EQ(p.vehicle.stiffnesses, (std::vector<double>{886000, 112500}));
    EXPECT_EQ(p.vehicle.dampings, (std::vector<double>{10000, 5000}));
    EXPECT_EQ(p.specimen, SpecimenKind::Quarter);
    const ChirpParams c = ChirpParams::fromConfig(Config());
    EXPECT_DOUBLE_EQ(c.f0, 0.1);
    EXPECT_DOUBLE_EQ(c.f1, 5.0);
    EXPECT_DOUBLE_EQ(c.duration, 20.0);
    EXPECT_DOUBLE_EQ(EngineParams::fromConfig(Config()).rateHz, 1000.0);
}

TEST(Config, EveryRequiredKeyExists) {
    for (const char* key : {"table.valve_gain",
                            "table.kp",
                            "table.supply_pressure",
                            "table.oil_density",
                            "table.piston_area",
                            "table.leakage",
                            "table.volume",
                            "table.bulk_modulus",
                            "table.platen_mass",
                            "vehicle.wheel_mass",
                            "vehicle.masses",
                            "vehicle.stiffnesses",
                            "vehicle.dampings",
                            "specimen",
                            "control.rate_hz",
                            "sensors.noise",
                            "run.seed",
                            "chirp.f0",
                            "chirp.f1",
                            "chirp.duration",
                            "chirp.amplitude",
                            "controller",
                            "engine"})
        EXPECT_NE(findParameter(key), nullptr) << key;
}

TEST(Config, CommandLineAndIniUseTheSameNames) {
    const std::string path = test::tempPath("cfg.ini");
    {
        std::ofstream f(path);
        f << "controller = none\nspecimen = off\n[table]\nsupply_pressure = 2.1e7\nkp = 0.3\n"
             "[vehicle]\nmasses = 1000\nstiffnesses = 1e5\ndampings = 1e3\n";
    }
    CommandLine cl = parse({"chirp", "--config", path, "--table.kp", "0.4"});
    EXPECT_EQ(cl.command, "chirp");
    EXPECT_EQ(cl.config.getReal("table.supply_pressure"), 2.1e7);
    EXPECT_EQ(cl.config.getReal("table.kp"), 0.4);  // command line wins
    EXPECT_FALSE(cl.config.getFlag("specimen"));
    EXPECT_EQ(cl.config.getRealList("vehicle.masses"), std::vector<double>{1000});
    std::remove(path.c_str());
}

TEST(Config, PrintedIniReadsBackToTheSameConfiguration) {
    CommandLine a =
        parse({"config", "--table.kp", "0.3", "--vehicle.masses", "1,2,3", "--vehicle.stiffnesses", "4,5,6",
               "--vehicle.dampings", "7,8,9", "--sensors.noise", "off"});
    const std::string path = test::tempPath("roundtrip.ini");
    { std::ofstream(path) << a.config.toIni(); }
    CommandLine b = parse({"config", "--config", path});
    EXPECT_EQ(a.config.values(), b.config.values());
    std::remove(path.c_str());
}

TEST(Config, NoiseStreamsReadsIndependentByDefaultAndShared) {
    EXPECT_EQ(SensorParams::fromConfig(parse({"chirp"}).config).streams, NoiseStreams::Independent);
    EXPECT_EQ(SensorParams::fromConfig(parse({"chirp", "--sensors.noise_streams", "shared"}).config).streams,
              NoiseStreams::Shared);
    EXPECT_EQ(
        SensorParams::fromConfig(parse({"seismic", "--sensors.noise_streams", "independent"}).config).streams,
        NoiseStreams::Independent);
}

TEST(Config, BadInputNamesKeyAndValue) {
    struct Case {
        std::vector<std::string> args;
        std::string mustContain;
    };
    const std::vector<Case> cases{
        {{"chirp", "--table.nonsense", "1"}, "table.nonsense"},
        {{"frobnicate"}, "frobnicate"},
        {{"chirp", "--table.kp", "abc"}, "'abc' for table.kp"},
        {{"chirp", "--table.kp", "1.5x"}, "'1.5x' for table.kp"},
        {{"chirp", "--run.seed", "1.5"}, "'1.5' for run.seed"},
        {{"chirp", "--sensors.noise", "maybe"}, "'maybe' for sensors.noise"},
        {{"chirp", "--sensors.noise_streams", "one"}, "'one' for sensors.noise_streams"},
        {{"chirp", "--engine", "matlab"}, "'matlab' for engine"},
        {{"chirp", "--table.platen_mass", "0"}, "'0' for table.platen_mass"},
        {{"chirp", "--table.piston_area", "-1"}, "'-1' for table.piston_area"},
        {{"chirp", "--table.volume", "0"}, "'0' for table.volume"},
        {{"chirp", "--table.bulk_modulus", "-7.8e8"}, "'-7.8e8' for table.bulk_modulus"},
        {{"chirp", "--table.supply_pressure", "0"}, "'0' for table.supply_pressure"},
        {{"chirp", "--control.rate_hz", "0"}, "'0' for control.rate_hz"},
        {{"chirp", "--chirp.duration", "-2"}, "'-2' for chirp.duration"},
        {{"chirp", "--vehicle.masses", "514,-1"}, "'514,-1' for vehicle.masses"},
        {{"chirp", "--vehicle.masses", "514,,3"}, "'514,,3' for vehicle.masses"},
        {{"chirp", "--vehicle.wheel_mass", "-1"}, "'-1' for vehicle.wheel_mass"},
    };
    for (const auto& c : cases) {
        const std::string err = errorOf(c.args);
        EXPECT_NE(err.find(c.mustContain), std::string::npos) << "args[1]=" << c.args.back() << " -> " << err;
        EXPECT_EQ(err.find('\n'), std::string::npos) << err;  // one line
    }
}

TEST(Config, AnOptionOrKeyOfAnotherCommandIsRefusedNamingTheCommandsItBelongsTo) {
    // The issue's `vrths chirp --robust 10 --budget 10 --units x=mm` ran and
    // exited 0, changing nothing: each is refused, naming its commands.
    for (const auto& [args, names] : std::vector<std::pair<std::vector<std::string>, std::string>>{
             {{"chirp", "--robust", "10"},
              "'--robust' is not read by vrths chirp (it belongs to: tune, study)"},
             {{"chirp", "--units", "x=mm"}, "'--units' is not read by vrths chirp (it belongs to: identify)"},
             {{"vbi", "--samples", "4"}, "(it belongs to: robustness)"},
             {{"chirp", "--sweep.save", "all"},
              "'--sweep.save' is not read by vrths chirp (it belongs to: sweep"},
             {{"chirp", "--bridge.spans", "20"},
              "'--bridge.spans' is not read by vrths chirp (it belongs to: vbi"},
             {{"identify", "--engine", "reference"}, "not read by vrths identify (it belongs to: chirp, vbi"},
             {{"excite", "--chirp.duration", "2"}, "'--chirp.duration' is not read by vrths excite"}}) {
        const std::string err = errorOf(args);
        EXPECT_NE(err.find(names), std::string::npos) << args[1] << " -> " << err;
    }
    // Each on its own command is read; a --config FILE may set any key (a
    // vbi run's config.ini read by a chirp).
    EXPECT_EQ(parse({"tune", "--robust", "10", "--budget", "10"}).robust, 10);
    EXPECT_EQ(parse({"identify", "--units", "x=mm"}).units, "x=mm");
    EXPECT_EQ(parse({"vbi", "--bridge.spans", "20"}).config.getString("bridge.spans"), "20");
    const std::string path = test::tempPath("other_command_keys.ini");
    { std::ofstream(path) << "[bridge]\nspans = 20\n"; }
    EXPECT_EQ(parse({"chirp", "--config", path}).config.getString("bridge.spans"), "20");
    std::remove(path.c_str());
    // Through the binary: exit 2, one line, nothing written.
    const std::string dir = test::tempPath("other_command_option");
    std::string err;
    EXPECT_EQ(test::runVrths("chirp --robust 10 --budget 10 --units x=mm --out " + dir, &err), 2);
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(Config, ACommandsHelpShowsTheDefaultsItRunsWith) {
    // tune and robustness run on the reference engine unless engine is
    // given; excite open loop on the bare table. --help said simbody.
    const auto helpDefault = [](const std::string& command, const std::string& key) {
        const std::string h = helpText(command);
        const size_t at = h.find("  --" + key + " ");
        EXPECT_NE(at, std::string::npos) << command << " --help has no --" << key;
        std::string line;  // the option's help, its wrapped lines joined
        for (size_t i = at + 2; i < h.size() && h.compare(i, 4, "\n  -") != 0; ++i)
            if (!(std::isspace(static_cast<unsigned char>(h[i])) && !line.empty() && line.back() == ' '))
                line += std::isspace(static_cast<unsigned char>(h[i])) ? ' ' : h[i];
        const size_t d = line.rfind(", default ");
        return d == std::string::npos ? line : line.substr(d + 10, line.find(' ', d + 10) - d - 10);
    };
    for (const char* c : {"tune", "robustness"}) {
        EXPECT_EQ(helpDefault(c, "engine"), "reference") << c;
        EXPECT_EQ(parse({c}).config.getString("engine"), "reference") << c;
        EXPECT_EQ(parse({c, "--engine", "simbody"}).config.getString("engine"), "simbody") << c;
    }
    EXPECT_EQ(helpDefault("excite", "specimen"), "off");
    EXPECT_EQ(helpDefault("excite", "controller"), "none");
    EXPECT_EQ(parse({"excite"}).config.getString("specimen"), "off");
    EXPECT_EQ(helpDefault("chirp", "engine"), "simbody");
    EXPECT_EQ(helpDefault("chirp", "specimen"), "quarter");
    EXPECT_EQ(parse({"chirp"}).config.getString("engine"), "simbody");
}

TEST(Config, SeismicHelpSaysWhatItRunsAndWritesWithExamplesThatParse) {
    // seismic --help named neither the shorthands' values nor its files'
    // contents, and had no example; its own sections came after [car].
    declareAllParameters();
    const std::string h = helpText("seismic");
    const auto optionLine = [&h](const std::string& option) {
        const size_t at = h.find("  --" + option + " ");
        return at == std::string::npos ? std::string() : h.substr(at, h.find("\n  --", at + 1) - at);
    };
    EXPECT_NE(optionLine("record").find("(el-centro|kobe|morgan-hill|file), default el-centro"),
              std::string::npos)
        << optionLine("record");
    EXPECT_NE(optionLine("partition").find("(1|2|3|4|file), default 1"), std::string::npos)
        << optionLine("partition");
    for (const char* word :
         {"config.ini", "timeseries.csv", "metrics.json", "results.mat", "x_n_1", "x_ref_1", "f_frame",
          "\"benchmark\": J1 (ms)", "J2-J9 (%)", "Exit status", "vrths.seismic"})
        EXPECT_NE(h.find(word), std::string::npos) << word;
    // The benchmark's own sections first, the Eq. 13 table's named only.
    const std::vector<size_t> order{h.find("\n[seismic]:"), h.find("\n[spring]:"), h.find("\n[benchmark]:"),
                                    h.find("\n[pi_lead]:"), h.find("also read"),   h.find("  [table]")};
    for (size_t i = 0; i < order.size(); ++i) EXPECT_NE(order[i], std::string::npos) << i;
    EXPECT_TRUE(std::is_sorted(order.begin(), order.end()));
    EXPECT_EQ(h.find("--table.kp"), std::string::npos);
    // Every example is a command line vrths takes, with the values it says.
    std::vector<std::vector<std::string>> examples;
    std::istringstream lines(h);
    for (std::string line; std::getline(lines, line);)
        if (line.rfind("  vrths seismic ", 0) == 0) examples.push_back(split(trim(line), ' '));
    ASSERT_GE(examples.size(), 3u);
    for (auto& args : examples) {
        args.erase(args.begin());  // "vrths"
        std::string text;
        for (const auto& a : args) text += a + " ";
        EXPECT_EQ(errorOf(args), "") << text;
        const CommandLine cl = parse(args);
        for (size_t i = 1; i + 1 < args.size(); i += 2) {
            const std::string name = args[i].substr(2);
            const std::string key = findParameter(name) ? name : "seismic." + name;
            if (findParameter(key)) EXPECT_EQ(cl.config.getString(key), args[i + 1]) << text;
        }
    }
    EXPECT_EQ(parse({"seismic", "--record", "kobe"}).config.getString("seismic.record"), "kobe");
}

TEST(Config, ACommandsHelpListsOnlyWhatItReads) {
    // chirp --help listed [link] and [openfresco], tune's --workers said
    // "sweep: ...", every --out listed every command's default.
    declareAllParameters();
    const std::map<std::string, std::vector<std::string>> notRead{
        {"chirp", {"link", "openfresco", "spread", "sweep", "excite", "bridge", "train", "irregularity"}},
        {"vbi", {"chirp", "openfresco", "spread", "sweep", "excite"}},
        {"tune", {"link", "openfresco", "sweep", "excite"}},
        {"serve", {"spread", "sweep", "excite"}},
        {"sweep", {}},
        {"seismic",
         {"chirp", "link", "openfresco", "spread", "sweep", "excite", "bridge", "train", "irregularity"}}};
    for (const auto& [command, sections] : notRead) {
        const std::string h = helpText(command);
        // The keys it names: as --KEY, and those of its "also read" lines
        // ("  [section] key, key," wrapped under the keys).
        std::set<std::string> named;
        std::istringstream lines(h);
        std::string line, section;
        bool brief = false;
        while (std::getline(lines, line)) {
            if (line.rfind("also read", 0) == 0) brief = true;
            if (line.empty()) brief = false;
            if (brief && line.rfind("  [", 0) == 0) {
                section = line.substr(3, line.find(']') - 3);
                line = line.substr(line.find(']') + 1);
            }
            for (const std::string& word : split(line, brief ? ',' : ' ')) {
                if (brief && !section.empty() && !word.empty()) named.insert(section + "." + word);
                if (!brief && word.rfind("--", 0) == 0 && findParameter(word.substr(2)))
                    named.insert(word.substr(2));
            }
        }
        const CommandSpec* spec = findCommand(command);
        std::set<std::string> reads;
        for (const auto& s : parameterSpecs())
            if (spec->reads(s.key)) reads.insert(s.key);
        EXPECT_EQ(named, reads) << command;
        for (const std::string& sec : sections) {
            EXPECT_EQ(h.find("--" + sec + "."), std::string::npos)
                << command << " --help names " << sec << ".*";
            EXPECT_EQ(h.find("[" + sec + "]"), std::string::npos)
                << command << " --help names [" << sec << "]";
            for (const std::string& key : reads)
                EXPECT_NE(key.rfind(sec + ".", 0), 0u) << command << " reads " << key;
        }
        // --out: the command's own default only.
        const size_t out = h.find("  --out DIR");
        ASSERT_NE(out, std::string::npos) << command;
        const std::string outText = h.substr(out, h.find("\n  --", out + 1) - out);
        EXPECT_NE(outText.find("runs/" + command), std::string::npos) << outText;
        EXPECT_EQ(outText.find("runs/", outText.find("runs/") + 1), std::string::npos) << outText;
        EXPECT_EQ(outText.find("frames"), std::string::npos) << outText;
        // The last line points to the full list.
        const std::string last = h.substr(h.rfind('\n', h.size() - 2) + 1);
        EXPECT_NE(last.find("vrths config"), std::string::npos) << command << ": " << last;
        EXPECT_NE(last.find("docs/PARAMETERS.md"), std::string::npos) << command << ": " << last;
    }
    // tune's --workers says what it is for tune.
    const std::string tune = helpText("tune");
    const size_t workers = tune.find("  --workers N");
    ASSERT_NE(workers, std::string::npos);
    const std::string workersText = tune.substr(workers, tune.find("\n  --", workers + 1) - workers);
    EXPECT_EQ(workersText.find("sweep"), std::string::npos) << workersText;
    EXPECT_NE(workersText.find("objective"), std::string::npos) << workersText;
    // The most used first: chirp's run selection, chirp.*, table.*, then the rest.
    const std::string chirp = helpText("chirp");
    const std::vector<size_t> order{chirp.find("--controller "), chirp.find("--engine "),
                                    chirp.find("--chirp.duration "), chirp.find("--table.kp "),
                                    chirp.find("[faults]")};
    for (size_t i = 0; i < order.size(); ++i) EXPECT_NE(order[i], std::string::npos) << i;
    EXPECT_TRUE(std::is_sorted(order.begin(), order.end()));
    // The refusal follows: the link's keys on a chirp are refused, on
    // their own commands read.
    EXPECT_NE(errorOf({"chirp", "--link.timeout", "0.5"})
                  .find("'--link.timeout' is not read by vrths chirp (it belongs to: vbi, serve)"),
              std::string::npos);
    EXPECT_NE(errorOf({"tune", "--openfresco.variant", findParameter("openfresco.variant")->defaultValue})
                  .find("(it belongs to: serve)"),
              std::string::npos);
    EXPECT_EQ(parse({"vbi", "--link.timeout", "0.5"}).config.getString("link.timeout"), "0.5");
    EXPECT_EQ(parse({"serve", "--link.timeout", "0.5"}).config.getString("link.timeout"), "0.5");
    EXPECT_EQ(parse({"chirp", "--realtime", "on", "--realtime.priority", "0"})
                  .config.getString("realtime.priority"),
              "0");
    EXPECT_NO_THROW(
        parse({"serve", "--openfresco.variant", findParameter("openfresco.variant")->defaultValue}));
}

TEST(Config, CrossChecksNameKeyAndValue) {
    auto fromArgs = [](std::vector<std::string> args) -> std::string {
        try {
            CommandLine cl = parse(args);
            PlantParams::fromConfig(cl.config);
            ChirpParams::fromConfig(cl.config);
        } catch (const ConfigError& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_NE(fromArgs({"chirp", "--chirp.f0", "5", "--chirp.f1", "5"}).find("'5' for chirp.f1"),
              std::string::npos);
    EXPECT_NE(fromArgs({"chirp", "--chirp.f1", "0.05"}).find("chirp.f1"), std::string::npos);
    EXPECT_NE(fromArgs({"chirp", "--vehicle.stiffnesses", "886000"}).find("'886000' for vehicle.stiffnesses"),
              std::string::npos);
    EXPECT_NE(fromArgs({"chirp", "--vehicle.dampings", "1,2,3"}).find("'1,2,3' for vehicle.dampings"),
              std::string::npos);
    EXPECT_NE(fromArgs({"chirp", "--vehicle.masses", ""}).find("'' for vehicle.masses: the vehicle chain"),
              std::string::npos);
    EXPECT_EQ(fromArgs({"chirp", "--vehicle.masses", "1000", "--vehicle.stiffnesses", "1e5",
                        "--vehicle.dampings", "1e3"}),
              "");
}

TEST(Config, UnknownKeyInIniFileIsNamed) {
    const std::string path = test::tempPath("bad.ini");
    { std::ofstream(path) << "[table]\nkp = 0.25\nstroke_typo = 3\n"; }
    const std::string err = errorOf({"chirp", "--config", path});
    EXPECT_NE(err.find("table.stroke_typo"), std::string::npos) << err;
    EXPECT_NE(err.find(path), std::string::npos) << err;
    { std::ofstream(path) << "[table]\nkp = fast\n"; }
    EXPECT_NE(errorOf({"chirp", "--config", path}).find("'fast' for table.kp"), std::string::npos);
    std::remove(path.c_str());
    EXPECT_NE(errorOf({"chirp", "--config", path}).find(path), std::string::npos);  // missing file
}

TEST(BridgeParams, CommandLineAndIniAcceptIrregularityBesideItsSection) {
    // `irregularity` (no section) and `irregularity.*` coexist: boost
    // program_options without guessing matches option names exactly.
    declareAllParameters();
    CommandLine cl = parseCommandLine({"vrths", "config", "--irregularity", "german-low",
                                       "--irregularity.min_wavelength", "2", "--bridge.spans", "30,40"});
    EXPECT_EQ(cl.config.getString("irregularity"), "german-low");
    EXPECT_EQ(cl.config.getReal("irregularity.min_wavelength"), 2.0);
    EXPECT_EQ(cl.config.getRealList("bridge.spans"), (std::vector<double>{30, 40}));
    const std::string path = test::tempPath("bridge.ini");
    {
        std::ofstream f(path);
        f << "irregularity = german-high\n[irregularity]\nmax_wavelength = 80\ncomponents = 50\n"
             "[bridge]\nintegrator = newmark\n";
    }
    cl = parseCommandLine({"vrths", "config", "--config", path});
    EXPECT_EQ(TrackIrregularityParams::fromConfig(cl.config).kind, IrregularityKind::GermanHigh);
    EXPECT_EQ(cl.config.getReal("irregularity.max_wavelength"), 80.0);
    EXPECT_EQ(cl.config.getInt("irregularity.components"), 50);
    EXPECT_EQ(BridgeParams::fromConfig(cl.config).integrator, BridgeIntegrator::Newmark);
    // The printed INI reads back to the same configuration.
    { std::ofstream(path) << cl.config.toIni(); }
    EXPECT_EQ(parseCommandLine({"vrths", "config", "--config", path}).config.values(), cl.config.values());
    std::remove(path.c_str());
}

// A value given in INI text is quoted clipped and printable: a line of a
// binary file used to be echoed whole, control bytes and all
// (tests/fuzz/fuzz_ini.cpp).
TEST(Config, BadValueOfBinaryInputIsQuotedOnOneShortPrintableLine) {
    std::string value;
    for (int i = 0; i < 3000; ++i) value += char(i % 3 == 0 ? 0x1b : i % 3 == 1 ? 0xfe : 'a');
    for (const std::string& text : {"[table]\nkp = " + value + "\n", "[run]\nseed = " + value + "\n",
                                    "[vehicle]\nmasses = 1," + value + "\n"}) {
        Config cfg;
        try {
            applyIni(text, cfg, "binary.ini");
            ADD_FAILURE() << "accepted";
        } catch (const ConfigError& e) {
            const std::string m = e.what();
            EXPECT_EQ(oneLine(m), m);
            EXPECT_LE(m.size(), 300u) << m;
            EXPECT_NE(m.find("binary.ini"), std::string::npos) << m;
        }
    }
}
