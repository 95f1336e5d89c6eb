// The one-line summaries of the run commands show the figure the command is
// for, each the value metrics.json holds, formatted as printed
// (tests/SummarySupport.h): `vbi --compare-standard` the wheel set's error
// against the standard model (the car's worst table's, and which); a car
// chirp on one table the other tables' peak ratios (the coupling); a step
// its rise time, overshoot, settling time and steady-state error instead of
// J2 and J3; `realtime = on` the overruns and the wake-up lateness. The
// link's (serve, vbi --link): tests/test_link.cpp. Short runs on the
// reference engine.
#include <gtest/gtest.h>

#include <filesystem>

#include "SummarySupport.h"
#include "TestSupport.h"
#include "models/Json.h"
#include "models/Text.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

struct Printed {
    std::string line;  // the summary (stdout, trimmed)
    nlohmann::ordered_json metrics;
};

/// Runs `vrths ARGS --out DIR` (exit 0 expected); its summary and metrics.json.
Printed run(const std::string& args, const std::string& name) {
    const std::string dir =
        (fs::temp_directory_path() / ("vrths_summaries_" + std::to_string(::getpid()) + "_" + name)).string();
    fs::remove_all(dir);
    std::string out, err;
    const int status = runVrths(args + " --out " + dir, &err, &out);
    EXPECT_EQ(status, 0) << args << "\n" << err;
    Printed p;
    p.line = trim(out);
    if (status == 0) p.metrics = readJsonFile(dir + "/metrics.json");
    fs::remove_all(dir);
    return p;
}

/// run() of `command` with the car on four tables and `args`.
Printed runCar(const std::string& command, const std::string& args, const std::string& name) {
    return run(command + " --specimen car --tables 4 " + args, name);
}

#define EXPECT_PRINTS(printed, text) EXPECT_NE((printed).line.find(text), std::string::npos) << (printed).line

std::string percent2(const nlohmann::ordered_json& v) { return fixedDigits(v.get<double>(), 2) + " %"; }

/// The step's figures as a summary prints them: rise [ms], overshoot [%], settling [s], e_ss [um].
std::string stepFigures(const nlohmann::ordered_json& step) {
    return "rise " + fixedDigits(1e3 * step.at("rise_time_s").get<double>(), 1) + " ms, overshoot " +
           percent2(step.at("overshoot_percent")) + ", settling " +
           fixedDigits(step.at("settling_time_s").get<double>(), 3) + " s, steady-state error " +
           fixedDigits(1e6 * step.at("steady_state_error_m").get<double>(), 2) + " um";
}

}  // namespace

TEST(Summaries, VbiCompareStandardPrintsTheWheelSetsErrorAgainstTheStandardModel) {
    const Printed p = run("vbi --controller drc --engine reference --compare-standard", "vbi");
    const auto& s = p.metrics.at("standard");
    EXPECT_PRINTS(p, ", wheel set vs standard: NRMS " + percent2(s.at("wheelset_nrms_error_percent")) +
                         ", peak " + percent2(s.at("wheelset_peak_error_percent")));
    // Without the comparison there is nothing to print.
    const Printed plain = run("vbi --controller drc --engine reference", "vbi_plain");
    EXPECT_EQ(plain.line.find("standard"), std::string::npos) << plain.line;
}

TEST(Summaries, ACarsVbiCompareStandardPrintsItsWorstTableAndWhichTable) {
    const Printed p =
        runCar("vbi", "--table.scale 2 --controller drc --engine reference --compare-standard", "car_vbi");
    const auto& s = p.metrics.at("standard");
    const long worst = s.at("worst_table").get<long>();
    const auto& table = s.at("tables").at(size_t(worst - 1));
    EXPECT_EQ(table.at("table").get<long>(), worst);
    EXPECT_PRINTS(p, ", wheel sets vs standard: worst table " + std::to_string(worst) + " NRMS " +
                         percent2(table.at("wheelset_nrms_error_percent")) + ", peak " +
                         percent2(table.at("wheelset_peak_error_percent")));
}

