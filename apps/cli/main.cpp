// vrths: the command-line front end. Parses the options and runs the
// command through the command table (Commands.cpp); every run goes through
// the run API (apps/runs).
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>

#include "Cli.h"
#include "Runs.h"
#include "controllers/loop/Interrupt.h"

int main(int argc, char** argv) {
    using namespace vrths;
    // A file over the size limit (ulimit -f) fails its write with EFBIG, which
    // is reported like a full disk, instead of killing the process unseen.
    std::signal(SIGXFSZ, SIG_IGN);
    try {
        const CommandLine cl = parseCommandLine(std::vector<std::string>(argv, argv + argc));
        if (cl.version) {
            std::cout << versionText();
            return kExitOk;
        }
        if (cl.help) {
            std::cout << helpText(cl.command);
            return kExitOk;
        }
        const CommandSpec* command = findCommand(cl.command);
        if (!command) throw ConfigError("unknown command '" + cl.command + "'");
        for (const auto& w : cl.warnings) std::fprintf(stderr, "vrths: warning: %s\n", w.c_str());
        // Runs stop cleanly on SIGINT/SIGTERM and still write their outputs.
        if (cl.command == "chirp" || cl.command == "vbi" || cl.command == "robustness" ||
            cl.command == "study" || cl.command == "excite" || cl.command == "tune" ||
            cl.command == "serve" || cl.command == "seismic")
            installInterruptHandlers();
        return command->run(cl, argc, argv);
    } catch (const std::exception& e) {
        const Failure f = failureOf(e);
        std::fprintf(stderr, "%s\n", f.message.c_str());
        return f.status;
    }
}
