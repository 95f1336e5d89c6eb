// Bad input never corrupts a run: a catalogue of bad inputs across
// every command, each exiting 2 with one line that names the key or the file
// and leaving no output behind; non-finite and out-of-range numbers refused
// by Config::set; and a seeded fuzz of the INI parser and the typed
// parameter sets (random bytes, truncated lines, huge numbers) that may only
// ever fail with a ConfigError.
#include <gtest/gtest.h>

#include <random>

#include "SafetySupport.h"
#include "apps/cli/Cli.h"
#include "apps/runs/AllParameters.h"
#include "bridge/BridgeParams.h"
#include "bridge/TrackIrregularity.h"
#include "bridge/VbiParams.h"
#include "models/SafetyParams.h"
#include "models/Text.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

void writeFile(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

struct BadInput {
    std::string args;    // command and options (the test appends --out DIR unless told)
    std::string names;   // the key or file the message must name
    bool addOut = true;  // false: a command that writes no directory (--out is refused there)
};

}  // namespace

TEST(BadInput, CatalogueExitsTwoWithOneLineNamingTheKeyOrFileAndWritesNothing) {
    const std::string files = tempPath("bad_inputs");
    fs::create_directories(files);
    const std::string unknownKey = files + "/unknown_key.ini", garbage = files + "/garbage.ini",
                      nanValue = files + "/nan.ini", truncated = files + "/truncated.ini",
                      randomBytes = files + "/random.ini", notALibrary = files + "/notalib.so",
                      regularFile = files + "/regular", badList = files + "/badlist.ini";
    writeFile(unknownKey, "[table]\nnope = 1\n");
    writeFile(garbage, "[table]\nkp = 0.3\nthis is not an option line\n");
    writeFile(nanValue, "[table]\nkp = nan\n");
    writeFile(truncated, "[table\nkp = 0.3\n");
    writeFile(badList, "[vehicle]\nmasses = 514,4223.25\nstiffnesses = 886000\n");
    {
        std::mt19937 rng(7);
        std::string bytes;
        for (int i = 0; i < 400; ++i) bytes += char(rng() & 0xff);
        writeFile(randomBytes, bytes);
    }
    writeFile(notALibrary, "this is a text file, not a shared library\n");
    writeFile(regularFile, "a regular file\n");

    const std::vector<BadInput> bad{
        // unknown keys and commands
        {"chirp --table.bogus 1", "table.bogus"},
        {"vbi --bridge.nope 3", "bridge.nope"},
        {"controllers --bogus 1", "bogus"},
        {"nosuchcommand", "nosuchcommand"},
        // numbers that do not parse, and NaN / Inf / overflow given as values
        {"chirp --table.kp x", "table.kp"},
        {"chirp --table.kp nan", "table.kp"},
        {"chirp --table.kp inf", "table.kp"},
        {"chirp --table.kp -inf", "table.kp"},
        {"chirp --table.kp 1e999", "table.kp"},
        {"chirp --vehicle.masses 514,nan", "vehicle.masses"},
        {"chirp --run.seed 1.5", "run.seed"},
        {"chirp --limits.valve_saturation_samples 2.5", "limits.valve_saturation_samples"},
        {"config --table.kp abc", "table.kp", false},
        // negative or zero physical quantities
        {"chirp --table.platen_mass 0", "table.platen_mass"},
        {"chirp --table.bulk_modulus -7.8e8", "table.bulk_modulus"},
        {"chirp --table.oil_density 0", "table.oil_density"},
        {"chirp --control.rate_hz 0", "control.rate_hz"},
        {"chirp --chirp.amplitude 0", "chirp.amplitude"},
        {"chirp --limits.stroke -0.1", "limits.stroke"},
        {"vbi --run.speed_kmh 0", "run.speed_kmh"},
        {"vbi --bridge.EI 0", "bridge.EI"},
        {"design --controller drc --drc.filter_time_constant 0", "drc.filter_time_constant", false},
        // out of range, inconsistent
        {"chirp --chirp.f0 3 --chirp.f1 2", "chirp.f1"},
        {"chirp --chirp.duration 1e300", "chirp.duration"},
        {"chirp --faults.drop_probability 1.5", "faults.drop_probability"},
        {"chirp --faults.adc_bits 64", "faults.adc_bits"},
        {"chirp --faults.stuck_sensor lvdt", "faults.stuck_sensor"},
        {"chirp --faults.delay_samples -1", "faults.delay_samples"},
        {"chirp --engine warp", "engine"},
        {"chirp --sensors.noise_streams one", "sensors.noise_streams"},
        {"seismic --sensors.noise_streams same", "sensors.noise_streams"},
        {"chirp --controller nosuch", "controller"},
        {"design --controller outer --outer.poles 1,2", "outer.poles", false},
        // inconsistent lists
        {"chirp --vehicle.masses 1,2,3", "vehicle.stiffnesses"},
        {"chirp --vehicle.dampings 1", "vehicle.dampings"},
        {"chirp --vehicle.masses 514,,4223", "vehicle.masses"},
        {"vbi --bridge.spans 66,,66", "bridge.spans"},
        {"vbi --irregularity bumpy", "irregularity"},
        // robustness
        {"robustness --samples 0", "samples"},
        {"robustness --samples many", "samples"},
        {"bench --repeat 0", "repeat", false},
        {"bench --repeat 2.5", "repeat", false},
        {"robustness --case bridge", "case"},
        {"robustness --spread.bulk_modulus 1.5", "spread.bulk_modulus"},
        {"robustness --controller standard", "controller"},
        // config files: missing, unreadable, malformed, bad values inside
        {"chirp --config " + files + "/missing.ini", files + "/missing.ini"},
        {"chirp --config " + files, files},  // a directory
        {"chirp --config " + unknownKey, unknownKey},
        {"chirp --config " + garbage, garbage},
        {"vbi --config " + nanValue, nanValue},
        {"chirp --config " + truncated, truncated},
        {"chirp --config " + randomBytes, randomBytes},
        {"robustness --config " + badList, "vehicle.stiffnesses"},
        // plug-ins that are not libraries
        {"chirp --plugin " + notALibrary, notALibrary},
        {"vbi --plugin " + files + "/missing.so", files + "/missing.so"},
        // an output directory that cannot be created (under a regular file)
        {"chirp --out " + regularFile + "/run", regularFile + "/run", false},
        {"vbi --out " + regularFile + "/run", regularFile + "/run", false},
        {"robustness --samples 1 --out " + regularFile + "/run", regularFile + "/run", false},
    };
    ASSERT_GE(bad.size(), 30u);
    for (const BadInput& b : bad) {
        SCOPED_TRACE(b.args);
        const std::string dir = tempPath("bad_out");
        std::string err, out;
        const int status = runVrths(b.args + (b.addOut ? " --out " + dir : std::string()), &err, &out);
        EXPECT_EQ(status, 2) << err;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
        EXPECT_EQ(err.rfind("vrths: ", 0), 0u) << err;
        EXPECT_NE(err.find(b.names), std::string::npos)
            << "message does not name '" << b.names << "': " << err;
        EXPECT_TRUE(out.empty()) << out;
        EXPECT_FALSE(fs::exists(dir));
    }
    EXPECT_EQ(slurp(regularFile), "a regular file\n");  // untouched
    EXPECT_FALSE(fs::exists(regularFile + ".part"));
    fs::remove_all(files);
}

