// MAT-files (apps/runs/MatFile.h, output.mat = on): what a run and a sweep
// write, read back with libmatio's reader, against the run's own results in
// memory (bit for bit: the same doubles), the configuration as it was set,
// and the names and units written out by hand here. The Octave test of the
// toolbox (tests/octave/test_toolbox.m, CTest octave.Toolbox) reads the same
// files with MATLAB's language.
#include <gtest/gtest.h>
#include <matio.h>

#include <cstring>
#include <filesystem>
#include <memory>

#include "TestSupport.h"
#include "apps/runs/AllParameters.h"
#include "apps/runs/MatFile.h"
#include "apps/runs/Run.h"
#include "apps/runs/Sweep.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

/// A MAT-file open for reading; its variables read by name.
class MatIn {
public:
    explicit MatIn(const std::string& path) : m_mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY)) {
        if (!m_mat) throw std::runtime_error("cannot open " + path);
    }
    ~MatIn() { Mat_Close(m_mat); }
    /// The variable (owned by the caller through the unique_ptr), or null.
    std::shared_ptr<matvar_t> read(const std::string& name) {
        return std::shared_ptr<matvar_t>(Mat_VarRead(m_mat, name.c_str()), Mat_VarFree);
    }
    std::vector<std::string> names() {
        std::vector<std::string> n;
        Mat_Rewind(m_mat);
        while (matvar_t* v = Mat_VarReadNextInfo(m_mat)) {
            n.push_back(v->name);
            Mat_VarFree(v);
        }
        return n;
    }

private:
    mat_t* m_mat;
};

size_t elements(const matvar_t* v) {
    size_t n = 1;
    for (int i = 0; i < v->rank; ++i) n *= v->dims[i];
    return n;
}

std::vector<double> numbers(const matvar_t* v) {
    EXPECT_EQ(v->class_type, MAT_C_DOUBLE) << v->name;
    const auto* d = static_cast<const double*>(v->data);
    return std::vector<double>(d, d + elements(v));
}

double number(const matvar_t* v) {
    EXPECT_EQ(elements(v), 1u);
    return numbers(v).at(0);
}

/// A char variable's UTF-16 code units.
std::vector<uint16_t> units16(const matvar_t* v) {
    EXPECT_EQ(v->class_type, MAT_C_CHAR);
    std::vector<uint16_t> u;
    for (size_t i = 0; i < elements(v); ++i)
        u.push_back(v->data_type == MAT_T_UINT8 ? static_cast<const uint8_t*>(v->data)[i]
                                                : static_cast<const uint16_t*>(v->data)[i]);
    return u;
}

std::string text(const matvar_t* v) {
    std::string s;
    for (uint16_t c : units16(v)) {
        EXPECT_LT(c, 0x80) << "text() reads ASCII only";
        s += char(c);
    }
    return s;
}

std::vector<std::string> cellTexts(const matvar_t* v) {
    EXPECT_EQ(v->class_type, MAT_C_CELL);
    std::vector<std::string> t;
    for (size_t i = 0; i < elements(v); ++i)
        t.push_back(text(Mat_VarGetCell(const_cast<matvar_t*>(v), int(i))));
    return t;
}

const matvar_t* field(const matvar_t* s, const char* name) {
    const matvar_t* f = Mat_VarGetStructFieldByName(const_cast<matvar_t*>(s), name, 0);
    if (!f) ADD_FAILURE() << "no field " << name << " in " << (s->name ? s->name : "a struct");
    return f;
}

Config runConfig() {
    Config cfg = shortDrcChirpConfig();
    cfg.set("output.mat", "on");
    return cfg;
}

}  // namespace

