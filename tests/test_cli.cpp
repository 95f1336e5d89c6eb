// The vrths binary as users run it: outputs, reproducibility from config.ini,
// and bad input (exit 2, one line naming key and value, nothing written).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "TestSupport.h"
#include "models/TimeSeries.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

TEST(Cli, ChirpWritesOutputsAndBothEnginesGiveTheSameTable) {
    const std::string a = tempPath("chirp_simbody"), b = tempPath("chirp_reference");
    const std::string common = " --controller none --specimen on --sensors.noise off";
    ASSERT_EQ(runVrths("chirp" + common + " --out " + a), 0);
    ASSERT_EQ(runVrths("chirp" + common + " --engine reference --out " + b), 0);
    for (const auto& dir : {a, b})
        for (const char* f : {"timeseries.csv", "metrics.json", "config.ini"})
            EXPECT_TRUE(fs::exists(dir + "/" + f)) << dir << "/" << f;
    const TimeSeries ta = TimeSeries::readCsv(a + "/timeseries.csv");
    const TimeSeries tb = TimeSeries::readCsv(b + "/timeseries.csv");
    for (const char* col : {"t", "x_ref", "x_table", "v_table", "a_table", "p_load", "u_cmd", "F_actuator",
                            "x_bogie", "x_carbody", "a_bogie", "a_carbody"})
        EXPECT_GE(ta.column(col), 0) << col;
    ASSERT_EQ(ta.rows(), 20001u);
    ASSERT_EQ(tb.rows(), 20001u);
    const auto xa = ta.get("x_table"), xb = tb.get("x_table");
    EXPECT_LT(maxAbsDiff(xa, xb), 1e-5 * peakOf(xb));
    std::ifstream m(a + "/metrics.json");
    const std::string json((std::istreambuf_iterator<char>(m)), std::istreambuf_iterator<char>());
    for (const char* key :
         {"\"J1_delay_ms\"", "\"J2_nrms_percent\"", "\"J3_peak_percent\"", "\"valve_saturation_count\"",
          "\"integrator_steps\"", "\"wall_time_s\"", "\"status\": \"ok\""})
        EXPECT_NE(json.find(key), std::string::npos) << key;
    fs::remove_all(b);

    // config.ini reproduces the run exactly (same engine, same numbers).
    const std::string c = tempPath("chirp_again");
    ASSERT_EQ(runVrths("chirp --config " + a + "/config.ini --out " + c), 0);
    const TimeSeries tc = TimeSeries::readCsv(c + "/timeseries.csv");
    EXPECT_EQ(tc.get("x_table"), xa);
    fs::remove_all(a);
    fs::remove_all(c);
}

TEST(Cli, BadInputExitsTwoWritesNothing) {
    const std::vector<std::string> bad{
        "chirp --table.bogus 1",
        "chirp --table.kp x",
        "chirp --table.platen_mass 0",
        "chirp --table.piston_area -3",
        "chirp --table.volume 0",
        "chirp --table.bulk_modulus 0",
        "chirp --table.supply_pressure -1",
        "chirp --control.rate_hz 0",
        "chirp --chirp.duration 0",
        "chirp --chirp.f0 3 --chirp.f1 2",
        "chirp --vehicle.masses 1,2,3",
        "chirp --vehicle.masses ''",
        "chirp --controller nosuch",
        "nosuchcommand",
        "chirp --vehicle.masses 514,0",
        "seismic --seismic.actuator bogus",
        "seismic --specimen quarter",
        "seismic --seismic.converter_step -1",
        "seismic --seismic.force difference",
        "seismic --chirp.duration 2",
        "seismic --record nosuch",
        "seismic --partition 5",
        "seismic --record kobe --seismic.record kobe",
        "chirp --record kobe",
    };
    for (const auto& args : bad) {
        const std::string dir = tempPath("bad");
        std::string err;
        EXPECT_EQ(runVrths(args + " --out " + dir, &err), 2) << args;
        EXPECT_FALSE(fs::exists(dir)) << args;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": " << err;
        EXPECT_EQ(err.rfind("vrths: ", 0), 0u) << err;
    }
}

TEST(Cli, ConfigPrintsEveryKeyWithUnit) {
    std::string out;
    ASSERT_EQ(runVrths("config --table.kp 0.3", nullptr, &out), 0);
    EXPECT_NE(out.find("[table]"), std::string::npos);
    EXPECT_NE(out.find("kp = 0.3"), std::string::npos);
    EXPECT_NE(out.find("supply_pressure = 2.7e7"), std::string::npos);
    EXPECT_NE(out.find("[Pa]"), std::string::npos);
    for (const auto& spec : parameterSpecs()) {
        const auto dot = spec.key.find('.');
        const std::string name = dot == std::string::npos ? spec.key : spec.key.substr(dot + 1);
        EXPECT_NE(out.find("\n" + name + " = "), std::string::npos) << spec.key;
    }
    std::string help;
    ASSERT_EQ(runVrths("chirp --help", nullptr, &help), 0);
    EXPECT_NE(help.find("--table.supply_pressure"), std::string::npos);
}

TEST(Cli, RunCommandsRenderRightAfterTheRun) {
    const std::string dir = tempPath("render_after");
    ASSERT_EQ(
        runVrths("chirp --engine reference --chirp.duration 1 --render --fps 10 --size 160x90 --out " + dir),
        0);
    size_t frames = 0;
    for (const auto& e : fs::directory_iterator(dir + "/frames")) frames += e.path().extension() == ".png";
    EXPECT_EQ(frames, 11u);  // 1 s at 10 fps, first at t = 0
    fs::remove_all(dir);
    // A bad render option is bad input of the run command: nothing written.
    std::string err;
    EXPECT_EQ(runVrths("chirp --engine reference --render --size 12x --out " + dir, &err), 2);
    EXPECT_FALSE(fs::exists(dir));
    EXPECT_NE(err.find("12x"), std::string::npos) << err;
}