TEST(BadInput, ConfigSetRefusesNonFiniteAndOverflowingNumbers) {
    Config cfg;
    for (const char* key : {"table.kp", "limits.stroke", "vehicle.masses", "run.seed", "faults.adc_bits"})
        for (const char* value : {"nan", "NaN", "-nan", "inf", "-inf", "INF", "infinity", "1e999", "-1e999",
                                  " nan ", "1,nan", "nan(0x1)", "0x1p99999"}) {
            EXPECT_THROW(cfg.set(key, value), ConfigError) << key << " = " << value;
        }
    // The stored values are unchanged.
    EXPECT_EQ(cfg.getReal("table.kp"), 0.25);
    EXPECT_EQ(cfg.getRealList("vehicle.masses"), (std::vector<double>{514, 4223.25}));
    // Large but finite numbers are numbers.
    EXPECT_NO_THROW(cfg.set("limits.stroke", "1e300"));
}

namespace {

/// Every typed parameter set of a run, from cfg: may only fail with ConfigError.
void buildEverything(const Config& cfg) {
    PlantParams::fromConfig(cfg);
    ChirpParams::fromConfig(cfg);
    SensorParams::fromConfig(cfg);
    EngineParams::fromConfig(cfg);
    LimitParams::fromConfig(cfg);
    FaultParams::fromConfig(cfg);
    SpreadParams::fromConfig(cfg);
    BridgeParams::fromConfig(cfg).validate();
    VbiParams::fromConfig(cfg);
    TrackIrregularityParams::fromConfig(cfg);
}

std::string randomValue(std::mt19937_64& rng) {
    static const std::vector<std::string> pieces{
        "0",        "1",      "-1",  "2.5e7", "1e308", "1e309",
        "-1e400",   "1e-400", "nan", "inf",   "0x10",  "1,2",
        "1,,2",     ",",      "on",  "off",   "zoh",   "reference",
        "simbody",  "none",   "drc", "",      " ",     "\t",
        "=",        "[",      "]",   "#",     ";",     "999999999999999999999999999999",
        "-0",       "1e",     "e5",  "1.2.3", "--",    "1 2",
        "\xff\xfe", "\x01"};
    std::string v;
    const int n = int(rng() % 3) + 1;
    for (int i = 0; i < n; ++i) v += pieces[rng() % pieces.size()];
    if (rng() % 10 == 0) v += std::string(size_t(rng() % 400), '9');  // huge numbers
    return v;
}

std::string fuzzInput(std::mt19937_64& rng, const std::vector<ParamSpec>& specs) {
    std::string text;
    switch (rng() % 4) {
        case 0: {  // random bytes
            const size_t n = rng() % 300;
            for (size_t i = 0; i < n; ++i) text += char(rng() & 0xff);
            break;
        }
        case 1:    // valid lines with random values
        case 2: {  // ... then truncated or mutated at random places
            const int lines = int(rng() % 8) + 1;
            std::string section;
            for (int i = 0; i < lines; ++i) {
                const ParamSpec& s = specs[rng() % specs.size()];
                const auto dot = s.key.find('.');
                const std::string sec = dot == std::string::npos ? "" : s.key.substr(0, dot);
                if (sec != section && !sec.empty()) text += "[" + sec + "]\n";
                section = sec;
                text += (dot == std::string::npos ? s.key : s.key.substr(dot + 1)) + " = " +
                        (rng() % 2 ? s.defaultValue : randomValue(rng)) + "\n";
            }
            if (rng() % 2 && !text.empty()) text.resize(rng() % text.size());  // truncated mid-line
            const int mutations = int(rng() % 4);
            for (int i = 0; i < mutations && !text.empty(); ++i)
                text[rng() % text.size()] = char(rng() & 0xff);
            break;
        }
        default: {  // structure noise
            static const std::vector<std::string> lines{"[",
                                                        "]",
                                                        "[table",
                                                        "table]",
                                                        "[]",
                                                        "=",
                                                        "= 1",
                                                        "kp",
                                                        "kp =",
                                                        "[table]\nkp",
                                                        "#comment",
                                                        "[table]\n\n\n",
                                                        "[table]\nkp = 0.3\nkp = 0.4"};
            const int n = int(rng() % 5) + 1;
            for (int i = 0; i < n; ++i) text += lines[rng() % lines.size()] + (rng() % 3 ? "\n" : "");
        }
    }
    return text;
}

}  // namespace

