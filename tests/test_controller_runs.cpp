// Every controller on both engines, the design printout, plug-ins and the
// drc filter warning, as users run them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "SafetySupport.h"
#include "TestSupport.h"
#include "apps/runs/AllParameters.h"
#include "controllers/Plugin.h"
#include "controllers/plugin/vrths_plugin.h"
#include "models/TimeSeries.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {
const std::string kPlugin = VRTHS_PLUGIN;

TimeSeries runClosedLoop(const std::string& controller, const std::string& engine, double duration) {
    declareAllParameters();
    Config cfg;
    cfg.set("engine", engine);
    cfg.set("sensors.noise", "off");
    const PlantParams plant = PlantParams::fromConfig(cfg);
    const ChirpParams chirp = ChirpParams::fromConfig(cfg);
    const ControllerContext ctx = controllerContext(controller, cfg, 1e-3);
    auto c = ControllerRegistry::instance().create(controller, ctx);
    TimeFunctionReference ref([&chirp](double t) { return chirp.at(t); });
    SampledLoop loop(*c, ref, SensorParams::fromConfig(cfg), 1, plant.vehicle.massNames());
    const EngineStats stats =
        runEngine(EngineParams::fromConfig(cfg), plant, loop, std::lround(duration * 1000));
    EXPECT_EQ(stats.status, RunStatus::Ok) << stats.message;
    return loop.series();
}
}  // namespace

// The closed loops feed measured signals back, so the engines' tiny
// integration differences could grow: they must not. Simbody RK-Merson at
// accuracy 1e-7 vs RK4 with 10 substeps; asserted 1e-5 of the peak over the
// full 20 s chirp with the specimen.
TEST(ControllerRuns, EnginesAgreeInClosedLoopForEveryController) {
    for (const char* c : {"outer", "drc", "dob"}) {
        const TimeSeries a = runClosedLoop(c, "simbody", 20.0), b = runClosedLoop(c, "reference", 20.0);
        const auto xa = a.get("x_table"), xb = b.get("x_table");
        ASSERT_EQ(xa.size(), xb.size());
        EXPECT_GT(peakOf(xb), 4e-3) << c;
        EXPECT_LT(maxAbsDiff(xa, xb), 1e-5 * peakOf(xb)) << c;
    }
}

TEST(ControllerRuns, DesignPrintsTheRequiredFields) {
    std::string out;
    ASSERT_EQ(runVrths("design --controller drc", nullptr, &out), 0);
    for (const char* key :
         {"\"Ts\"", "\"Phi\"", "\"Gamma\"", "\"Kf\"", "\"K0\"", "\"kalman_gain\"", "\"closed_loop_poles_z\"",
          "\"closed_loop_poles_s\"", "\"numerator_zinv\"", "\"denominator_zinv\"", "\"margins\"",
          "\"gain_db\"", "\"phase_deg\"", "\"delay_ms\"", "\"sensitivity_peak_db\"", "\"command_noise_rms\""})
        EXPECT_NE(out.find(key), std::string::npos) << key;
    // The s-plane poles come back as requested (z = exp(p Ts) round trip).
    EXPECT_NE(out.find("[-222.144, 222.144]"), std::string::npos) << out.substr(0, 800);
    std::string err;
    EXPECT_EQ(runVrths("design --controller drc --outer.poles 1,2", &err), 2);
    EXPECT_NE(err.find("outer.poles"), std::string::npos) << err;
}

TEST(ControllerRuns, ControllersListIncludesPlugins) {
    std::string out;
    ASSERT_EQ(runVrths("controllers", nullptr, &out), 0);
    out = "\n" + out;
    for (const char* c : {"none", "outer", "drc", "dob", "standard"})
        EXPECT_NE(out.find(std::string("\n") + c + " "), std::string::npos) << c << "\n" << out;
    EXPECT_EQ(out.find("extrap"), std::string::npos);
    ASSERT_EQ(runVrths("controllers --plugin " + kPlugin, nullptr, &out), 0);
    EXPECT_NE(out.find("extrap"), std::string::npos) << out;
    std::string err;
    EXPECT_EQ(runVrths("controllers --plugin /nonexistent/libnothing.so", &err), 2);
    EXPECT_NE(err.find("/nonexistent/libnothing.so"), std::string::npos);
}

