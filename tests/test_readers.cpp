// The readers of outside input on the one number parser and the one INI
// tokenizer (models/Numbers.h, models/Ini.h), and the one declaration of
// every parameter (apps/runs/AllParameters.h).
//
// Independent results: each reader's refusal names the key and the value
// written in the test; a run's config.ini, read back, must give the very
// configuration and the very run (timeseries.csv byte for byte); the keys of
// `vrths config` (the binary) against the registry of this process.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "SafetySupport.h"
#include "apps/cli/Cli.h"
#include "apps/identify/Recording.h"
#include "apps/runs/AllParameters.h"
#include "apps/runs/Run.h"
#include "apps/runs/Study.h"
#include "bridge/TrackIrregularity.h"
#include "models/Ini.h"
#include "render/RunRecording.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

void expectNames(const std::string& message, const std::vector<std::string>& parts) {
    EXPECT_FALSE(message.empty()) << "accepted";
    for (const auto& p : parts)
        EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' in: " << message;
}

/// The keys of an INI text (section.key, or key before any section).
std::set<std::string> keysOf(const std::string& ini) {
    std::set<std::string> keys;
    for (const IniLine& l : readIniLines(ini, "vrths config"))
        if (!l.isSection()) keys.insert(l.section.empty() ? l.key : l.section + "." + l.key);
    return keys;
}

}  // namespace

// Every reader refuses what is not a number by the one grammar (hexadecimal,
// trailing junk, white space inside, non-finite) and names key and value.
TEST(Readers, EveryNumberReaderNamesTheKeyAndTheValue) {
    declareAllParameters();
    // The command line's counts.
    expectNames(configErrorOf([] {
                    parseCommandLine({"vrths", "sweep", "--workers", "0x10"});
                }),
                {"'0x10'", "workers", "expected an integer from 1 to 4096"});
    expectNames(configErrorOf([] {
                    parseCommandLine({"vrths", "robustness", "--samples", "5 "});
                }),
                {"'5 '", "samples"});
    EXPECT_EQ(parseCommandLine({"vrths", "sweep", "--workers", "+3"}).workers, 3);
    // A parameter on the command line and in a --config file (with its line).
    expectNames(configErrorOf([] {
                    parseCommandLine({"vrths", "chirp", "--table.kp", "0x1p-2"});
                }),
                {"'0x1p-2'", "table.kp", "expected a number"});
    const std::string ini = tempPath("readers.ini");
    { std::ofstream(ini) << "# a\n[chirp]\nrepeat = 2.0\n"; }
    expectNames(configErrorOf([&] {
                    parseCommandLine({"vrths", "chirp", "--config", ini});
                }),
                {"'2.0'", "chirp.repeat", "expected an integer", ini + ":3"});
    fs::remove(ini);
    // The study file: [sweep] integers, [base] values, [axes] ranges.
    expectNames(configErrorOf([] { parseStudy("[sweep]\nmode = random\nsamples = 0x10\n", "s.ini"); }),
                {"'0x10'", "samples", "s.ini:3"});
    expectNames(configErrorOf([] { parseStudy("[sweep]\nseed = 1.5\n", "s.ini"); }),
                {"'1.5'", "seed", "s.ini:2"});
    expectNames(configErrorOf([] {
                    parseStudy("[sweep]\ncommand = chirp\n[axes]\nchirp.amplitude = 1e-3:inf\n", "s.ini");
                }),
                {"'inf'", "chirp.amplitude", "must be finite"});
    expectNames(configErrorOf([] {
                    parseStudy("[sweep]\ncommand = chirp\n[base]\nchirp.f0 = 0.1x # typo\n", "s.ini");
                }),
                {"'0.1x'", "chirp.f0"});
    // A recording's unit factor and a measured profile's row.
    expectNames(configErrorOf([] { ColumnMap::parse("", "x=0x10"); }), {"units", "'0x10'"});
    const std::string profile = tempPath("readers_profile.csv");
    { std::ofstream(profile) << "position,elevation\n0,0\n1e1x,0\n"; }
    expectNames(configErrorOf([&] { readMeasuredProfile(profile, false); }),
                {"irregularity.file", "row 3", "position '1e1x'"});
    fs::remove(profile);
    // A run's bridge geometry in config.ini.
    const std::string run = tempPath("readers_run");
    fs::create_directories(run);
    std::ofstream(run + "/timeseries.csv")
        << "t,x_ref,x_table,x_vehicle,y_ref,midspan_1\n0,0,0,0,0,0\n0.001,0,0,0.1,0,0\n";
    std::ofstream(run + "/config.ini") << "[bridge]\nspans = 66\ngap = 0x1\n";
    expectNames(configErrorOf([&] { RunRecording::load(run); }), {"bridge.gap", "'0x1'"});
    fs::remove_all(run);
}

