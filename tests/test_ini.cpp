// The one INI tokenizer (models/Ini.h) and what Config writes with it.
//
// The expected lines, values and line numbers are written out by hand from
// the rule of models/Ini.h; the round trips compare a Config with the
// Config its own toIni text gives back.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "TestSupport.h"
#include "bridge/BridgeParams.h"
#include "controllers/Controller.h"
#include "models/Config.h"
#include "models/Ini.h"
#include "models/Text.h"

using namespace vrths;
using vrths::test::configErrorOf;

namespace {

/// Every key of these tests declared (the controllers' and the bridge's too).
void declareKeys() {
    ControllerRegistry::instance();
    declareBridgeParameters();
}

}  // namespace

TEST(IniTokenizer, SectionsKeysValuesAndLineNumbers) {
    const std::string text =
        "# a comment\r\n"
        "top = 1\r\n"
        "\n"
        "  ; another comment\n"
        "[ table ]   # a section with a comment\n"
        "kp=0.25\n"
        "  file =  /data/run#3;b.csv   # the comment of a value\n"
        "list = 1,2; 3,4\n"
        "empty =\n"
        "hash = #starts a comment\n"
        "tab = a\t# after a tab\n"
        "eq = a=b\n"
        "[other]\n"
        "k = v#w #x\n";
    const std::vector<IniLine> lines = readIniLines(text, "t.ini");
    struct Expected {
        int number;
        const char *section, *key, *value;
    };
    const Expected expected[] = {{2, "", "top", "1"},
                                 {5, "table", "", ""},
                                 {6, "table", "kp", "0.25"},
                                 {7, "table", "file", "/data/run#3;b.csv"},
                                 {8, "table", "list", "1,2; 3,4"},
                                 {9, "table", "empty", ""},
                                 {10, "table", "hash", ""},
                                 {11, "table", "tab", "a"},
                                 {12, "table", "eq", "a=b"},
                                 {13, "other", "", ""},
                                 {14, "other", "k", "v#w"}};
    ASSERT_EQ(lines.size(), std::size(expected));
    for (size_t i = 0; i < lines.size(); ++i) {
        EXPECT_EQ(lines[i].number, expected[i].number) << i;
        EXPECT_EQ(lines[i].section, expected[i].section) << i;
        EXPECT_EQ(lines[i].key, expected[i].key) << i;
        EXPECT_EQ(lines[i].value, expected[i].value) << i;
        EXPECT_EQ(lines[i].isSection(), std::string(expected[i].key).empty()) << i;
    }
}

TEST(IniTokenizer, NamesABadLineWithItsNumber) {
    EXPECT_EQ(configErrorOf([] { readIniLines("[a]\nk = 1\n\njust words\n", "f.ini"); }),
              "invalid line 'just words' (f.ini:4): expected 'key = value'");
    EXPECT_EQ(configErrorOf([] { readIniLines("a = 1\n= 2\n", "f.ini"); }),
              "invalid line '= 2' (f.ini:2): expected 'key = value'");
    EXPECT_EQ(configErrorOf([] { readIniLines("# c\n[table\n", "f.ini"); }),
              "bad section line '[table' (f.ini:2)");
    EXPECT_EQ(configErrorOf([] { readIniLines("[table] kp = 1\n", "f.ini"); }),
              "bad section line '[table] kp = 1' (f.ini:1)");
    // A binary line is quoted clipped and printable.
    const std::string m = configErrorOf([] { readIniLines(std::string(3000, '\x1b') + "\n", "bin.ini"); });
    EXPECT_EQ(oneLine(m), m);
    EXPECT_LE(m.size(), 200u) << m;
    EXPECT_NE(m.find("(bin.ini:1)"), std::string::npos) << m;
}

TEST(IniTokenizer, ApplyIniNamesTheLineOfABadKeyOrValue) {
    declareKeys();
    const auto m = [](const std::string& text) {
        return configErrorOf([&] {
            Config c;
            applyIni(text, c, "f.ini");
        });
    };
    EXPECT_EQ(m("[table]\n\nnope = 1\n"), "unknown key 'table.nope' (f.ini:3)");
    EXPECT_EQ(m("[table]\nkp = 1\n# again\nkp = 2\n"), "key 'table.kp' given more than once (f.ini:4)");
    EXPECT_EQ(m("[table]\nkp = 0.25x # typo\n"),
              "invalid value '0.25x' for table.kp: expected a number (f.ini:2)");
    // The value ends at its comment only: a '#' inside a number is no comment.
    EXPECT_EQ(m("[table]\nkp = 0.25#x\n"),
              "invalid value '0.25#x' for table.kp: expected a number (f.ini:2)");
    Config c;
    applyIni("controller = outer  # a comment\n[irregularity]\nfile = /data/run#3.csv ; no comment\n", c);
    EXPECT_EQ(c.getString("controller"), "outer");
    EXPECT_EQ(c.getString("irregularity.file"), "/data/run#3.csv ; no comment");
}

// Config refuses exactly the values INI could not give back, wherever they
// come from; toIni of every other value reads back equal.
TEST(IniTokenizer, EveryTextKeyRoundTripsThroughConfigIni) {
    declareKeys();
    size_t textKeys = 0;
    for (const ParamSpec& s : parameterSpecs()) {
        if (s.type != ParamType::Text) continue;
        ++textKeys;
        for (const std::string value :
             {"/data/run#3.csv", "/data/a;b#c;d.csv", "x;y", "a=b", "[s]", "C:\\runs\\#1"}) {
            Config cfg;
            cfg.set(s.key, value);
            Config back;
            applyIni(cfg.toIni(), back, "config.ini");
            EXPECT_EQ(back.getString(s.key), value) << s.key;
            EXPECT_EQ(back.values(), cfg.values()) << s.key << " = " << value;
        }
        for (const std::string value : {"/data/run #3.csv", "#3.csv", "a\t#b", "a\nb", "a\rb"}) {
            Config cfg;
            const std::string m = configErrorOf([&] { cfg.set(s.key, value); });
            EXPECT_NE(m.find(s.key), std::string::npos) << s.key << ": " << m;
            EXPECT_NE(iniValueProblem(value), "") << value;
        }
    }
    EXPECT_GE(textKeys, 3u);  // controller, irregularity.file, outer.poles at least
}

TEST(IniTokenizer, AnyValueEitherRoundTripsOrIsRefused) {
    declareKeys();
    std::mt19937_64 rng(99);
    const std::string alphabet = "ab#; \t=[]\\/.,-\"'x\r\n\v";
    size_t kept = 0, refused = 0;
    for (int i = 0; i < 3000; ++i) {
        std::string value;
        for (size_t n = rng() % 12; n-- > 0;) value += alphabet[rng() % alphabet.size()];
        Config cfg;
        try {
            cfg.set("irregularity.file", value);
        } catch (const ConfigError&) {
            ++refused;
            EXPECT_NE(iniValueProblem(trim(value)), "")
                << "refused although INI can hold it: '" << value << "'";
            continue;
        }
        ++kept;
        Config back;
        applyIni(cfg.toIni(), back, "config.ini");
        ASSERT_EQ(back.getString("irregularity.file"), trim(value)) << "'" << value << "'";
    }
    EXPECT_GT(kept, 150u);
    EXPECT_GT(refused, 150u);
}
