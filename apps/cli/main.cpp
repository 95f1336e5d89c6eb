// vrths: the command-line front end. Wires the libraries together; every
// command's work lives in Runs.cpp.
#include "Cli.h"
#include "RenderCommands.h"
#include "Runs.h"
#include "Bench.h"
#include "Sweep.h"
#include "controllers/loop/Interrupt.h"
#include "models/Text.h"

#include <cstdio>
#include <exception>
#include <iostream>

int main(int argc, char** argv) {
    using namespace vrths;
    try {
        const CommandLine cl = parseCommandLine(std::vector<std::string>(argv, argv + argc));
        if (cl.help || cl.command == "help") {
            std::cout << helpText(cl.command);
            return kExitOk;
        }
        if (cl.command == "config") {
            std::cout << cl.config.toIni();
            return kExitOk;
        }
        if (cl.command == "controllers") return listControllersCommand(cl);
        // Runs stop cleanly on SIGINT/SIGTERM and still write their outputs.
        if (cl.command == "chirp" || cl.command == "vbi" || cl.command == "robustness") installInterruptHandlers();
        if (cl.command == "chirp") return runChirpCommand(cl);
        if (cl.command == "vbi") return runVbiCommand(cl);
        if (cl.command == "robustness") return runRobustnessCommand(cl);
        if (cl.command == "design") return designCommand(cl);
        if (cl.command == "sweep") return sweepCommand(cl, argc, argv);
        if (cl.command == "bench") return benchCommand(cl, cl.json);
        if (cl.command == "render") return renderCommand(cl);
        if (cl.command == "plot") return plotCommand(cl);
        if (cl.command == "study") return studyCommand(cl, std::vector<std::string>(argv, argv + argc));
        std::fprintf(stderr, "vrths: command '%s' is not implemented\n", cl.command.c_str());
        return kExitError;
    } catch (const ConfigError& e) {
        std::fprintf(stderr, "vrths: %s\n", oneLine(e.what()).c_str());
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "vrths: error: %s\n", oneLine(e.what()).c_str());
        return kExitError;
    }
}