TEST(MatFile, RunHoldsEverySeriesBitForBitWithMetricsConfigAndUnits) {
    Config cfg = runConfig();
    cfg.set("table.kp", "0.26");
    const std::string dir = tempPath("mat_run");
    const RunResult r = Case::chirp(cfg).run(RunOutput{dir});
    ASSERT_EQ(r.status, RunStatus::Ok);
    MatIn mat(dir + "/results.mat");
    EXPECT_EQ(text(mat.read("kind").get()), "run");
    const TimeSeries& ts = r.series();
    EXPECT_EQ(cellTexts(mat.read("columns").get()), ts.columns());
    for (const auto& c : ts.columns()) {
        const auto v = mat.read(c);
        ASSERT_TRUE(v) << c;
        EXPECT_EQ(v->dims[0], ts.rows()) << c << " is a column vector";
        EXPECT_EQ(v->dims[1], 1u);
        const std::vector<double> expected = ts.get(c), got = numbers(v.get());
        EXPECT_EQ(std::memcmp(got.data(), expected.data(), got.size() * sizeof(double)), 0) << c;
    }
    const auto units = mat.read("units");
    // The units of docs/OUTPUTS.md's table, written out here.
    for (const auto& [c, u] : std::vector<std::pair<const char*, const char*>>{{"t", "s"},
                                                                               {"x_ref", "m"},
                                                                               {"x_table", "m"},
                                                                               {"v_table", "m/s"},
                                                                               {"a_table", "m/s^2"},
                                                                               {"p_load", "Pa"},
                                                                               {"u_cmd", "m"},
                                                                               {"F_actuator", "N"},
                                                                               {"x_carbody", "m"},
                                                                               {"a_bogie_meas", "m/s^2"},
                                                                               {"F_actuator_meas", "N"},
                                                                               {"valve_saturated", "-"},
                                                                               {"u_r", "m"},
                                                                               {"d_e", "m"},
                                                                               {"F_L", "N"}})
        EXPECT_EQ(text(field(units.get(), c)), u) << c;

    const auto metrics = mat.read("metrics");
    const auto& m = r.metrics.json();
    EXPECT_EQ(number(field(metrics.get(), "J2_nrms_percent")), m.at("J2_nrms_percent").get<double>());
    EXPECT_EQ(number(field(metrics.get(), "samples")), double(ts.rows()));
    EXPECT_EQ(text(field(metrics.get(), "controller")), "drc");
    const matvar_t* specimen = field(metrics.get(), "specimen");
    EXPECT_EQ(specimen->class_type, MAT_C_UINT8);
    EXPECT_TRUE(specimen->isLogical);
    const matvar_t* fei = field(metrics.get(), "FEI");
    EXPECT_EQ(fei->class_type, MAT_C_STRUCT);
    EXPECT_EQ(number(field(fei, "amplitude")), m.at("FEI").at("amplitude").get<double>());

    const auto config = mat.read("config");
    EXPECT_EQ(number(field(config.get(), "table_kp")), 0.26);
    EXPECT_EQ(number(field(config.get(), "chirp_duration")), 1.0);
    EXPECT_EQ(number(field(config.get(), "control_rate_hz")), 1000.0);
    EXPECT_EQ(numbers(field(config.get(), "vehicle_masses")), (std::vector<double>{514, 4223.25}));
    EXPECT_EQ(text(field(config.get(), "controller")), "drc");
    EXPECT_EQ(text(field(config.get(), "output_mat")), "on");
    EXPECT_EQ(mat.read("standard"), nullptr);
}

TEST(MatFile, WrittenOnlyWhenAskedAndRefusedWithoutTheWholeSeries) {
    Config cfg = runConfig();
    cfg.set("output.mat", "off");
    const std::string dir = tempPath("mat_off");
    Case::chirp(cfg).run(RunOutput{dir});
    EXPECT_TRUE(fs::exists(dir + "/metrics.json"));
    EXPECT_FALSE(fs::exists(dir + "/results.mat"));
    cfg.set("output.mat", "on");
    cfg.set("metrics.window", "0.6");
    cfg.set("metrics.keep_series", "off");
    const std::string msg = configErrorOf([&] { Case::chirp(cfg); });
    EXPECT_NE(msg.find("output.mat"), std::string::npos) << msg;
    EXPECT_NE(msg.find("keep_series"), std::string::npos) << msg;
}

