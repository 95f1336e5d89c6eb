// The names of the signals a controller or a reference source records as
// time-series columns (controllers/loop/SampledLoop.h checkSignalNames):
// checked like keys (controllers/Names.h), never twice, never a column the
// run records already; a refused name stops the loop before its first row.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "TestSupport.h"
#include "controllers/Names.h"
#include "controllers/loop/SampledLoop.h"

namespace vrths {
namespace {

/// Sample 0 of the quarter (both masses at rest) to loop.
void feedFirstSample(SampledLoop& loop) {
    PlantSample s;
    s.x_masses = {0, 0};
    s.a_masses = {0, 0};
    loop.onSample(0, s);
}

/// u = x_ref with signals of the given names (value 1 each).
class NamedSignals : public Controller {
public:
    explicit NamedSignals(std::vector<std::string> names) : m_names(std::move(names)) {}
    double update(double x_ref, const Measurement&) override { return x_ref; }
    std::vector<std::string> signalNames() const override { return m_names; }
    void signalValues(double* out, size_t n) const override {
        for (size_t i = 0; i < n; ++i) out[i] = 1.0;
    }

private:
    std::vector<std::string> m_names;
};

std::string refusalOf(const std::vector<std::string>& names, const std::vector<std::string>& recorded) {
    try {
        checkSignalNames(names, recorded, "controller");
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(SignalNames, AreWordsLikeKeysNeverTwiceAndNeverARecordedColumn) {
    const std::vector<std::string> recorded{"t", "x_table", "u_cmd"};
    for (const std::string& good : std::vector<std::string>{"u_r", "xhat_x", "F_L", "a-b", "lead.error",
                                                            "x_table_2", std::string(64, 'a')})
        EXPECT_EQ(refusalOf({good}, recorded), "") << good;
    for (const std::string& bad :
         std::vector<std::string>{"a,b", "", "a b", "a\nb", "a\"b", "a'b", ".a", "a.", "a..b", "-a", "a=b",
                                  "a#b", std::string(65, 'a')}) {
        const std::string why = refusalOf({bad}, recorded);
        EXPECT_NE(why.find("controller signal '"), std::string::npos) << bad << ": " << why;
        EXPECT_EQ(why.find('\n'), std::string::npos) << why;
    }
    EXPECT_NE(refusalOf({"x_table"}, recorded).find("controller signal 'x_table' is a column"),
              std::string::npos);
    EXPECT_NE(refusalOf({"e", "f", "e"}, recorded).find("controller signal 'e' is reported twice"),
              std::string::npos);
    EXPECT_TRUE(isRegisteredName("table.kp", true));
    EXPECT_FALSE(isRegisteredName("table.kp", false));
}

TEST(SignalNames, LoopOwnColumnsAreTheFirstSamplesColumnsBeforeTheSignals) {
    NamedSignals law({"good"});
    test::TimeFunctionReference reference([](double) { return 0.0; });
    SampledLoop loop(law, reference, SensorParams(), 1, {"bogie", "carbody"});
    feedFirstSample(loop);
    ASSERT_FALSE(loop.stopRequested());
    std::vector<std::string> own =
        loopOwnColumns(LoopColumns::quarter({"bogie", "carbody"}), 1, 2, true, FaultParams());
    std::vector<std::string> columns = loop.series().columns();
    ASSERT_EQ(columns.back(), "good");
    columns.pop_back();
    EXPECT_EQ(columns, own);
}

TEST(SignalNames, ARefusedNameStopsTheLoopBeforeItsFirstRow) {
    for (const std::vector<std::string>& names :
         std::vector<std::vector<std::string>>{{"x_table", "a,b"}, {"a,b"}, {"p_load"}}) {
        NamedSignals law(names);
        test::TimeFunctionReference reference([](double) { return 0.0; });
        SampledLoop loop(law, reference, SensorParams(), 1, {"bogie", "carbody"});
        feedFirstSample(loop);
        EXPECT_TRUE(loop.stopRequested());
        EXPECT_EQ(loop.samples(), 0);
        EXPECT_EQ(loop.series().rows(), 0u);
        ASSERT_TRUE(loop.refusal());
        try {
            std::rethrow_exception(loop.refusal());
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find("controller signal '" + names[0] + "'"), std::string::npos)
                << e.what();
        }
    }
}

}  // namespace
}  // namespace vrths
