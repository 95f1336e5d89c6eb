// Input that changes nothing, is impossible or cannot be held, through the
// binary (issue 34): a key the configuration leaves unread (refused on the
// command line, a warning from a --config file, a run's own config.ini runs
// again), the car's axles out of order, a run too long for memory blamed on
// the key that made it long, a controller plug-in's signal names checked
// like keys, and the commands that cannot run the car refused before a file
// is written. Every refusal: exit 2, one line naming the keys, nothing left.
#include <gtest/gtest.h>

#include <algorithm>

#include "SafetySupport.h"
#include "models/TimeSeries.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

struct Refusal {
    std::string args;                // the command and its options (--out DIR appended)
    std::vector<std::string> names;  // what the one line must name
    bool addOut = true;              // false: a command without --out (modes)
};

void expectRefused(const std::vector<Refusal>& refusals) {
    for (const Refusal& r : refusals) {
        SCOPED_TRACE(r.args);
        const std::string dir = tempPath("conflict_out");
        fs::remove_all(dir);
        std::string err, out;
        EXPECT_EQ(runVrths(r.args + (r.addOut ? " --out " + dir : std::string()), &err, &out), 2) << err;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
        EXPECT_EQ(err.rfind("vrths: ", 0), 0u) << err;
        for (const std::string& name : r.names)
            EXPECT_NE(err.find(name), std::string::npos) << "does not name '" << name << "': " << err;
        EXPECT_TRUE(out.empty()) << out;
        EXPECT_FALSE(fs::exists(dir)) << "written before the refusal";
    }
}

void writeFile(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

const std::string kShortChirp = " --engine reference --chirp.duration 2";
const std::string kCrash = std::string(" --plugin ") + CRASH_PLUGIN + " --controller crash --crash.mode none";

}  // namespace

TEST(UnreadKeys, OnTheCommandLineTheyAreRefusedNamingTheKeyThatMakesThemUnread) {
    expectRefused({
        {"chirp --tables 2" + kShortChirp, {"tables", "specimen = quarter"}},
        {"chirp --tables 4" + kShortChirp,
         {"tables", "specimen = quarter"}},  // the default changes nothing too
        {"chirp --car.half_wheelbase 1" + kShortChirp, {"car.half_wheelbase", "specimen = quarter"}},
        {"excite --car.body_mass 40000", {"car.body_mass", "specimen = off"}},
        {"modes --car.body_mass 40000", {"car.body_mass", "specimen = quarter"}, false},
        {"chirp --realtime.priority 50" + kShortChirp, {"realtime.priority", "realtime = off"}},
        {"chirp --realtime.overrun stop" + kShortChirp, {"realtime.overrun", "realtime = off"}},
        {"vbi --engine reference --specimen car --load.force 1000", {"load.force", "load = quarter-vehicle"}},
        {"vbi --engine reference --specimen car --train constant --train.physical_axle 2",
         {"train.physical_axle", "specimen = car"}},
        {"vbi --engine reference --load.force 1000", {"load.force", "load = quarter-vehicle"}},
        {"robustness --samples 1 --tables 2", {"tables", "specimen = quarter"}},
    });
}

// The RTHS benchmark's keys (docs/MODEL.md section 17): spring.* only with
// specimen = spring, benchmark.* only with actuator.model = benchmark; a rod
// that would move no mass; the spring on the bridge or in `vrths modes`.
TEST(UnreadKeys, TheBenchmarksKeysAndSpecimenAreRefusedWhereTheyCannotAct) {
    expectRefused({
        {"chirp --spring.mass 30" + kShortChirp, {"spring.mass", "specimen = quarter"}},
        {"chirp --benchmark.a3 3" + kShortChirp, {"benchmark.a3", "actuator.model = eq13"}},
        {"chirp --actuator.model benchmark --specimen off" + kShortChirp,
         {"benchmark.rod_mass", "specimen = off", "actuator.model = benchmark"}},
        {"vbi --engine reference --specimen spring", {"specimen", "spring"}},
        {"modes --specimen spring", {"specimen", "spring"}, false},
        {"chirp --actuator.model eq14" + kShortChirp, {"actuator.model", "eq14"}},
    });
    const std::string dir = tempPath("benchmark_keys");
    std::string err;
    EXPECT_EQ(
        runVrths("chirp --actuator.model benchmark --specimen spring --spring.mass 30 --benchmark.a3 3" +
                     kShortChirp + " --out " + dir,
                 &err),
        0)
        << err;
    fs::remove_all(dir);
}