TEST(Summaries, ACarChirpOnOneTablePrintsTheOtherTablesPeakRatios) {
    const Printed p = runCar(
        "chirp", "--table.scale 1 --chirp.table 1 --controller drc --engine reference --chirp.duration 5",
        "car_coupling");
    EXPECT_PRINTS(p, "J2 " + percent2(p.metrics.at("J2_nrms_percent")));  // table 1's tracking stays
    std::string coupling = ", coupling (peak against table 1's):";
    const auto& tables = p.metrics.at("coupling").at("tables");
    ASSERT_EQ(tables.size(), 3u);
    for (const auto& t : tables)
        coupling += " table " + std::to_string(t.at("table").get<long>()) + " " +
                    threeSignificant(100 * t.at("peak_ratio").get<double>()) + " %,";
    coupling.pop_back();
    EXPECT_PRINTS(p, coupling);
}

TEST(Summaries, AStepPrintsItsRiseOvershootSettlingAndSteadyStateErrorNotJ2AndJ3) {
    const Printed p =
        run("chirp --controller drc --engine reference --chirp.signal step --chirp.amplitude 0.001 "
            "--chirp.duration 2",
            "step");
    const auto& step = p.metrics.at("step");
    EXPECT_PRINTS(p, "chirp drc/reference: step 1 mm: " + stepFigures(step) + ", ");
    EXPECT_EQ(p.line.find("J2"), std::string::npos) << p.line;
    EXPECT_EQ(p.line.find("J3"), std::string::npos) << p.line;
    EXPECT_TRUE(p.metrics.contains("J2_nrms_percent"));  // metrics.json keeps them
    // A step that moved the table: finite figures, the overshoot of a real loop.
    EXPECT_GT(step.at("rise_time_s").get<double>(), 0);
    EXPECT_GE(step.at("overshoot_percent").get<double>(), 0);
    EXPECT_GT(step.at("settling_time_s").get<double>(), step.at("rise_time_s").get<double>());
}

TEST(Summaries, ACarsStepOnOneTablePrintsItsStepFiguresAndTheOtherTablesPeaks) {
    const Printed p =
        runCar("chirp",
               "--table.scale 1 --chirp.table 1 --controller drc --engine reference --chirp.signal step "
               "--chirp.amplitude 0.001 --sensors.noise off --chirp.duration 2",
               "car_step");
    EXPECT_PRINTS(p, "chirp drc/reference: step 1 mm on table 1: " + stepFigures(p.metrics.at("step")));
    EXPECT_EQ(p.line.find("J2"), std::string::npos) << p.line;
    std::string coupling = ", coupling (peak against the step):";
    for (const auto& t : p.metrics.at("coupling").at("tables"))
        coupling += " table " + std::to_string(t.at("table").get<long>()) + " " +
                    threeSignificant(100 * t.at("peak_ratio").get<double>()) + " % at " +
                    fixedDigits(t.at("peak_time_s").get<double>(), 3) + " s,";
    coupling.pop_back();
    EXPECT_PRINTS(p, coupling);
}

TEST(Summaries, APacedRunPrintsItsOverrunsAndLateness) {
    const Printed p = run("chirp --engine reference --chirp.duration 0.2 --realtime on", "paced");
    const auto& rt = p.metrics.at("realtime");
    const auto& late = rt.at("wake_lateness_s");
    EXPECT_PRINTS(p, ", paced: " + std::to_string(rt.at("overruns").get<long>()) + " overruns, " +
                         std::to_string(rt.at("missed_samples").get<long>()) +
                         " missed, wake-up lateness p50 " +
                         threeSignificant(1e6 * late.at("p50").get<double>()) + " us, p99 " +
                         threeSignificant(1e6 * late.at("p99").get<double>()) + " us");
    const Printed free = run("chirp --engine reference --chirp.duration 0.2", "free_running");
    EXPECT_EQ(free.line.find(", paced:"), std::string::npos) << free.line;
}
