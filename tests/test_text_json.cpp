// The shared helpers of models/: JSON (JsonObject, the flattening behind the
// sweep's results.csv), text (trim, split, oneLine) and child processes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "apps/cli/Process.h"
#include "apps/runs/Sweep.h"
#include "models/Config.h"
#include "models/Json.h"
#include "models/Text.h"

using namespace vrths;
namespace fs = std::filesystem;

namespace {

std::string tempFile(const std::string& name) {
    return (fs::temp_directory_path() / ("vrths_text_json_" + std::to_string(::getpid()) + "_" + name))
        .string();
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

// ------------------------------------------------------------------ JSON

TEST(Json, FlattenNumericOfAHandWrittenMetricsText) {
    const std::string text = R"({
  "command": "vbi",
  "status": "interlock",
  "specimen": true,
  "message": null,
  "samples": 509,
  "time_s": 0.508,
  "negative": -1.5e-3,
  "spans": [3, -7.5, 2],
  "with_null": [1, null, 4],
  "long": [1, 2, 3, 4, 5, 6, 7, 8, 9],
  "eight": [1, 2, 3, 4, 5, 6, 7, 8],
  "empty": [],
  "words": ["a", "b"],
  "objects": [{"inner": 6, "status": "listed"}],
  "standard": {"status": "ok", "wheelset": {"nrms": 1.25, "ok": false}, "x": [0.5]},
  "nothing": {}
})";
    std::string status;
    const auto m = flattenMetrics(text, &status);
    const std::map<std::string, double> expected{
        {"samples", 509},
        {"time_s", 0.508},
        {"negative", -1.5e-3},
        {"spans_1", 3},
        {"spans_2", -7.5},
        {"spans_3", 2},
        {"spans_max", 3},
        // numbered over the numbers only
        {"with_null_1", 1},
        {"with_null_2", 4},
        {"with_null_max", 4},
        {"eight_1", 1},
        {"eight_2", 2},
        {"eight_3", 3},
        {"eight_4", 4},
        {"eight_5", 5},
        {"eight_6", 6},
        {"eight_7", 7},
        {"eight_8", 8},
        {"eight_max", 8},
        // the elements of an array that are not numbers by their place in it
        {"objects_1.inner", 6},
        {"standard.wheelset.nrms", 1.25},
        {"standard.x_1", 0.5},
        {"standard.x_max", 0.5},
    };
    EXPECT_EQ(m, expected);
    // the top-level status only, not that of an object in an array
    EXPECT_EQ(status, "interlock");

    std::string onlyTop;
    flattenMetrics(R"({"status": "ok", "standard": {"status": "error"}})", &onlyTop);
    EXPECT_EQ(onlyTop, "ok");
    std::string untouched = "kept";
    EXPECT_TRUE(flattenMetrics(R"({"exit_code": 3})", &untouched).count("exit_code"));
    EXPECT_EQ(untouched, "kept");
}

TEST(Json, FlattenMetricsRejectsIncompleteJsonAndNonObjects) {
    for (const char* bad : {"", "{\"command\": \"vbi\", \"status\": \"ok\", \"samp", "{\"a\": 1} x", "[1, 2]",
                            "3", "{\"a\": }"})
        EXPECT_THROW(flattenMetrics(bad), std::runtime_error) << bad;
    EXPECT_TRUE(flattenMetrics(" {} \n").empty());
}

TEST(Json, ObjectKeepsInsertionOrderAndWritesNonFiniteAsNull) {
    JsonObject inner;
    inner.set("b", 2L).set("a", 1.5);
    JsonObject o;
    o.set("zeta", "text \"quoted\"\n").set("alpha", true).set("nan", std::nan(""));
    o.set("inf", std::numeric_limits<double>::infinity()).set("list", std::vector<double>{1.0, NAN, -2.5});
    o.set("inner", inner).set("empty", JsonObject()).set("zeta", 7);  // replaced in place
    o.set("raw", parseJson("[[1, 2], [3, 4]]"));
    EXPECT_EQ(o.str(),
              "{\n"
              "  \"zeta\": 7,\n"
              "  \"alpha\": true,\n"
              "  \"nan\": null,\n"
              "  \"inf\": null,\n"
              "  \"list\": [1.0, null, -2.5],\n"
              "  \"inner\": {\n"
              "    \"b\": 2,\n"
              "    \"a\": 1.5\n"
              "  },\n"
              "  \"empty\": {},\n"
              "  \"raw\": [[1, 2], [3, 4]]\n"
              "}");
    EXPECT_TRUE(o.json().at("nan").is_null());
    EXPECT_EQ(JsonObject().str(), "{}");
    EXPECT_THROW(parseJson("[1,"), std::runtime_error);

    // Built from a parsed object: the same text, the same order.
    const JsonObject again(parseJson(o.str()));
    EXPECT_EQ(again.str(), o.str());
    EXPECT_THROW(JsonObject(nlohmann::ordered_json::array()), std::invalid_argument);
    // Non-finite numbers in a value set as JSON also become null.
    nlohmann::ordered_json v = nlohmann::ordered_json::array({1.0, NAN});
    EXPECT_TRUE(JsonObject().set("v", v).json().at("v").at(1).is_null());
}

