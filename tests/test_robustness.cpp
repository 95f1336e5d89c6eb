// `vrths robustness`: the plant is perturbed, the controller keeps
// its nominal design; the outputs hold one row per draw and the
// distribution of J1-J3.
#include <gtest/gtest.h>

#include "SafetySupport.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

std::vector<std::vector<std::string>> readRows(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::vector<std::string>> rows;
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, ',')) cells.push_back(c);
        if (!line.empty() && line.back() == ',') cells.push_back("");
        rows.push_back(cells);
    }
    return rows;
}

size_t indexOf(const std::vector<std::string>& header, const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return size_t(it - header.begin());
}

}  // namespace

TEST(Robustness, DrawsStayWithinTheSpreadsAndTheTableIsWritten) {
    const std::string dir = tempPath("robust");
    std::string out, err;
    ASSERT_EQ(runVrths("robustness --controller outer --samples 6 --out " + dir, &err, &out), 0) << err;
    for (const char* f : {"robustness.csv", "robustness.json", "config.ini"})
        EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
    for (const char* line :
         {"J1 delay [ms]", "J2 NRMS error [%]", "J3 peak error [%]", "interlock trips: 0 of 6"})
        EXPECT_NE(out.find(line), std::string::npos) << line << "\n" << out;
    const auto rows = readRows(dir + "/robustness.csv");
    ASSERT_EQ(rows.size(), 7u);
    const auto& h = rows[0];
    const std::vector<std::pair<std::string, std::pair<double, double>>> params{
        {"bulk_modulus", {7.8e8, 0.2}},     {"platen_mass", {578.57, 0.1}}, {"leakage", {2.87e-10, 0.5}},
        {"valve_gain", {0.0024, 0.2}},      {"wheel_mass", {633.5, 0.1}},   {"mass_carbody", {4223.25, 0.1}},
        {"stiffness_bogie", {886000, 0.2}}, {"damping_bogie", {10000, 0.0}}};
    std::set<std::string> distinct;
    for (size_t r = 1; r < rows.size(); ++r) {
        EXPECT_EQ(rows[r][indexOf(h, "status")], "ok");
        for (const auto& p : params) {
            const double v = std::stod(rows[r][indexOf(h, p.first)]), nominal = p.second.first;
            EXPECT_LE(std::abs(v / nominal - 1), p.second.second + 1e-9) << p.first << " row " << r;
        }
        distinct.insert(rows[r][indexOf(h, "J2_nrms_percent")]);
    }
    EXPECT_EQ(distinct.size(), 6u);  // every draw is a different plant
    const std::string json = slurp(dir + "/robustness.json");
    EXPECT_EQ(jsonRaw(json, "status"), "ok");
    EXPECT_EQ(jsonRaw(json, "engine"), "reference");  // the default for robustness
    EXPECT_EQ(long(jsonNumber(json, "samples")), 6);
    EXPECT_EQ(long(jsonNumber(json, "interlock_trips")), 0);
    for (const char* k : {"\"median\"", "\"p95\"", "\"worst\"", "\"nominal\"", "\"spreads\""})
        EXPECT_NE(json.find(k), std::string::npos) << k;
    // The same seed draws the same plants.
    const std::string again = tempPath("robust_again");
    ASSERT_EQ(runVrths("robustness --controller outer --samples 6 --out " + again), 0);
    EXPECT_EQ(slurp(again + "/robustness.csv"), slurp(dir + "/robustness.csv"));
    fs::remove_all(dir);
    fs::remove_all(again);
}

TEST(Robustness, TheControllerKeepsItsNominalDesign) {
    // drc's only design input from the table parameters is the platen mass
    // (model.platen_mass = 0 means table.platen_mass). Perturb the platen
    // mass alone: draw 1 must equal a chirp run on that plant with the
    // design pinned to the nominal 578.57 kg, not one designed for the draw.
    const std::string spreads =
        " --spread.bulk_modulus 0 --spread.leakage 0 --spread.valve_gain 0 --spread.vehicle_masses 0"
        " --spread.vehicle_stiffnesses 0 --spread.vehicle_dampings 0 --spread.platen_mass 0.3";
    const std::string dir = tempPath("robust_nominal");
    ASSERT_EQ(runVrths("robustness --controller drc --samples 1" + spreads + " --out " + dir), 0);
    const auto rows = readRows(dir + "/robustness.csv");
    ASSERT_EQ(rows.size(), 2u);
    const std::string mass = rows[1][indexOf(rows[0], "platen_mass")];
    const double J2 = std::stod(rows[1][indexOf(rows[0], "J2_nrms_percent")]);
    EXPECT_GT(std::abs(std::stod(mass) / 578.57 - 1), 0.01);  // really perturbed
    const std::string pinned = tempPath("pinned"), redesigned = tempPath("redesigned");
    const std::string chirp = "chirp --engine reference --controller drc --table.platen_mass " + mass;
    ASSERT_EQ(runVrths(chirp + " --model.platen_mass 578.57 --out " + pinned), 0);
    ASSERT_EQ(runVrths(chirp + " --out " + redesigned), 0);
    EXPECT_NEAR(jsonNumber(slurp(pinned + "/metrics.json"), "J2_nrms_percent"), J2, 1e-7 * J2);
    EXPECT_GT(std::abs(jsonNumber(slurp(redesigned + "/metrics.json"), "J2_nrms_percent") - J2), 1e-6 * J2);
    for (const auto& d : {dir, pinned, redesigned}) fs::remove_all(d);
}

TEST(Robustness, ZeroSpreadsReproduceTheNominalRunAndTheVbiCaseReportsWheelSetErrors) {
    const std::string zero =
        " --spread.bulk_modulus 0 --spread.platen_mass 0 --spread.leakage 0 --spread.valve_gain 0"
        " --spread.vehicle_masses 0 --spread.vehicle_stiffnesses 0 --spread.vehicle_dampings 0";
    const std::string dir = tempPath("robust_vbi");
    std::string out, err;
    ASSERT_EQ(
        runVrths("robustness --controller drc --case vbi --samples 2" + zero + " --out " + dir, &err, &out),
        0)
        << err;
    EXPECT_NE(out.find("wheel set NRMS [%]"), std::string::npos) << out;
    const std::string json = slurp(dir + "/robustness.json");
    const auto rows = readRows(dir + "/robustness.csv");
    ASSERT_EQ(rows.size(), 3u);
    const size_t wn = indexOf(rows[0], "wheelset_nrms_error_percent");
    EXPECT_EQ(rows[1][wn], rows[2][wn]);
    // The vbi run with --compare-standard on the nominal plant gives the same number.
    const std::string single = tempPath("vbi_single");
    ASSERT_EQ(runVrths("vbi --engine reference --controller drc --compare-standard --out " + single), 0);
    const double expected = jsonNumber(slurp(single + "/metrics.json"), "wheelset_nrms_error_percent");
    EXPECT_NEAR(std::stod(rows[1][wn]), expected, 1e-8 * expected);
    EXPECT_NEAR(jsonNumber(json.substr(json.find("\"nominal\"")), "wheelset_nrms_error_percent"), expected,
                1e-8 * expected);
    fs::remove_all(dir);
    fs::remove_all(single);
}