TEST(UnreadKeys, ReadTheyRun) {
    const std::string dir = tempPath("read_keys");
    std::string err;
    EXPECT_EQ(runVrths("vbi --engine reference --load moving-force --load.force 1000 --out " + dir, &err), 0)
        << err;
    EXPECT_EQ(
        runVrths("chirp --specimen car --tables 2 --car.half_wheelbase 1.5" + kShortChirp + " --out " + dir,
                 &err),
        0)
        << err;
    EXPECT_EQ(err.find("warning"), std::string::npos) << err;
    fs::remove_all(dir);
}

TEST(UnreadKeys, FromAConfigFileTheyAreAWarningAndARunsOwnConfigIniRunsAgainSilently) {
    const std::string dir = tempPath("unread_file");
    fs::remove_all(dir);
    fs::create_directories(dir);
    // A run's config.ini carries every key, the unread ones at their defaults.
    std::string err;
    for (const std::string specimen : {"quarter", "car"}) {
        SCOPED_TRACE(specimen);
        const std::string first = dir + "/" + specimen, again = first + "_again";
        ASSERT_EQ(runVrths("vbi --engine reference --specimen " + specimen + " --out " + first, &err), 0)
            << err;
        ASSERT_EQ(runVrths("vbi --config " + first + "/config.ini --out " + again, &err), 0) << err;
        EXPECT_EQ(err.find("warning"), std::string::npos) << err;
        EXPECT_EQ(slurp(first + "/timeseries.csv"), slurp(again + "/timeseries.csv"));
    }
    // Away from their defaults: one warning line each, and the run goes on.
    const std::string ini = dir + "/unread.ini";
    writeFile(ini, "tables = 2\n[car]\nhalf_wheelbase = 1.5\n[realtime]\npriority = 50\n");
    const std::string out = dir + "/from_file";
    ASSERT_EQ(runVrths("chirp --config " + ini + kShortChirp + " --out " + out, &err), 0) << err;
    for (const std::string line :
         {"vrths: warning: tables = 2 (from " + ini + ") changes nothing with specimen = quarter",
          "vrths: warning: car.half_wheelbase = 1.5 (from " + ini +
              ") changes nothing with specimen = quarter",
          "vrths: warning: realtime.priority = 50 (from " + ini + ") changes nothing with realtime = off"})
        EXPECT_NE(err.find(line), std::string::npos) << err;
    EXPECT_TRUE(fs::exists(out + "/metrics.json"));
    // The file's key given again on the command line is the user's: refused.
    expectRefused(
        {{"chirp --config " + ini + " --tables 2" + kShortChirp, {"tables", "specimen = quarter"}}});
    fs::remove_all(dir);
}

TEST(CarGeometry, AxlesOutOfOrderAreRefusedFromTheCommandLineAndFromAFile) {
    const std::string ini = tempPath("axles.ini");
    writeFile(ini, "specimen = car\n[car]\nhalf_bogie_spacing = 1\n");
    expectRefused({
        {"chirp --specimen car --car.half_bogie_spacing 1" + kShortChirp,
         {"car.half_bogie_spacing", "car.half_wheelbase", "out of order"}},
        {"chirp --config " + ini + kShortChirp, {"car.half_bogie_spacing", "car.half_wheelbase"}},
        {"vbi --engine reference --specimen car --car.half_wheelbase 1e300",
         {"'1e300' for car.half_wheelbase"}},
        {"modes --specimen car --car.half_bogie_spacing 1.25", {"car.half_bogie_spacing"}, false},
    });
    fs::remove(ini);
}

TEST(LongRuns, AreBlamedOnTheKeyThatMadeThemLongAndRefusedAboveTheMemoryBound) {
    expectRefused({
        // the car's length, not the speed, makes these runs long
        {"vbi --engine reference --specimen car --car.half_bogie_spacing 1e300",
         {"'1e300' for car.half_bogie_spacing", "1e8 samples"}},
        {"vbi --engine reference --specimen car --car.half_bogie_spacing 1e6",
         {"'1e6' for car.half_bogie_spacing", "bytes", "4294967296"}},
        {"vbi --engine reference --bridge.spans 3e6", {"bridge.spans", "bytes"}},
        {"vbi --engine reference --run.speed_kmh 1e-3", {"run.speed_kmh"}},
        {"chirp --engine reference --chirp.duration 1e5 --control.rate_hz 1000", {"chirp.duration", "bytes"}},
        {"chirp --engine reference --chirp.duration 2 --control.rate_hz 2e7", {"control.rate_hz", "bytes"}},
    });
    // Below the bound the same keys run.
    const std::string dir = tempPath("long_ok");
    std::string err;
    EXPECT_EQ(runVrths("vbi --engine reference --specimen car --car.half_bogie_spacing 9 --out " + dir, &err),
              0)
        << err;
    fs::remove_all(dir);
}

