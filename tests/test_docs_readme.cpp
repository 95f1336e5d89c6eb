// README.md's and docs/RESULTS.md's commands cannot drift from the binary:
// every `vrths` line of their sh blocks, and Fig. 7's command for each
// controller of its table (RESULTS.md), is read by the binary's own parser
// and, for a chirp or vbi run, its case is built: every check a run makes
// before it writes anything (an unknown option, an option of another command,
// a controller an engine does not run). Those runs take minutes; the figures
// are the study's (docs/FIGURES.md). README's first run is run as it stands
// and prints what README quotes; RESULTS.md's car commands are run and print
// each figure its prose quotes (the coupling, the step, the modes). README's Python block and RESULTS.md's
// table of the car's study run in tests/python/test_readme.py, README's MATLAB block in
// tests/octave/test_toolbox.m. Every relative link of README.md and docs/*.md names a file that exists and,
// with a #anchor into a page, one of its headings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "TestSupport.h"
#include "apps/cli/Cli.h"
#include "apps/runs/Run.h"
#include "models/Text.h"

using namespace vrths;
namespace fs = std::filesystem;

namespace {

/// A file of the source tree, relative to its root ("README.md", "docs/RESULTS.md").
std::string sourceFile(const std::string& name) {
    std::ifstream in(test::sourceDir() / name);
    EXPECT_TRUE(in.good()) << name;
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// The command's checks before a run: the parser, then a run's case.
void check(const std::vector<std::string>& words) {
    std::vector<std::string> args{"vrths"};
    args.insert(args.end(), words.begin(), words.end());
    const CommandLine cl = parseCommandLine(args);
    if (cl.command == "chirp") Case::chirp(cl.config);
    if (cl.command == "vbi") Case::vbi(cl.config, cl.compareStandard);
}

std::string errorOf(const std::vector<std::string>& words) {
    try {
        check(words);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

/// Runs f in a fresh directory holding the files README's commands read.
template <class F>
void inReadmeDirectory(F f) {
    const fs::path dir = test::tempPath("readme_commands"), back = fs::current_path();
    fs::remove_all(dir);
    fs::create_directories(dir / "runs/id");
    fs::create_directories(dir / "runs/tune");
    fs::current_path(dir);
    std::ofstream("my.ini") << Config().toIni();  // `vrths config > my.ini`
    std::ofstream("runs/id/identified.ini") << "[model]\n";
    std::ofstream("runs/tune/best.ini") << "[drc]\n";
    f();
    fs::current_path(back);
}

/// The `vrths` lines of `file`'s sh blocks checked; returns how many.
int checkShellBlocks(const std::string& file) {
    std::istringstream in(sourceFile(file));
    std::string line, fence;
    int checked = 0;
    inReadmeDirectory([&] {
        while (std::getline(in, line)) {
            if (line.rfind("```", 0) == 0) {
                fence = fence.empty() ? line.substr(3) + " " : "";
                continue;
            }
            if (fence != "sh ") continue;
            line = trim(line.substr(0, line.find('#')));               // the comment
            line = trim(line.substr(0, line.find('>')));               // `> my.ini`
            if (line.rfind("vrths ", 0) != 0) continue;                // cmake, bash, an installed vrths
            if (line.find("--plugin") != std::string::npos) continue;  // the install test runs it
            std::vector<std::string> words;
            std::istringstream w(line.substr(6));
            for (std::string word; w >> word;) words.push_back(word);
            EXPECT_EQ(errorOf(words), "") << file << ": " << line;
            ++checked;
        }
    });
    return checked;
}

}  // namespace

TEST(DocsReadme, EveryCommandLineOfItsShellBlocksPassesTheChecksOfARun) {
    EXPECT_GE(checkShellBlocks("README.md"), 9);  // the first run's five, the lab loop's four
}

TEST(DocsReadme, EveryCommandLineOfResultsShellBlocksPassesTheChecksOfARun) {
    // The car's three, the lab loop's four, real time's two, the split run's two, OpenFresco's one.
    EXPECT_GE(checkShellBlocks("docs/RESULTS.md"), 12);
}

TEST(DocsReadme, TheFirstRunPrintsTheFiguresReadmeQuotes) {
    // README: "prints one line, `chirp drc/simbody: J1 ..., J2 ..., J3 ...,
    // 20001 samples, … -> runs/chirp`" and names J2_nrms_percent's value.
    std::string text = sourceFile("README.md");
    std::replace(text.begin(), text.end(), '\n', ' ');
    const std::string lead = "prints one line, `";
    const size_t at = text.find(lead);
    ASSERT_NE(at, std::string::npos) << "README's first run quotes the line it prints";
    const std::string quote =
        text.substr(at + lead.size(), text.find('`', at + lead.size()) - at - lead.size());
    const std::string ellipsis = "…";
    const size_t cut = quote.find(ellipsis);
    ASSERT_NE(cut, std::string::npos) << quote;
    const std::string head = quote.substr(0, cut), tail = quote.substr(cut + ellipsis.size());
    ASSERT_NE(head.find("J2 "), std::string::npos) << quote;
    const size_t j2 = text.find("`J2_nrms_percent` first");
    ASSERT_NE(j2, std::string::npos);
    const std::string j2Text = text.substr(j2, text.find(')', j2) - j2);
    const std::string j2Quoted = trim(j2Text.substr(j2Text.rfind(':') + 1));  // "8.20 %"

    const std::string dir = test::tempPath("readme_first_run"), back = fs::current_path();
    fs::create_directories(dir);
    fs::current_path(dir);
    std::string out, err;
    const int status = test::runVrths("chirp --controller drc", &err, &out);  // README's command
    fs::current_path(back);
    ASSERT_EQ(status, 0) << err;
    out = trim(out);
    EXPECT_EQ(out.substr(0, head.size()), head) << "README quotes: " << quote;
    ASSERT_GE(out.size(), tail.size());
    EXPECT_EQ(out.substr(out.size() - tail.size()), tail) << "README quotes: " << quote;
    std::ifstream metrics(dir + "/runs/chirp/metrics.json");
    std::stringstream m;
    m << metrics.rdbuf();
    const auto json = nlohmann::json::parse(m.str());
    char j2Value[32];
    std::snprintf(j2Value, sizeof j2Value, "%.2f %%", json.at("J2_nrms_percent").get<double>());
    EXPECT_EQ(j2Quoted, j2Value) << "README: " << j2Text;
    fs::remove_all(dir);
}

namespace {

/// The command between the backticks opening at `from` (without "vrths ") and where its text ends.
std::pair<std::string, size_t> commandAt(const std::string& text, size_t from) {
    const size_t end = text.find('`', from + 1);
    std::string command = text.substr(from + 1, end - from - 1);
    if (command.rfind("vrths ", 0) == 0) command = command.substr(6);
    return {command, end + 1};
}

/// Every figure of `text` followed by `unit` ("2.63 %", "0.061 s").
std::vector<std::string> quoted(const std::string& text, const std::string& unit) {
    const std::regex figure("(\\d+(?:\\.\\d+)?) " + unit + "(?![A-Za-z])");
    std::vector<std::string> found;
    for (std::sregex_iterator m(text.begin(), text.end(), figure), end; m != end; ++m)
        found.push_back((*m)[1].str() + " " + unit);
    return found;
}

/// The summary `vrths ARGS` prints (run in a fresh directory, exit 0 expected).
std::string summaryOf(const std::string& args) {
    const std::string dir = test::tempPath("results_car_run");
    fs::remove_all(dir);
    std::string out, err;
    EXPECT_EQ(test::runVrths(args + " --out " + dir, &err, &out), 0) << args << "\n" << err;
    fs::remove_all(dir);
    return trim(out);
}

}  // namespace

TEST(DocsReadme, TheCarsCouplingCommandsPrintTheFiguresResultsQuotes) {
    // RESULTS.md: "`vrths chirp --specimen car … --chirp.table 1 …` drives table 1
    // alone … moves A % …, the other bogie's B % and C % ([OUTPUTS.md…); the same
    // with `--chirp.signal step …` (a 1 mm step) D % and E % of the step at their
    // peaks (T1 s and T2 s), all of them back at 0": each figure is printed.
    std::string text = sourceFile("docs/RESULTS.md");
    std::replace(text.begin(), text.end(), '\n', ' ');
    const size_t at = text.find("`vrths chirp --specimen car");
    ASSERT_NE(at, std::string::npos);
    const auto [chirp, afterChirp] = commandAt(text, at);
    const size_t cited = text.find("([OUTPUTS.md]", afterChirp);
    ASSERT_NE(cited, std::string::npos);
    const std::vector<std::string> coupling = quoted(text.substr(afterChirp, cited - afterChirp), "%");
    EXPECT_GE(coupling.size(), 3u) << "table 2's and the other bogie's two";
    const std::string printed = summaryOf(chirp);
    for (const auto& f : coupling)
        EXPECT_NE(printed.find(" " + f), std::string::npos) << f << ": " << printed;

    const size_t with = text.find("same with `", cited);
    ASSERT_NE(with, std::string::npos);
    const auto [step, afterStep] = commandAt(text, with + std::string("same with ").size());
    const size_t back = text.find("back at 0", afterStep);
    ASSERT_NE(back, std::string::npos);
    const std::string prose = text.substr(afterStep, back - afterStep);
    const std::vector<std::string> peaks = quoted(prose, "%"), times = quoted(prose, "s");
    EXPECT_GE(peaks.size(), 2u);
    EXPECT_GE(times.size(), 2u);
    const std::string stepPrinted = summaryOf(chirp + " " + step);
    for (const auto& f : peaks)
        EXPECT_NE(stepPrinted.find(" " + f), std::string::npos) << f << ": " << stepPrinted;
    for (const auto& t : times)
        EXPECT_NE(stepPrinted.find(" at " + t), std::string::npos) << t << ": " << stepPrinted;
}

TEST(DocsReadme, TheCarsModesAreWhatVrthsModesPrints) {
    const std::string text = sourceFile("docs/RESULTS.md");
    const std::string prompt = "$ vrths modes --specimen car\n";
    const size_t at = text.find(prompt);
    ASSERT_NE(at, std::string::npos);
    const size_t from = at + prompt.size();
    const std::string block = text.substr(from, text.find("```", from) - from);
    std::string out;
    ASSERT_EQ(test::runVrths("modes --specimen car", nullptr, &out), 0);
    std::istringstream quotedLines(block), printedLines(out);
    std::string q, p;
    int lines = 0;
    while (std::getline(quotedLines, q)) {
        ASSERT_TRUE(std::getline(printedLines, p)) << "RESULTS.md quotes more lines than printed: " << q;
        EXPECT_EQ(trim(q), trim(p));
        ++lines;
    }
    EXPECT_EQ(lines, 8);  // the title, the header and the six modes
}

TEST(DocsReadme, Fig7sCommandRunsEachControllerOfItsTable) {
    const std::string text = sourceFile("docs/RESULTS.md");
    const size_t fig = text.find("**Fig. 7");
    ASSERT_NE(fig, std::string::npos);
    const std::string note =
        "`standard-sampled` runs on the reference engine only:\nadd `--engine reference`";
    const size_t table = text.find("\n|", fig);
    ASSERT_NE(table, std::string::npos);
    const bool noted = text.substr(fig, table - fig).find(note) != std::string::npos;
    std::istringstream rows(text.substr(table + 1));
    std::string row;
    int controllers = 0;
    while (std::getline(rows, row) && row.rfind("|", 0) == 0) {
        if (row.rfind("| `", 0) != 0) continue;  // the header and its rule
        const std::string name = row.substr(3, row.find('`', 3) - 3);
        const std::vector<std::string> documented{"vbi", "--controller", name, "--compare-standard"};
        std::vector<std::string> withNote = documented;
        if (name == "standard-sampled") {
            // The note is needed (the default engine refuses it) and enough.
            EXPECT_TRUE(noted) << "Fig. 7's heading must say: " << note;
            EXPECT_NE(errorOf(documented).find("standard-sampled"), std::string::npos);
            withNote.insert(withNote.end(), {"--engine", "reference"});
        }
        EXPECT_EQ(errorOf(withNote), "") << name;
        ++controllers;
    }
    EXPECT_EQ(controllers, 5);  // none, outer, drc, dob, standard-sampled
}

namespace {

/// GitHub's anchor of a heading: lower case, every character but letters,
/// digits, '_', '-' and ' ' dropped, spaces made '-'. The headings' only
/// non-ASCII characters are dashes and arrows, which GitHub drops too.
std::string anchorOf(const std::string& heading) {
    std::string a;
    for (unsigned char c : trim(heading)) {
        if (std::isalnum(c) || c == '_' || c == '-') a += static_cast<char>(std::tolower(c));
        if (c == ' ') a += '-';
    }
    return a;
}

/// The text of a Markdown file without its fenced blocks, and its headings' anchors.
struct Page {
    std::string prose;
    std::set<std::string> anchors;
};

Page pageOf(const fs::path& file) {
    std::ifstream in(file);
    Page page;
    std::map<std::string, int> seen;
    bool fenced = false;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("```", 0) == 0) {
            fenced = !fenced;
            continue;
        }
        if (fenced) continue;
        page.prose += line + "\n";
        if (line.rfind("#", 0) == 0) {
            const std::string a = anchorOf(line.substr(line.find_first_not_of('#')));
            const int n = seen[a]++;  // GitHub numbers a repeated heading's anchor
            page.anchors.insert(n == 0 ? a : a + "-" + std::to_string(n));
        }
    }
    return page;
}

}  // namespace

TEST(DocsReadme, EveryRelativeLinkOfReadmeAndDocsNamesAFileAndAHeadingThatExist) {
    const fs::path root = test::sourceDir();
    std::vector<fs::path> files{root / "README.md"};
    for (const auto& e : fs::directory_iterator(root / "docs"))
        if (e.path().extension() == ".md") files.push_back(e.path());
    ASSERT_TRUE(std::find(files.begin(), files.end(), root / "docs" / "RESULTS.md") != files.end());
    const std::regex link(R"(\]\(([^)\s]+)\))");
    int checked = 0, anchored = 0;
    for (const auto& file : files) {
        const Page page = pageOf(file);
        for (std::sregex_iterator m(page.prose.begin(), page.prose.end(), link), end; m != end; ++m) {
            const std::string target = (*m)[1];
            if (target.find("://") != std::string::npos || target.rfind("mailto:", 0) == 0) continue;
            const size_t hash = target.find('#');
            const std::string path = target.substr(0, hash);
            const fs::path to = path.empty() ? file : (file.parent_path() / path).lexically_normal();
            const std::string where = fs::relative(file, root).string() + ": " + target;
            ++checked;
            if (!fs::exists(to)) {
                ADD_FAILURE() << where << " names no file";
                continue;
            }
            if (hash == std::string::npos || to.extension() != ".md") continue;
            EXPECT_EQ(pageOf(to).anchors.count(target.substr(hash + 1)), 1u) << where << " names no heading";
            ++anchored;
        }
    }
    EXPECT_GE(checked, 100);
    EXPECT_GE(anchored, 30);
}