TEST(Json, NumbersParseBackBitIdentical) {
    const std::vector<double> values{0.1,  1.0 / 3.0, 2.0 / 3.0 * 1e-300,     6.02214076e23,
                                     -0.0, 5e-324,    1.7976931348623157e308, 123456789.123456789,
                                     0.508};
    JsonObject o;
    for (size_t i = 0; i < values.size(); ++i) o.set("v" + std::to_string(i), values[i]);
    o.set("list", values);
    const auto back = parseJson(o.str());
    for (size_t i = 0; i < values.size(); ++i) {
        const double x = back.at("v" + std::to_string(i)).get<double>();
        EXPECT_EQ(std::memcmp(&x, &values[i], sizeof x), 0) << values[i];
        const double y = back.at("list").at(i).get<double>();
        EXPECT_EQ(std::memcmp(&y, &values[i], sizeof y), 0) << values[i];
    }
}

TEST(Json, WriteIsAtomicAndReadBack) {
    const std::string path = tempFile("metrics.json");
    JsonObject o;
    o.set("status", "ok").set("x", 0.25);
    o.write(path);
    EXPECT_FALSE(fs::exists(path + ".part"));
    EXPECT_EQ(slurp(path), o.str() + "\n");
    const auto j = readJsonFile(path);
    EXPECT_EQ(j.at("x").get<double>(), 0.25);
    EXPECT_EQ(j.begin().key(), "status");
    fs::remove(path);
    EXPECT_THROW(readJsonFile(path), std::runtime_error);
    // Bytes that are not UTF-8 are replaced: the file stays readable JSON.
    JsonObject bad;
    bad.set("message", std::string("a\xff") + "b");
    EXPECT_NO_THROW(parseJson(bad.str()));
}

// ------------------------------------------------------------------ text

TEST(Text, Trim) {
    EXPECT_EQ(trim(""), "");
    EXPECT_EQ(trim(" \t\r\n\v\f"), "");
    EXPECT_EQ(trim("  a b \r\n"), "a b");
    EXPECT_EQ(trim("x"), "x");
}

TEST(Text, SplitKeepsEveryFieldTrimmed) {
    using V = std::vector<std::string>;
    EXPECT_EQ(split("", ','), V{""});
    EXPECT_EQ(split(" ", ','), V{""});
    EXPECT_EQ(split("a", ','), V{"a"});
    EXPECT_EQ(split(" a , b ", ','), (V{"a", "b"}));
    EXPECT_EQ(split("a,", ','), (V{"a", ""}));
    EXPECT_EQ(split(",a", ','), (V{"", "a"}));
    EXPECT_EQ(split("a,,b", ','), (V{"a", "", "b"}));
    EXPECT_EQ(split(",", ','), (V{"", ""}));
    EXPECT_EQ(split("1:2:0.5", ':'), (V{"1", "2", "0.5"}));
    EXPECT_EQ(split("514,4223.25; 600,4223.25", ';'), (V{"514,4223.25", "600,4223.25"}));
}

TEST(Text, JoinPutsTheSeparatorBetweenTheParts) {
    using V = std::vector<std::string>;
    EXPECT_EQ(join(V{}, ","), "");
    EXPECT_EQ(join(V{"a"}, ","), "a");
    EXPECT_EQ(join(V{"a", "", "b"}, "|"), "a||b");
    EXPECT_EQ(join(split(" x ,y", ','), ", "), "x, y");
}

TEST(Text, ListsRejectEmptyFields) {
    EXPECT_EQ(parseRealList("k", " 1, 2.5 "), (std::vector<double>{1, 2.5}));
    EXPECT_TRUE(parseRealList("k", "  ").empty());
    for (const char* bad : {"1,", ",1", "1,,2", "1, ,2", ","})
        EXPECT_THROW(parseRealList("k", bad), ConfigError) << bad;
}