TEST(SignalNames, APlugInsSignalNamedLikeAColumnOrHoldingACommaIsRefusedBeforeAnythingIsWritten) {
    expectRefused({
        {"chirp" + kCrash + " --crash.signal x_table" + kShortChirp, {"controller signal 'x_table'"}},
        {"chirp" + kCrash + " --crash.signal u_r" + kShortChirp, {"controller signal 'u_r'", "twice"}},
        {"chirp" + kCrash + " --crash.signal a,b" + kShortChirp, {"controller signal 'a,b'"}},
        {"chirp" + kCrash + " --crash.signal 'a\"b'" + kShortChirp, {"controller signal 'a\"b'"}},
        // a column of the bridge substructure: found at the first sample, the files removed again
        {"vbi --engine reference" + kCrash + " --crash.signal F_I", {"controller signal 'F_I'", "reference"}},
    });
    // A good name is recorded as a column.
    const std::string dir = tempPath("good_signal");
    std::string err;
    ASSERT_EQ(
        runVrths("chirp" + kCrash + " --crash.signal plug.in_signal" + kShortChirp + " --out " + dir, &err),
        0)
        << err;
    const TimeSeries ts = TimeSeries::readCsv(dir + "/timeseries.csv");
    EXPECT_GE(ts.column("plug.in_signal"), 0);
    EXPECT_GE(ts.column("u_r"), 0);  // the inner outer's
    fs::remove_all(dir);
}

TEST(CarCommands, WhatCannotRunTheCarIsRefusedNamingSpecimenBeforeAFileIsWritten) {
    expectRefused({
        {"study --specimen car", {"specimen", "studies/car.ini"}},
        {"excite --specimen car --tables 2 --excite.table 3", {"excite.table", "'3'", "2"}},
        {"excite --excite.table 2", {"excite.table", "'2'", "1"}},
    });
}

// excite --specimen car: the one excitation drives every table (the same
// x_ref_j on each), or with excite.table = i table i alone, the others'
// references 0; the driven table's reference is the same signal either way.
TEST(CarCommands, ExciteDrivesEveryTableOrTheChosenOne) {
    const std::string dir = tempPath("car_excite");
    fs::remove_all(dir);
    const std::string args = "excite --specimen car --tables 2 --engine reference --excite.duration 1 --out ";
    std::string err;
    ASSERT_EQ(runVrths(args + dir + "/all", &err), 0) << err;
    ASSERT_EQ(runVrths(args + dir + "/two --excite.table 2", &err), 0) << err;
    const TimeSeries all = TimeSeries::readCsv(dir + "/all/timeseries.csv");
    const TimeSeries two = TimeSeries::readCsv(dir + "/two/timeseries.csv");
    const auto x1 = all.get("x_ref_1");
    EXPECT_GT(*std::max_element(x1.begin(), x1.end()), 1e-3);  // the 2 mm excitation
    EXPECT_EQ(all.get("x_ref_2"), x1);
    EXPECT_EQ(two.get("x_ref_2"), x1);
    for (double x : two.get("x_ref_1")) ASSERT_EQ(x, 0.0);
    EXPECT_GT(maxAbsColumn(two, "x_table_1"), 0.0);  // moved through the car alone
    const std::string metrics = slurp(dir + "/two/metrics.json");
    EXPECT_EQ(jsonRaw(metrics, "reference"), "excite:chirp") << metrics;
    EXPECT_EQ(jsonRaw(metrics, "worst_table"), "2") << metrics;
    fs::remove_all(dir);
}

TEST(UnreadKeys, ASweepsCasesMayLeaveAStudysKeyUnreadInProcessAndIsolated) {
    const std::string dir = tempPath("unread_sweep");
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string study = dir + "/study.ini";
    writeFile(study,
              "[base]\nengine = reference\nchirp.duration = 2\ntables = 2\n[axes]\nspecimen = quarter,car\n"
              "[sweep]\nmode = grid\ncommand = chirp\n");
    for (const std::string isolate : {"", " --isolate"}) {
        SCOPED_TRACE(isolate);
        const std::string out = dir + "/out" + (isolate.empty() ? "" : "_isolated");
        std::string err;
        EXPECT_EQ(runVrths("sweep --study " + study + isolate + " --workers 1 --out " + out, &err), 0) << err;
        const std::string results = slurp(out + "/results.csv");
        EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 3)
            << results;  // the header and two ok cases
        EXPECT_EQ(results.find("bad-input"), std::string::npos) << results;
    }
    fs::remove_all(dir);
}