TEST(MatFile, ACompareStandardRunHoldsTheStandardModelsSeries) {
    Config cfg = runConfig();
    cfg.set("bridge.spans", "20");  // a short, soft bridge: a fraction of a second
    cfg.set("bridge.modes", "2");
    cfg.set("run.approach", "2");
    const std::string dir = tempPath("mat_vbi");
    const RunResult r = Case::vbi(cfg, true).run(RunOutput{dir});
    ASSERT_EQ(r.status, RunStatus::Ok);
    ASSERT_TRUE(r.standard);
    MatIn mat(dir + "/results.mat");
    const auto standard = mat.read("standard");
    ASSERT_TRUE(standard);
    EXPECT_EQ(numbers(field(standard.get(), "x_table")), r.standard->series.get("x_table"));
    EXPECT_EQ(numbers(mat.read("midspan_1").get()), r.series().get("midspan_1"));
    EXPECT_EQ(text(field(mat.read("units").get(), "midspan_1")), "m");
    EXPECT_EQ(number(field(mat.read("metrics").get(), "wheelset_nrms_error_percent")),
              r.metrics.json().at("wheelset_nrms_error_percent").get<double>());
}

TEST(MatFile, NamesAreMatlabNames) {
    EXPECT_EQ(matlabName("table.kp"), "table_kp");
    EXPECT_EQ(matlabName("drc-preview.horizon"), "drc_preview_horizon");
    EXPECT_EQ(matlabName("case"), "case_");  // a keyword
    EXPECT_EQ(matlabName("end"), "end_");
    EXPECT_EQ(matlabName("until"), "until_");  // Octave's
    EXPECT_EQ(matlabName("standard.wheelset_delay_ms"), "standard_wheelset_delay_ms");
    EXPECT_EQ(matlabName("1st"), "x1st");
    EXPECT_EQ(matlabName("_x"), "x_x");
    EXPECT_EQ(matlabName(""), "x");
    EXPECT_EQ(matlabName("\xce\xb2_e"), "x___e");  // beta: two bytes, two '_'
    EXPECT_EQ(matlabName(std::string(70, 'a')), std::string(63, 'a'));
}

TEST(MatFile, UnitsOfColumnsByName) {
    for (const auto& [c, u] :
         std::vector<std::pair<const char*, const char*>>{{"t", "s"},
                                                          {"x_vehicle", "m"},
                                                          {"F_I", "N"},
                                                          {"y_ref", "m"},
                                                          {"irregularity", "m"},
                                                          {"midspan_3", "m"},
                                                          {"a_train_carbody_max", "m/s^2"},
                                                          {"u_controller", "m"},
                                                          {"dropped", "-"},
                                                          {"overrun", "-"},
                                                          {"xhat_v", "m/s"},
                                                          {"xhat_a", "m/s^2"},
                                                          {"d_hat", "m"},
                                                          {"x_ff", "m"},
                                                          {"a_mass3_meas", "m/s^2"},
                                                          {"p_load_meas", "Pa"},
                                                          {"f_e", "N"},
                                                          {"f_frame", "N"},
                                                          {"a_g", "m/s^2"},
                                                          {"x_n_2", "m"},
                                                          {"my_signal", ""}})
        EXPECT_EQ(columnUnit(c), u) << c;
}

