// README.md's commands cannot drift from the binary: every `vrths` line of
// its sh blocks, and Fig. 7's command for each controller of its table, is
// read by the binary's own parser and, for a chirp or vbi run, its case is
// built: every check a run makes before it writes anything (an unknown
// option, an option of another command, a controller an engine does not
// run). The runs themselves take minutes; the figures are the study's
// (docs/FIGURES.md). README's Python block runs in tests/python/
// test_readme.py, its MATLAB block in tests/octave/test_toolbox.m.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "TestSupport.h"
#include "apps/cli/Cli.h"
#include "apps/runs/Run.h"
#include "models/Text.h"

using namespace vrths;
namespace fs = std::filesystem;

namespace {

std::string readme() {
    std::ifstream in(test::sourceDir() / "README.md");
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

}  // namespace

TEST(DocsReadme, EveryCommandLineOfItsShellBlocksPassesTheChecksOfARun) {
    std::istringstream in(readme());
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
            EXPECT_EQ(errorOf(words), "") << line;
            ++checked;
        }
    });
    EXPECT_GE(checked, 8);  // the first run's five, the lab loop's four, less none
}

TEST(DocsReadme, Fig7sCommandRunsEachControllerOfItsTable) {
    const std::string text = readme();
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
