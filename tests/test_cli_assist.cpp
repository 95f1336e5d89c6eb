// A CLI that helps (issue 27 item 4): an unknown option, key, command or
// controller is refused with the nearest known name (models/Text.h's one
// edit distance), progress shows on a terminal only, with an ETA, and the
// bash completion script and the man page are made from the command table.
#include <filesystem>
#include <fstream>
#include <iterator>

#include "TestSupport.h"
#include "apps/cli/Cli.h"
#include "models/Text.h"

namespace vrths::test {

namespace {

std::string slurpFile(const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

/// What the bash completion function offers for the words (the last one
/// being completed), the script sourced from `vrths completion`.
std::string complete(const std::string& words) {
    const std::string script = tempPath("completion.bash");
    std::string text;
    EXPECT_EQ(runVrths("completion", nullptr, &text), 0);
    std::ofstream(script) << text;
    const std::string out = tempPath("completion.out");
    const std::string cmd = "bash -c 'source " + script + "; COMP_WORDS=(" + words +
                            "); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); _vrths; echo ${COMPREPLY[@]}' >" + out;
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    text = slurpFile(out);
    std::filesystem::remove(script);
    std::filesystem::remove(out);
    return trim(text);
}

}  // namespace

// Distances counted by hand: one edit each for a dropped, a doubled, a
// changed letter and two swapped neighbours; kitten -> sitting is the
// textbook 3 (k->s, e->i, +g).
TEST(EditDistance, CountsSingleCharacterEdits) {
    EXPECT_EQ(editDistance("controler", "controller"), 1u);
    EXPECT_EQ(editDistance("controllerr", "controller"), 1u);
    EXPECT_EQ(editDistance("table.kd", "table.kp"), 1u);
    EXPECT_EQ(editDistance("contorller", "controller"), 1u);
    EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
    EXPECT_EQ(editDistance("", "abc"), 3u);
    EXPECT_EQ(editDistance("abc", "abc"), 0u);
    EXPECT_EQ(editDistance("ca", "abc"), 3u);  // no substring is edited twice (optimal string alignment)
}

TEST(EditDistance, SuggestsOnlyANearName) {
    const std::vector<std::string> controllers{"none", "outer", "drc", "dob", "drc-preview"};
    EXPECT_EQ(nearestName("drx", controllers), "drc");
    EXPECT_EQ(nearestName("outr", controllers), "outer");
    EXPECT_EQ(nearestName("xyz", controllers), "");  // 3 edits from every name: not a slip
    EXPECT_EQ(nearestName("drc", controllers), "");  // a known name is no suggestion
    // Judged after the shared start: 3 edits of "nope" are not a slip, 1 of "kpp" is.
    EXPECT_EQ(editDistance("table.nope", "table.kp"), 3u);
    EXPECT_EQ(nearestName("table.nope", {"table.kp"}), "");
    EXPECT_EQ(nearestName("table.kpp", {"table.kp"}), "table.kp");
    EXPECT_EQ(nearestName("xontroller", {"controller"}), "controller");
    // Of equally near names the first listed wins (the command's own first).
    EXPECT_EQ(nearestName("dxb", {"dob", "drb"}), "dob");
    EXPECT_EQ(didYouMean("optimzer", {"optimizer"}, "--"), " \u2014 did you mean '--optimizer'?");
    EXPECT_EQ(didYouMean("zzzz", {"optimizer"}), "");
}

// Each bad name: exit 2, one line naming it and the nearest known one,
// nothing written.
TEST(CliSuggestions, UnknownOptionKeyCommandAndController) {
    const std::string dir = tempPath("suggest_out");
    std::filesystem::remove_all(dir);
    const auto refused = [&dir](const std::string& args) {
        std::string err;
        EXPECT_EQ(runVrths(args + " --out " + dir, &err), 2) << args;
        EXPECT_FALSE(std::filesystem::exists(dir)) << args;
        return err;
    };
    EXPECT_EQ(refused("chirp --optimzer sbplx"),
              "vrths: unknown option '--optimzer' \u2014 did you mean '--optimizer'?\n");
    EXPECT_EQ(refused("chirp --controler drc"),
              "vrths: unknown key 'controler' \u2014 did you mean 'controller'?\n");
    EXPECT_EQ(refused("chirp --table.kpp 1"),
              "vrths: unknown key 'table.kpp' \u2014 did you mean 'table.kp'?\n");
    EXPECT_EQ(refused("chirp --zzzzzzzz 1"), "vrths: unknown key 'zzzzzzzz'\n");
    // key=value is not an option: the same help instead of a silent drop.
    EXPECT_EQ(refused("chirp controler=drc"),
              "vrths: unknown key 'controler' \u2014 did you mean 'controller'?\n");
    EXPECT_EQ(refused("chirp controller=drc"),
              "vrths: unexpected argument 'controller=drc' \u2014 did you mean '--controller drc'?\n");
    EXPECT_EQ(
        refused("chirp --engine refrence"),
        "vrths: invalid value 'refrence' for engine: expected one of simbody|reference \u2014 did you mean "
        "'reference'?\n");
    EXPECT_EQ(refused("chrp"),
              "vrths: unknown command 'chrp' (commands: chirp, vbi, serve, sweep, robustness, "
              "tune, excite, identify, design, modes, seismic, bench, render, plot, track, study, config, "
              "controllers, completion, man, help) \u2014 did you mean 'chirp'?\n");
    EXPECT_EQ(
        refused("chirp --controller drx --engine reference --chirp.duration 0.1"),
        "vrths: invalid value 'drx' for controller: unknown controller (registered: none, outer, drc, dob, "
        "drc-preview, pi-lead) \u2014 did you mean 'drc'?\n");
    const std::string ini = tempPath("suggest.ini");
    std::ofstream(ini) << "[table]\nkp = 0.2\n[run]\ncontroler = drc\n";
    std::ofstream(ini + "2") << "controler = drc\n";
    EXPECT_EQ(refused("chirp --config " + ini + "2"),
              "vrths: unknown key 'controler' (" + ini + "2:1) \u2014 did you mean 'controller'?\n");
    EXPECT_EQ(refused("chirp --config " + ini), "vrths: unknown key 'run.controler' (" + ini + ":4)\n");
    std::filesystem::remove(ini);
    std::filesystem::remove(ini + "2");
}

// In a pipe (the tests' stderr is a file) the long commands print their
// results and no progress; on a terminal (a pty through script(1)) a
// progress line with an ETA.
TEST(CliProgress, QuietInAPipeWithAnEtaOnATerminal) {
    const std::string dir = tempPath("progress_out");
    std::string err, out;
    ASSERT_EQ(runVrths("robustness --samples 12 --chirp.duration 2 --out " + dir, &err, &out), 0) << err;
    EXPECT_EQ(err, "");
    EXPECT_NE(out.find("interlock trips: 0 of 12"), std::string::npos) << out;
    ASSERT_EQ(
        runVrths("tune --controller drc --budget 6 --chirp.duration 1 --out " + dir + "_tune", &err, &out), 0)
        << err;
    EXPECT_EQ(err, "");
    EXPECT_NE(out.find("6 evaluations"), std::string::npos) << out;
    if (std::system("command -v script >/dev/null") != 0) GTEST_SKIP() << "no script(1) for a pty";
    const std::string tty = tempPath("progress.tty");
    const std::string cmd = "script -qec '" + std::string(VRTHS_BINARY) +
                            " robustness --samples 12 --chirp.duration 2 --out " + dir + "' /dev/null >" +
                            tty;
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const std::string shown = slurpFile(tty);
    EXPECT_NE(shown.find("robustness: 1 / 12 perturbed plants (  8 %)"), std::string::npos) << shown;
    EXPECT_NE(shown.find(", ETA "), std::string::npos) << shown;
    EXPECT_NE(shown.find("robustness: 12 / 12 perturbed plants (100 %)"), std::string::npos) << shown;
    std::filesystem::remove_all(dir);
    std::filesystem::remove_all(dir + "_tune");
    std::filesystem::remove(tty);
}

TEST(CliCompletion, OffersCommandsOptionsKeysAndControllers) {
    EXPECT_EQ(complete("vrths ch"), "chirp");
    EXPECT_EQ(complete("vrths co"), "config controllers completion");  // the table's order
    EXPECT_EQ(complete("vrths chirp --controller d"), "drc dob drc-preview");
    EXPECT_EQ(complete("vrths vbi --controller standard"), "standard standard-sampled");
    EXPECT_EQ(complete("vrths chirp --engine = r"), "reference");  // --engine=r, split by bash
    EXPECT_EQ(complete("vrths tune --opti"), "--optimizer");
    EXPECT_EQ(complete("vrths chirp --opti"), "");  // an option of tune only
    EXPECT_EQ(complete("vrths chirp --table.k"), "--table.kp");
    EXPECT_EQ(complete("vrths chirp --table.kp 0.2 --ren"), "--render");
    EXPECT_EQ(complete("vrths chirp --table.kp 0"), "");  // a value: nothing to offer
    // Every command of the table.
    std::string all;
    for (const CommandSpec& c : commands()) all += (all.empty() ? "" : " ") + c.name;
    EXPECT_EQ(complete("vrths \"\""), all);
}

// Piped, `vrths man` is the roff source; on a terminal (a pty through
// script(1)) it is formatted by man(1): the roff requests are gone.
TEST(CliManual, ManIsFormattedOnATerminalAndRoffInAPipe) {
    std::string page;
    ASSERT_EQ(runVrths("man", nullptr, &page), 0);
    EXPECT_NE(page.find(".TH VRTHS 1"), std::string::npos);
    if (std::system("command -v script >/dev/null && command -v man >/dev/null") != 0)
        GTEST_SKIP() << "no script(1) or man(1)";
    const std::string tty = tempPath("man.tty");
    const std::string cmd = "MANPAGER=cat PAGER=cat MANWIDTH=80 script -qec '" + std::string(VRTHS_BINARY) +
                            " man' /dev/null >" + tty;
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const std::string shown = slurpFile(tty);
    EXPECT_EQ(shown.find(".TH"), std::string::npos) << shown.substr(0, 400);
    EXPECT_EQ(shown.find("\n.B "), std::string::npos) << shown.substr(0, 400);
    EXPECT_NE(shown.find("VRTHS(1)"), std::string::npos) << shown.substr(0, 400);
    std::filesystem::remove(tty);
}

TEST(CliManual, ManPageListsEveryCommandOptionAndKey) {
    std::string page;
    ASSERT_EQ(runVrths("man", nullptr, &page), 0);
    EXPECT_EQ(page.find(".TH VRTHS 1"), page.find(".TH"));
    for (const CommandSpec& c : commands())
        EXPECT_NE(page.find("\n.B " + c.name + "\n"), std::string::npos) << c.name;
    EXPECT_NE(page.find(".BI \\-\\-controller \" V\"\n"), std::string::npos);
    EXPECT_NE(page.find(".BI \\-\\-optimizer \" NAME\"\n"), std::string::npos);
    EXPECT_NE(page.find(".BI \\-\\-table.kp \" V\"\n"), std::string::npos);
    // No line starts with a roff control character it did not mean.
    for (const std::string& line : split(page, '\n'))
        if (!line.empty() && (line[0] == '.' || line[0] == '\''))
            EXPECT_TRUE(line.rfind(".TH", 0) == 0 || line.rfind(".SH", 0) == 0 || line.rfind(".TP", 0) == 0 ||
                        line.rfind(".B", 0) == 0 || line.rfind(".PP", 0) == 0 || line.rfind(".RI", 0) == 0 ||
                        line.rfind(".I ", 0) == 0 || line.rfind(".br", 0) == 0 ||
                        line.rfind(".\\\"", 0) == 0 || line == ".nf" || line == ".fi")
                << line;
}

}  // namespace vrths::test