TEST(MatFile, TableColumnsTextInUtf16AndCollidingNamesNumbered) {
    const std::string dir = tempPath("mat_table");
    fs::create_directories(dir);
    std::vector<MatColumn> cols{{"case", true, {}, {"0000", "0001"}},
                                {"label", true, {}, {"\xc3\xa9", "\xf0\x9d\x84\x9e"}},  // e-acute, G clef
                                {"a.b", false, {1.5, NAN}, {}},
                                {"a_b", false, {2, 3}, {}}};
    writeTableMat(dir + "/t.mat", cols);
    MatIn mat(dir + "/t.mat");
    EXPECT_EQ(text(mat.read("kind").get()), "sweep");
    EXPECT_EQ(cellTexts(mat.read("columns").get()),
              (std::vector<std::string>{"case", "label", "a.b", "a_b"}));
    EXPECT_EQ(cellTexts(mat.read("case_").get()), (std::vector<std::string>{"0000", "0001"}));
    const auto label = mat.read("label");
    EXPECT_EQ(units16(Mat_VarGetCell(label.get(), 0)), (std::vector<uint16_t>{0xE9}));
    EXPECT_EQ(units16(Mat_VarGetCell(label.get(), 1)), (std::vector<uint16_t>{0xD834, 0xDD1E}));
    const std::vector<double> ab = numbers(mat.read("a_b").get());
    EXPECT_EQ(ab[0], 1.5);
    EXPECT_TRUE(std::isnan(ab[1]));
    EXPECT_EQ(numbers(mat.read("a_b_2").get()), (std::vector<double>{2, 3}));
    EXPECT_FALSE(fs::exists(dir + "/t.mat.part"));
}

TEST(MatFile, AFailedWriteNamesTheFileAndLeavesNothing) {
    const std::string dir = tempPath("mat_missing");  // never created
    try {
        writeTableMat(dir + "/t.mat", {});
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(dir + "/t.mat"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir));
}

TEST(MatFile, ASweepWritesOneTableOfItsCases) {
    declareAllParameters();
    Study study;
    study.source = "test";
    study.command = CaseCommand::Chirp;
    study.base = {{"engine", "reference"}, {"chirp.duration", "0.5"}, {"output.mat", "on"}};
    study.axes = {StudyAxis{"controller", {"none", "drc"}}, StudyAxis{"table.kp", {"0.25", "0.3"}}};
    expandStudy(study);
    SweepOutput out;
    out.dir = tempPath("mat_sweep");
    out.mat = writesMatOf(study, Config());  // output.mat in [base]
    EXPECT_TRUE(out.mat);
    Sweep sweep(study, Config(), out);
    sweep.createDirectory("");
    std::vector<size_t> all{0, 1, 2, 3};
    runSweepCases(sweep, all, 1, [](size_t, CaseOutcome&, size_t) {});
    sweep.writeTables("test");
    MatIn mat(out.dir + "/results.mat");
    EXPECT_EQ(text(mat.read("kind").get()), "sweep");
    EXPECT_EQ(cellTexts(mat.read("case_").get()), (std::vector<std::string>{"0000", "0001", "0002", "0003"}));
    EXPECT_EQ(cellTexts(mat.read("controller").get()),
              (std::vector<std::string>{"none", "none", "drc", "drc"}));
    EXPECT_EQ(numbers(mat.read("table_kp").get()), (std::vector<double>{0.25, 0.3, 0.25, 0.3}));
    EXPECT_EQ(cellTexts(mat.read("status").get()), (std::vector<std::string>(4, "ok")));
    EXPECT_EQ(numbers(mat.read("exit_code").get()), (std::vector<double>(4, 0.0)));
    const std::vector<double> j2 = numbers(mat.read("J2_nrms_percent").get());
    ASSERT_EQ(j2.size(), 4u);
    for (size_t c = 0; c < 4; ++c) EXPECT_EQ(j2[c], sweep.records()[c].metrics.at("J2_nrms_percent")) << c;
    // Each case's directory has its own run file (metrics, no series: sweep.save = metrics).
    MatIn one(sweep.caseDir(2) + "/results.mat");
    EXPECT_EQ(cellTexts(one.read("columns").get()), std::vector<std::string>{});
    EXPECT_EQ(number(field(one.read("metrics").get(), "J2_nrms_percent")), j2[2]);
}