TEST(Text, OneLineReplacesControlsAndInvalidUtf8) {
    EXPECT_EQ(oneLine("plain"), "plain");
    EXPECT_EQ(oneLine("line 1\nline 2\r\tend"), "line 1 line 2  end");
    EXPECT_EQ(oneLine(std::string("a\x01") + "b\x1b[31m\x7f" + "c"), "a?b?[31m?c");
    EXPECT_EQ(oneLine(std::string("nul\0x", 5)), "nul?x");
    // valid UTF-8 is kept; a C1 control (U+0085) is a control
    EXPECT_EQ(oneLine("m/s\xc2\xb2 \xe2\x80\x93 \xf0\x9f\x9a\x84"),
              "m/s\xc2\xb2 \xe2\x80\x93 \xf0\x9f\x9a\x84");
    EXPECT_EQ(oneLine("x\xc2\x85y"), "x?y");
    // a lone continuation, a truncated sequence, an overlong form, a surrogate, 0xff
    EXPECT_EQ(oneLine("\x80|\xe2\x80|\xc0\xaf|\xed\xa0\x80|\xff"), "?|??|??|???|?");
}

TEST(Text, OneLineClipsToMaxCharacters) {
    EXPECT_EQ(oneLine(std::string(120, 'a'), kQuoteChars), std::string(120, 'a'));
    EXPECT_EQ(oneLine(std::string(121, 'a'), kQuoteChars), std::string(117, 'a') + "...");
    // characters, not bytes: a multi-byte character is never cut
    std::string eacute;
    for (int i = 0; i < 200; ++i) eacute += "\xc3\xa9";
    const std::string clipped = oneLine(eacute, 10);
    EXPECT_EQ(clipped, eacute.substr(0, 14) + "...");
    EXPECT_EQ(oneLine(std::string(5000, '\x01'), kQuoteChars), std::string(117, '?') + "...");
}

// ------------------------------------------------------------------ processes

TEST(Process, ExitCodeAndSignal) {
    const ProcessExit three = runProcess({"/bin/sh", "-c", "exit 3"});
    EXPECT_GT(three.pid, 0);
    EXPECT_EQ(three.exitCode, 3);
    EXPECT_EQ(three.signal, 0);
    EXPECT_EQ(three.status(), 3);
    const ProcessExit killed = runProcess({"/bin/sh", "-c", "kill -9 $$"});
    EXPECT_EQ(killed.exitCode, -1);
    EXPECT_EQ(killed.signal, 9);
    EXPECT_EQ(killed.status(), 137);
    EXPECT_EQ(runProcess({"sh", "-c", "exit 0"}).exitCode, 0);  // found on PATH
}

TEST(Process, WallTimePeakMemoryAndAnyChild) {
    const pid_t pid = startProcess({"/bin/sh", "-c", "sleep 0.2"});
    const ProcessExit e = waitProcess(-1);
    EXPECT_EQ(e.pid, pid);
    EXPECT_EQ(e.exitCode, 0);
    EXPECT_GE(e.wallSeconds, 0.19);
    EXPECT_LT(e.wallSeconds, 10.0);
    EXPECT_GT(e.maxRssKb, 0);
    EXPECT_EQ(waitProcess(-1).pid, -1);  // no child left
}

TEST(Process, LogFileAndEnvironment) {
    const std::string log = tempFile("log.txt");
    { std::ofstream(log) << "old content that is truncated\n"; }
    ::setenv("VRTHS_TEXT_JSON_PROBE", "1", 1);
    ProcessOptions o;
    o.logFile = log;
    o.dieWithParent = true;
    o.unsetEnv = {"VRTHS_TEXT_JSON_PROBE"};
    EXPECT_EQ(runProcess({"/bin/sh", "-c", "echo out; echo err >&2; echo \"[$VRTHS_TEXT_JSON_PROBE]\""}, o)
                  .exitCode,
              0);
    EXPECT_EQ(slurp(log), "out\nerr\n[]\n");
    o.unsetEnv.clear();
    EXPECT_EQ(runProcess({"/bin/sh", "-c", "echo \"[$VRTHS_TEXT_JSON_PROBE]\""}, o).exitCode, 0);
    EXPECT_EQ(slurp(log), "[1]\n");
    ::unsetenv("VRTHS_TEXT_JSON_PROBE");
    fs::remove(log);
}

TEST(Process, AProgramThatCannotStartThrows) {
    EXPECT_THROW(startProcess({"/nonexistent/vrths-no-such-program"}), std::runtime_error);
    EXPECT_THROW(startProcess({"vrths-no-such-program-on-path"}), std::runtime_error);
    EXPECT_THROW(startProcess({}), std::invalid_argument);
}

// ------------------------------------------------------------------ study axes