TEST(ControllerRuns, PluginCompensatorReducesTheDelayOfDrc) {
    const std::string a = tempPath("drc"), b = tempPath("extrap");
    ASSERT_EQ(runVrths("chirp --engine reference --controller drc --out " + a), 0);
    ASSERT_EQ(runVrths("chirp --engine reference --plugin " + kPlugin + " --controller extrap --out " + b),
              0);
    auto j1 = [](const std::string& dir) {
        std::ifstream in(dir + "/metrics.json");
        const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const auto p = s.find("\"J1_delay_ms\": ");
        return std::stod(s.substr(p + 15));
    };
    EXPECT_GT(j1(a), 2.0);                    // drc alone lags a few ms
    EXPECT_LT(std::abs(j1(b)), 0.5 * j1(a));  // the extrapolation removes most of it
    // The run's config.ini says which plug-in it needs.
    std::ifstream ini(b + "/config.ini");
    std::string first;
    std::getline(ini, first);
    EXPECT_NE(first.find("--plugin " + kPlugin), std::string::npos) << first;
    fs::remove_all(a);
    fs::remove_all(b);
}

TEST(ControllerRuns, DrcWarnsWhenTheChirpViolatesTheFilterCondition) {
    // T = 2 ms holds T < 1/(5 w_r) up to 15.9 Hz.
    const std::string dir = tempPath("warn");
    std::string err;
    ASSERT_EQ(
        runVrths("chirp --engine reference --controller drc --chirp.duration 1 --chirp.f1 20 --out " + dir,
                 &err),
        0);
    EXPECT_NE(err.find("warning"), std::string::npos) << err;
    EXPECT_NE(err.find("drc.filter_time_constant"), std::string::npos) << err;
    ASSERT_EQ(runVrths("chirp --engine reference --controller drc --chirp.duration 1 --out " + dir, &err), 0);
    EXPECT_EQ(err.find("warning"), std::string::npos) << err;
    fs::remove_all(dir);
}

TEST(ControllerRuns, ChirpMetricsCarryTheFrequencyDomainIndex) {
    const std::string dir = tempPath("fei");
    ASSERT_EQ(runVrths("chirp --engine reference --controller outer --out " + dir), 0);
    std::ifstream in(dir + "/metrics.json");
    const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const char* key :
         {"\"FEI\"", "\"amplitude\"", "\"phase_deg\"", "\"delay_ms\"", "\"tracking_indicator_m2\""})
        EXPECT_NE(s.find(key), std::string::npos) << key;
    fs::remove_all(dir);
}

// --- the plug-ins' C ABI (controllers/plugin/vrths_plugin.h) --------------------

namespace {

/// The stderr of a command that must exit 2, and that it wrote one line and no run directory.
std::string refusal(const std::string& args, const std::string& out) {
    std::string err;
    EXPECT_EQ(runVrths(args, &err), 2) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(fs::exists(out)) << args;
    return err;
}

}  // namespace

TEST(PluginAbi, AnotherAbiVersionIsRefusedNamingBoth) {
    const std::string out = tempPath("abi_next");
    const std::string err =
        refusal(std::string("chirp --plugin ") + ABI_NEXT_PLUGIN + " --controller c-abi --out " + out, out);
    EXPECT_NE(err.find(std::string("--plugin ") + ABI_NEXT_PLUGIN + ": ABI version " +
                       std::to_string(VRTHS_PLUGIN_ABI_VERSION + 1) + ", this vrths speaks " +
                       std::to_string(VRTHS_PLUGIN_ABI_VERSION)),
              std::string::npos)
        << err;
}