// Before, the study reader declared the controllers', the bridge's and the
// sweep's keys but not excite.*: a program other than the CLI (which declared
// them first) could not sweep them. In a fresh process (a death test re-runs
// this binary for this test alone) parseStudy alone must know every key.
TEST(Readers, TheStudyReaderAloneKnowsEveryKey) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    EXPECT_EXIT(
        {
            const Study s = parseStudy(
                "[sweep]\ncommand = chirp\n[base]\nexcite.amplitude = 0.001\nsweep.save = summary\n"
                "[axes]\nexcite.f1 = 10,20\nbridge.gap = 0.1,0.2\n",
                "s.ini");
            std::exit(s.cases.size() == 4 && s.base.size() == 2 ? 0 : 1);
        },
        ::testing::ExitedWithCode(0), "");
}

// The CLI, the Python module and the study reader declare through
// declareAllParameters: `vrths config` (the binary, its own process) prints
// exactly the keys this process's registry holds after that one call.
TEST(Readers, OneDeclarationGivesTheKeysOfVrthsConfig) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    std::string out, err;
    ASSERT_EQ(runVrths("config", &err, &out), 0) << err;
    const std::set<std::string> printed = keysOf(out);
    for (const char* k : {"controller", "table.kp", "model.a31", "outer.poles", "drc.filter_time_constant",
                          "bridge.spans", "irregularity.file", "train.cars", "sweep.save", "excite.period"})
        EXPECT_EQ(printed.count(k), 1u) << k;
    // A fresh process holds nothing but the built-in keys until the call.
    EXPECT_EXIT(
        {
            const size_t before = parameterSpecs().size();
            declareAllParameters();
            std::set<std::string> keys;
            for (const ParamSpec& s : parameterSpecs()) keys.insert(s.key);
            // And Config's INI of that registry is `vrths config`'s, byte for byte.
            std::exit(before < keys.size() && keys == printed && Config().toIni() == out ? 0 : 1);
        },
        ::testing::ExitedWithCode(0), "");
}

// The bug: config.ini wrote irregularity.file = /data/run#3.csv and read it
// back as /data/run. A run whose profile path holds '#' and ';' is run
// again from its config.ini: the same configuration, the same series.
TEST(Readers, ARunsConfigIniReproducesTheRun) {
    declareAllParameters();
    const std::string dir = tempPath("readers_ini_run");
    fs::remove_all(dir);
    fs::create_directories(dir + "/data #1");
    Config cfg = configOf({{"engine", "reference"},
                           {"controller", "drc"},
                           {"bridge.spans", "24"},
                           {"bridge.modes", "4"},
                           {"run.lead_out", "0.1"},
                           {"irregularity", "german-low"}});
    const std::string profile = dir + "/data #1/run#3;b.csv";  // '#' after a blank only in the folder
    EXPECT_NE(configErrorOf([&] { cfg.set("irregularity.file", profile); }), "");  // " #" is refused
    const std::string path = dir + "/data#1/run#3;b.csv";
    fs::create_directories(dir + "/data#1");
    std::ofstream(path) << trackProfileCsv(trackProfileOf(cfg));
    cfg.set("irregularity", "file");
    cfg.set("irregularity.file", path);

    RunOutput first;
    first.dir = dir + "/first";
    ASSERT_EQ(Case::vbi(cfg).run(first).status, RunStatus::Ok);
    Config back;
    applyIniFile(first.dir + "/config.ini", back);
    EXPECT_EQ(back.getString("irregularity.file"), path);
    EXPECT_EQ(back.values(), cfg.values());
    EXPECT_EQ(RunRecording::load(first.dir).config().at("irregularity.file"), path);
    RunOutput second;
    second.dir = dir + "/second";
    ASSERT_EQ(Case::vbi(back).run(second).status, RunStatus::Ok);
    EXPECT_EQ(slurp(second.dir + "/timeseries.csv"), slurp(first.dir + "/timeseries.csv"));
    EXPECT_EQ(slurp(second.dir + "/config.ini"), slurp(first.dir + "/config.ini"));
    EXPECT_GT(slurp(first.dir + "/timeseries.csv").size(), 1000u);
    fs::remove_all(dir);
}