TEST(Text, StudyAxisWithAnEmptyValueIsRejected) {
    const std::string path = tempFile("study.ini");
    for (const char* axis : {"controller =", "controller = outer,", "controller = outer,,drc"}) {
        std::ofstream(path) << "[base]\nengine = reference\n[axes]\n"
                            << axis << "\n[sweep]\ncommand = chirp\n";
        EXPECT_THROW(readStudy(path), ConfigError) << axis;
    }
    fs::remove(path);
}

// ------------------------------------------- fuzzed readers (tests/fuzz)

namespace {

/// One printable line (no control bytes, valid UTF-8) of at most 300
/// characters: the property tests/fuzz/FuzzSupport.h checks on every message.
void expectCleanMessage(const std::string& message) {
    EXPECT_EQ(oneLine(message), message);
    EXPECT_LE(message.size(), 300u) << message;
    EXPECT_FALSE(message.empty());
}

}  // namespace

TEST(Json, DeepNestingIsRefusedNotAStackOverflow) {
    // 100000 '[' (a crafted metrics.json) used to recurse through the
    // writers and readers of the value: now refused at kMaxJsonDepth levels.
    const std::string deep(100000, '[');
    try {
        parseJson(deep + std::string(100000, ']'), "metrics.json");
        ADD_FAILURE() << "nesting accepted";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("nested deeper than 256"), std::string::npos) << e.what();
        expectCleanMessage(e.what());
    }
    const std::string ok = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
    EXPECT_NO_THROW(parseJson(ok));
    EXPECT_THROW(flattenMetrics("{\"a\": " + deep), std::runtime_error);
}

TEST(Json, ParseErrorQuotingBinaryInputIsOneShortPrintableLine) {
    // nlohmann quotes the last token: here 2000 bytes of control and non-UTF-8 bytes.
    std::string bad = "{\"a\": tru";
    for (int i = 0; i < 2000; ++i) bad += char(i % 2 ? 0x01 : 0xff);
    try {
        parseJson(bad, "metrics.json");
        ADD_FAILURE() << "accepted";
    } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()).rfind("metrics.json: ", 0), 0u) << e.what();
        expectCleanMessage(e.what());
    }
}

TEST(Json, RecordedExitCodeIsBoundedForAnyNumber) {
    // A sweep.json's exit_code converted without a check was UB for 1e300.
    EXPECT_EQ(recordedExitCode({}, "exit_code"), 0);
    EXPECT_EQ(recordedExitCode({{"exit_code", 2}}, "exit_code"), 2);
    EXPECT_EQ(recordedExitCode({{"exit_code", 1e300}}, "exit_code"), 1);
    EXPECT_EQ(recordedExitCode({{"exit_code", -3}}, "exit_code"), 1);
    EXPECT_EQ(recordedExitCode({{"exit_code", 2.5}}, "exit_code"), 1);
    EXPECT_EQ(recordedExitCode(flattenMetrics("{\"exit_code\": 1e308}"), "exit_code"), 1);
}

TEST(Text, StudyBoundsAndMessagesForAnyInput) {
    const auto refused = [](const std::string& text, const std::string& names) {
        try {
            parseStudy(text, "study.ini");
            ADD_FAILURE() << "accepted: " << text;
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
            expectCleanMessage(e.what());
        }
    };
    // samples without an upper bound allocated a case per sample.
    refused("[sweep]\nmode = random\nsamples = 99999999999\n[axes]\nrun.seed = 1,2\n", "samples");
    refused("[sweep]\nmode = random\nsamples = 99999999999999999999999\n", "samples");
    // A range's count beyond a long was converted to long (UB).
    refused("[sweep]\ncommand = chirp\n[axes]\nchirp.amplitude = 1e-300:1e300:1e-300\n", "chirp.amplitude");
    // An integer range beyond a long made hi - lo + 1 overflow in the draws.
    refused("[sweep]\nmode = random\nsamples = 3\ncommand = chirp\n[axes]\nrun.seed = 0:1e300\n", "run.seed");
    // Lines of binary input are quoted clipped and printable.
    std::string binary = "[base]\n";
    for (int i = 0; i < 600; ++i) binary += char(0x80 + i % 60);
    refused(binary + "\n", "expected 'key = value'");
    refused("[base]\n" + std::string(500, 'k') + " = 1\n", "unknown key");
    refused("[" + std::string(500, '\x01') + "\n", "bad section line");
    refused("[sweep]\nseed = " + std::string(400, '9') + "\n", "seed");
    EXPECT_EQ(parseStudy("[sweep]\ncommand = chirp\nmode = random\nsamples = 5\n[axes]\nrun.seed = 0:10\n",
                         "study.ini")
                  .cases.size(),
              5u);
}
