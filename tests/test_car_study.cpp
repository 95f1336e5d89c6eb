// The car's study (issue 24, studies/car.ini): the study file expands to the
// cases the issue names, each table sized to its load through [linked]; a
// [linked] key is refused when it does not follow a listed axis one value
// per value; the per-table figure puts each table's error where the hand
// count of places says; a one-case sweep of the car reports, at the top of
// results.csv, the worst of its tables' errors (the per-table columns read
// back), and `vrths plot --run` draws its figure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "SweepSupport.h"
#include "TestSupport.h"
#include "apps/reports/CarStudy.h"
#include "apps/runs/Study.h"
#include "apps/runs/Sweep.h"
#include "models/Config.h"
#include "models/Json.h"
#include "models/Numbers.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

std::string valueOf(const Study& s, size_t c, const std::string& key) {
    for (const auto& [k, v] : s.caseValues(c))
        if (k == key) return v;
    return "";
}

}  // namespace

TEST(CarStudy, StudyFileExpandsToTheIssuesCases) {
    const Study s = readStudy((sourceDir() / "studies/car.ini").string());
    // 2 tracks x 2 speeds x 3 table counts x 5 controllers, the first axis slowest.
    ASSERT_EQ(s.cases.size(), 2u * 2u * 3u * 5u);
    EXPECT_EQ(s.command, CaseCommand::Vbi);
    EXPECT_TRUE(s.compareStandard);
    EXPECT_EQ(s.cases.front(), (std::vector<std::string>{"none", "250", "1", "none"}));
    EXPECT_EQ(s.cases[7], (std::vector<std::string>{"none", "250", "2", "drc"}));
    EXPECT_EQ(s.cases.back(), (std::vector<std::string>{"german-low", "350", "4", "drc-preview"}));
    // Table Tab. 2's times 2 per wheel set on its platen: 8, 4, 2 on 1, 2, 4 tables.
    for (size_t c = 0; c < s.cases.size(); ++c) {
        const int tables = std::stoi(s.cases[c][2]);
        EXPECT_EQ(valueOf(s, c, "table.scale"), std::to_string(8 / tables)) << c;
    }
    const Sweep sweep(s, Config(), SweepOutput{});
    const Config cfg = sweep.caseConfig(7);
    EXPECT_EQ(cfg.getString("specimen"), "car");
    EXPECT_EQ(cfg.getReal("table.scale"), 4.0);
    EXPECT_EQ(cfg.getString("engine"), "reference");

    const Study coupling = readStudy((sourceDir() / "studies/car_coupling.ini").string());
    ASSERT_EQ(coupling.cases.size(), 2u * 5u);
    EXPECT_EQ(coupling.command, CaseCommand::Chirp);
    EXPECT_EQ(valueOf(coupling, 0, "table.scale"), "4");  // 2 tables
    EXPECT_EQ(valueOf(coupling, 9, "table.scale"), "2");  // 4 tables
}