TEST(BadInput, ConfigParserFuzzNeverCrashesAndFailsOnlyWithConfigError) {
    declareAllParameters();  // every key of the CLI
    const std::vector<ParamSpec> specs = parameterSpecs();
    const std::string path = tempPath("fuzz.ini");
    std::mt19937_64 rng(20240607);
    long parsed = 0, rejected = 0;
    for (int i = 0; i < 3000; ++i) {
        const std::string text = fuzzInput(rng, specs);
        writeFile(path, text);
        Config cfg;
        try {
            applyConfigFile(path, cfg);
            buildEverything(cfg);
            ++parsed;
        } catch (const ConfigError& e) {
            ++rejected;
            const std::string what = e.what();
            ASSERT_FALSE(what.empty());
        } catch (const std::exception& e) {
            FAIL() << "case " << i << ": " << typeid(e).name() << ": " << e.what() << "\ninput:\n" << text;
        }
        // Config::set directly, with a random key and value.
        const ParamSpec& s = specs[rng() % specs.size()];
        try {
            cfg.set(s.key, randomValue(rng));
            buildEverything(cfg);
        } catch (const ConfigError&) {
        } catch (const std::exception& e) {
            FAIL() << "set " << s.key << ": " << typeid(e).name() << ": " << e.what();
        }
    }
    std::remove(path.c_str());
    // Both outcomes occur: the fuzz reaches past the parser.
    EXPECT_GT(parsed, 100);
    EXPECT_GT(rejected, 100);
}

// `vrths chirp --config /bin/ls`: a binary file given as a config file is
// refused with one short printable line (it printed part of the ELF header
// as the unknown key), exit 2 and nothing written. The binary vrths itself
// is the ELF file here (/bin/ls too where there is one).
TEST(BadInput, BinaryConfigFileGivesOneShortPrintableLine) {
    std::vector<std::string> files{VRTHS_BINARY};
    if (fs::exists("/bin/ls")) files.push_back("/bin/ls");
    for (const std::string& file : files) {
        SCOPED_TRACE(file);
        const std::string dir = tempPath("binary_config_out");
        std::string err, out;
        EXPECT_EQ(runVrths("chirp --config " + file + " --out " + dir, &err, &out), 2) << err;
        ASSERT_FALSE(err.empty());
        EXPECT_EQ(err.back(), '\n');
        const std::string line = err.substr(0, err.size() - 1);
        EXPECT_EQ(line.find('\n'), std::string::npos) << err;
        EXPECT_EQ(oneLine(line), line);  // no control bytes, valid UTF-8
        EXPECT_LE(line.size(), 300u) << line;
        EXPECT_NE(line.find(file), std::string::npos) << line;
        EXPECT_TRUE(out.empty()) << out;
        EXPECT_FALSE(fs::exists(dir));
    }
}