TEST(PluginAbi, TableSmallerThanTheHostNeedsIsRefused) {
    const std::string out = tempPath("abi_small");
    const std::string err =
        refusal(std::string("chirp --plugin ") + ABI_SMALL_PLUGIN + " --controller c-abi --out " + out, out);
    EXPECT_NE(err.find(std::string("--plugin ") + ABI_SMALL_PLUGIN + ": its table is " +
                       std::to_string(offsetof(vrths_plugin, update)) + " bytes, this vrths needs at least " +
                       std::to_string(sizeof(vrths_plugin))),
              std::string::npos)
        << err;
}

TEST(PluginAbi, PluginInCRunsAndItsErrorCodeStopsTheRun) {
    const std::string plugin = std::string("--plugin ") + ABI_PLUGIN + " ";
    const std::string a = tempPath("abi_c"), b = tempPath("abi_none");
    const std::string run = "chirp --engine reference --chirp.duration 0.3 --out ";
    std::string err;
    // u = x_ref: the run of `none`, its signal an extra column.
    ASSERT_EQ(runVrths(run + a + " " + plugin + "--controller c-abi", &err), 0) << err;
    ASSERT_EQ(runVrths(run + b + " --controller none", &err), 0) << err;
    const TimeSeries c = TimeSeries::readCsv(a + "/timeseries.csv"),
                     none = TimeSeries::readCsv(b + "/timeseries.csv");
    EXPECT_EQ(c.get("u_cmd"), none.get("u_cmd"));
    EXPECT_EQ(c.get("x_table"), none.get("x_table"));
    const std::vector<double> samples = c.get("c_abi_samples");
    ASSERT_FALSE(samples.empty());
    EXPECT_EQ(samples.front(), 1.0);
    EXPECT_EQ(samples.back(), double(samples.size()));
    // An error code from update: the loop holds the command and stops (controller.error, exit 3).
    EXPECT_EQ(runVrths(run + a + " " + plugin + "--controller c-abi --cabi.fail_after 50", &err), 3) << err;
    const std::string metrics = slurp(a + "/metrics.json");
    EXPECT_EQ(jsonRaw(metrics, "limit"), "controller.error") << metrics;
    EXPECT_NE(err.find("c-abi: update failed on purpose at sample 50"), std::string::npos) << err;
    EXPECT_EQ(TimeSeries::readCsv(a + "/timeseries.csv").get("u_cmd").size(), 51u);
    // Specimen knowledge through the host's key functions is refused as for a built-in.
    EXPECT_EQ(runVrths(run + a + " " + plugin + "--controller c-abi --cabi.read_key vehicle.masses", &err),
              2);
    EXPECT_NE(err.find("specimen knowledge"), std::string::npos) << err;
    fs::remove_all(a);
    fs::remove_all(b);
}

TEST(PluginAbi, ExtrapolationPluginGivesItsReadmeRow) {
    // README's Fig. 6 row of `extrap` (the default chirp, Simbody engine):
    // J1 0.34 ms, J2 1.61 %, J3 4.45 % to their printed digits.
    const std::string out = tempPath("extrap_row");
    std::string err;
    ASSERT_EQ(runVrths("chirp --plugin " + kPlugin + " --controller extrap --out " + out, &err), 0) << err;
    const std::string metrics = slurp(out + "/metrics.json");
    const auto printed = [&metrics](const char* key) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.2f", jsonNumber(metrics, key));
        return std::string(buf);
    };
    EXPECT_EQ(printed("J1_delay_ms"), "0.34") << metrics;
    EXPECT_EQ(printed("J2_nrms_percent"), "1.61") << metrics;
    EXPECT_EQ(printed("J3_peak_percent"), "4.45") << metrics;
    // Its own signal and the inner drc's, through the host's inner-controller functions.
    const TimeSeries ts = TimeSeries::readCsv(out + "/timeseries.csv");
    EXPECT_FALSE(ts.get("x_ref_compensated").empty());
    EXPECT_FALSE(ts.get("u_r").empty());
    fs::remove_all(out);
}