TEST(CarStudy, LinkedKeyMustFollowAListedAxisOneValuePerValue) {
    const std::string head = "[axes]\ntables = 1,2,4\n[linked]\n";
    const auto refused = [&](const std::string& linked, const std::string& needle) {
        try {
            parseStudy(head + linked, "s.ini");
            ADD_FAILURE() << "accepted: " << linked;
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    };
    refused("table.scale = tables: 8,4\n", "needs 3 values");
    refused("table.scale = controller: 8,4,2\n", "naming a listed axis");
    refused("table.scale = 8,4,2\n", "naming a listed axis");
    refused("table.scale = tables: 8,-1,2\n", "table.scale");
    refused("tables = tables: 1,2,4\n", "both in [axes] and in [linked]");
    const Study ok = parseStudy(head + "table.scale = tables: 8, 4, 2\n", "s.ini");
    ASSERT_EQ(ok.cases.size(), 3u);
    EXPECT_EQ(ok.caseValues(2),
              (std::vector<std::pair<std::string, std::string>>{{"tables", "4"}, {"table.scale", "2"}}));
}

TEST(CarStudy, FigurePutsEachTablesErrorAtItsPlace) {
    // Places by hand for the counts 1, 2, 4: 1 | 3 4 | 6 7 8 9.
    const std::vector<int> counts{1, 2, 4};
    EXPECT_EQ(carTablePlace(counts, 1, 0), 1.0);
    EXPECT_EQ(carTablePlace(counts, 2, 1), 4.0);
    EXPECT_EQ(carTablePlace(counts, 4, 0), 6.0);
    EXPECT_EQ(carTablePlace(counts, 4, 3), 9.0);
    const std::vector<CarStudyCase> cases{{"none", 350, 1, "drc", {2.5}},
                                          {"none", 350, 2, "drc", {1.5, 1.75}},
                                          {"none", 350, 4, "drc", {1.0, 1.25, 3.0, 1.125}},
                                          {"none", 350, 4, "outer", {}},  // no comparison: left out
                                          {"german-low", 350, 4, "drc", {20, 21, 22, 23}}};
    const Figure f = carTablesFigure(cases);
    ASSERT_EQ(f.axes.size(), 2u);            // smooth and german-low at 350 km/h
    ASSERT_EQ(f.axes[0].curves.size(), 1u);  // drc only: outer has no values
    const Curve& c = f.axes[0].curves[0];
    EXPECT_EQ(c.label, "drc");
    // Table 3 of 4 at x = 8: a level 0.8 wide at its error.
    bool found = false;
    for (size_t i = 0; i + 1 < c.x.size(); ++i)
        if (c.x[i] == 8 - 0.4 && c.x[i + 1] == 8 + 0.4) {
            found = true;
            EXPECT_EQ(c.y[i], 3.0);
            EXPECT_EQ(c.y[i + 1], 3.0);
        }
    EXPECT_TRUE(found);
    EXPECT_TRUE(f.axes[0].logY);
    EXPECT_EQ(f.axes[0].yMin, 1.0);  // whole decades over every value: 1 .. 23 %
    EXPECT_EQ(f.axes[0].yMax, 100.0);
    // The x axis in words: "table 3" under x = 8, "4 tables" under 6-9; the legend once, on top.
    const auto has = [&](double x, const std::string& text, int row) {
        for (const auto& t : f.axes[1].xTicks)
            if (t.x == x && t.text == text && t.row == row) return true;
        return false;
    };
    EXPECT_TRUE(has(8, "table 3", 0));
    EXPECT_TRUE(has(7.5, "4 tables", 1));
    EXPECT_TRUE(has(1, "1 table under the car", 1));
    EXPECT_EQ(f.axes[0].legend, LegendPlace::Outside);
    EXPECT_EQ(f.axes[1].legend, LegendPlace::None);
}

// One short case of the study on 2 tables: the top-level wheel-set error is
// the worst of the per-table columns (before, table 2's fields overwrote it).
TEST(CarStudy, OneCaseSweepReportsTheWorstTableAndDrawsTheFigure) {
    const std::string dir = tempPath("car_study_sweep");
    fs::remove_all(dir);
    const std::string study = tempPath("car_study.ini");
    std::ofstream(study)
        << "[base]\nengine = reference\nspecimen = car\nbridge.spans = 24\nbridge.modes = 4\n"
           "run.lead_out = 0.1\nrun.speed_kmh = 350\ncontroller = outer\n"
           "[axes]\ntables = 2\n[linked]\ntable.scale = tables: 4\n"
           "[sweep]\ncommand = vbi\ncompare_standard = on\n";
    std::string err;
    ASSERT_EQ(runVrths("sweep --study " + study + " --workers 1 --out " + dir, &err), 0) << err;
    const auto rows = tableRows(dir + "/results.csv");
    ASSERT_EQ(rows.size(), 1u);
    const auto& r = rows[0];
    const double t1 = std::stod(r.at("standard.tables_1.wheelset_nrms_error_percent"));
    const double t2 = std::stod(r.at("standard.tables_2.wheelset_nrms_error_percent"));
    EXPECT_NE(t1, t2);
    EXPECT_EQ(std::stod(r.at("wheelset_nrms_error_percent")), std::max(t1, t2));
    EXPECT_EQ(std::stod(r.at("standard.worst_table")), t1 > t2 ? 1.0 : 2.0);
    EXPECT_EQ(r.count("table"), 0u);  // no element's field at the top level
    ASSERT_EQ(runVrths("plot --run " + dir + " --size 400x300", &err), 0) << err;
    EXPECT_GT(fs::file_size(dir + "/plots/car_tables.png"), 1000u);
    EXPECT_TRUE(fs::exists(dir + "/plots/car_tables.svg"));
    fs::remove_all(dir);
}

// A coupling sweep's summary.md shows its point: each other table's peak
// ratio, the same number as a plain `vrths chirp` of that case writes in its
// metrics.json (coupling.tables[0].peak_ratio), in the summary's format.
TEST(CarStudy, CouplingSummaryShowsEachOtherTablesPeakRatio) {
    const std::string dir = tempPath("car_coupling_sweep"), single = tempPath("car_coupling_one");
    fs::remove_all(dir);
    fs::remove_all(single);
    const std::string study = tempPath("car_coupling.ini");
    std::ofstream(study)
        << "[base]\nengine = reference\nspecimen = car\nchirp.table = 1\nchirp.duration = 2\n"
           "controller = drc\n[axes]\ntables = 2\n[linked]\ntable.scale = tables: 4\n"
           "[sweep]\ncommand = chirp\n";
    std::string err;
    ASSERT_EQ(runVrths("sweep --study " + study + " --workers 1 --out " + dir, &err), 0) << err;
    ASSERT_EQ(runVrths("chirp --engine reference --specimen car --chirp.table 1 --chirp.duration 2 "
                       "--controller drc --tables 2 --table.scale 4 --out " +
                           single,
                       &err),
              0)
        << err;
    const auto m = readJsonFile(single + "/metrics.json");
    const double ratio = m.at("coupling").at("tables")[0].at("peak_ratio").get<double>();
    EXPECT_GT(ratio, 0.0);
    std::ifstream in(dir + "/summary.md");
    const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(md.find("| coupling.tables_1.peak_ratio |"), std::string::npos) << md;
    EXPECT_NE(md.find("| " + formatTable(ratio) + " |"), std::string::npos) << md;
    fs::remove_all(dir);
    fs::remove_all(single);
    fs::remove(study);
}