namespace {
vrths_status noCreate(const vrths_context*, void**, char*, uint32_t) { return VRTHS_FAILED; }
void noDestroy(void*) {}
vrths_status noUpdate(void*, double, const vrths_measurement*, double*, char*, uint32_t) {
    return VRTHS_FAILED;
}
}  // namespace

TEST(PluginAbi, TableIsReadIntoTheRegistrationOfABuiltIn) {
    declareAllParameters();
    const char* const choices[] = {"a", "b"};
    const vrths_param params[] = {
        {"tbl.gain", VRTHS_PARAM_REAL, "1.50", "-", "gain", VRTHS_CHECK_POSITIVE, nullptr, 0},
        {"tbl.list", VRTHS_PARAM_REAL_LIST, "1e-5,2.0", "m", "list", VRTHS_CHECK_NONE, nullptr, 0},
        {"tbl.mode", VRTHS_PARAM_CHOICE, "b", "-", "mode", VRTHS_CHECK_NONE, choices, 2},
    };
    const vrths_tunable tunables[] = {
        {"tbl.gain", "-", "gain", VRTHS_TUNE_LOG, 0.1, 10, 0},
        {"outer.poles.pair_hz", "Hz", "pair", VRTHS_TUNE_LOG, 5, 200, 0.125},
    };
    vrths_plugin t{};
    t.abi_version = VRTHS_PLUGIN_ABI_VERSION;
    t.struct_size = sizeof t;
    t.name = "tbl";
    t.description = "a table";
    t.params = params;
    t.n_params = 3;
    t.tunables = tunables;
    t.n_tunables = 2;
    t.uses_specimen = 1;
    t.create = noCreate;
    t.destroy = noDestroy;
    t.update = noUpdate;
    const ControllerInfo info = pluginControllerInfo(&t, "x.so");
    validateControllerInfo(info);
    EXPECT_EQ(info.name, "tbl");
    EXPECT_TRUE(info.usesSpecimen);
    ASSERT_EQ(info.parameters.size(), 3u);
    EXPECT_EQ(info.parameters[0].defaultValue, "1.5");  // the exact format, as `vrths config` prints
    EXPECT_EQ(info.parameters[1].defaultValue, "1e-5,2");
    EXPECT_EQ(info.parameters[2].choices, (std::vector<std::string>{"a", "b"}));
    ASSERT_EQ(info.tunables.size(), 2u);
    // A key's tunable and a pole list's coordinate read and write the configuration.
    Config cfg;
    cfg.set("outer.poles", "-100+100j,-100-100j,-300");
    ASSERT_TRUE(info.tunables[1].get && info.tunables[1].set);
    EXPECT_NEAR(info.tunables[1].get(cfg), std::sqrt(2.0) * 100 / (2 * M_PI), 1e-9);
    info.tunables[1].set(cfg, 40);
    EXPECT_NEAR(info.tunables[1].get(cfg), 40, 1e-9);
    ASSERT_TRUE(info.tunables[0].get && info.tunables[0].set);
    // The table's own refusals: no update; parameters counted but not there.
    vrths_plugin bad = t;
    bad.update = nullptr;
    EXPECT_NE(
        configErrorOf([&] { pluginControllerInfo(&bad, "x.so"); }).find("lacks create, destroy or update"),
        std::string::npos);
    bad = t;
    bad.params = nullptr;
    EXPECT_NE(configErrorOf([&] { pluginControllerInfo(&bad, "x.so"); }).find("does not point to"),
              std::string::npos);
    // A table larger than this host's (a newer header of the same version) is read up to what it knows.
    struct Larger {
        vrths_plugin known;
        double appended;
    } larger{t, 1.0};
    larger.known.struct_size = sizeof larger;
    EXPECT_EQ(pluginControllerInfo(&larger.known, "x.so").name, "tbl");
}
