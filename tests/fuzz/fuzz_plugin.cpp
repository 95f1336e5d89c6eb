// Fuzz harness of the plug-in loader's checks (controllers/Controller.h
// validateControllerInfo, which ControllerRegistry::add runs on every
// registration, and controllers/Plugin.h loadPlugin on a file that is not a
// library). The input is a registration as text, one field per line:
//   name=N            desc=D           factory=0 (none; default: one)
//   param=KEY|TYPE|DEFAULT|CHECK|UNIT|HELP|CHOICE,CHOICE,...
//         TYPE r(eal) i(nt) l(ist) c(hoice) t(ext); CHECK n(one) p(ositive) z (non-negative) e (non-empty)
//   tunable=NAME|lin or log|LOWER|UPPER|MAX_RATE_FRACTION|UNIT|HELP|0 (no get/set)
// or "file:" and the bytes of a file given to loadPlugin (not an ELF file:
// dlopen is glibc's, not fuzzed here). Either is accepted or refused with a
// ConfigError of one short printable line.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "FuzzSupport.h"
#include "controllers/Controller.h"
#include "controllers/NoneController.h"
#include "controllers/Plugin.h"

using namespace vrths;

namespace {

std::vector<std::string> fields(const std::string& text) {
    std::vector<std::string> out;
    std::string f;
    std::istringstream in(text);
    while (std::getline(in, f, '|')) out.push_back(f);
    return out;
}

std::string field(const std::vector<std::string>& f, size_t i) { return i < f.size() ? f[i] : std::string(); }

ParamSpec paramOf(const std::string& text) {
    const auto f = fields(text);
    ParamSpec p;
    p.key = field(f, 0);
    const std::string type = field(f, 1), check = field(f, 3);
    p.type = type == "i"   ? ParamType::Int
             : type == "l" ? ParamType::RealList
             : type == "c" ? ParamType::Choice
             : type == "t" ? ParamType::Text
                           : ParamType::Real;
    p.defaultValue = field(f, 2);
    p.check = check == "p"   ? ParamCheck::Positive
              : check == "z" ? ParamCheck::NonNegative
              : check == "e" ? ParamCheck::NonEmpty
                             : ParamCheck::None;
    p.unit = field(f, 4);
    p.help = field(f, 5);
    std::istringstream choices(field(f, 6));
    for (std::string c; std::getline(choices, c, ',');) p.choices.push_back(c);
    return p;
}

TunableParam tunableOf(const std::string& text) {
    const auto f = fields(text);
    TunableParam t;
    t.name = field(f, 0);
    t.scale = field(f, 1) == "log" ? TuneScale::Log : TuneScale::Linear;
    t.lower = std::strtod(field(f, 2).c_str(), nullptr);
    t.upper = std::strtod(field(f, 3).c_str(), nullptr);
    t.maxRateFraction = std::strtod(field(f, 4).c_str(), nullptr);
    t.unit = field(f, 5);
    t.help = field(f, 6);
    if (field(f, 7) != "0") {
        t.get = [](const Config&) { return 0.0; };
        t.set = [](Config&, double) {};
    }
    return t;
}

void checkLoad(const uint8_t* data, size_t size) {
    static fuzz::InputFile file("plugin.so");
    if (size >= 4 && data[0] == 0x7f && data[1] == 'E' && data[2] == 'L' && data[3] == 'F') return;
    try {
        loadPlugin(file.write(data, size));
        fuzz::violated("a file that is no ELF loaded as a plug-in", file.path());
    } catch (const ConfigError& e) {
        fuzz::checkMessage(e.what());
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    ControllerRegistry::instance();  // the built-ins' keys are declared
    const std::string text(reinterpret_cast<const char*>(data), size);
    if (text.rfind("file:", 0) == 0) {
        checkLoad(data + 5, size - 5);
        return 0;
    }
    ControllerInfo info;
    info.factory = [](const ControllerContext&) { return std::make_unique<NoneController>(); };
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        const auto eq = line.find('=');
        const std::string tag = line.substr(0, eq),
                          value = eq == std::string::npos ? "" : line.substr(eq + 1);
        if (tag == "name")
            info.name = value;
        else if (tag == "desc")
            info.description = value;
        else if (tag == "factory" && value == "0")
            info.factory = nullptr;
        else if (tag == "param")
            info.parameters.push_back(paramOf(value));
        else if (tag == "tunable")
            info.tunables.push_back(tunableOf(value));
        else if (tag == "specimen")
            info.usesSpecimen = value == "1";
    }
    try {
        validateControllerInfo(info);
        // Accepted: every default is a value its key takes, every name a word.
        for (const auto& p : info.parameters) checkParameterValue(p, p.defaultValue);
        fuzz::checkMessage(info.name);
    } catch (const ConfigError& e) {
        fuzz::checkMessage(e.what());
    } catch (const std::exception& e) {
        fuzz::violated("validateControllerInfo threw something else than ConfigError", e.what());
    }
    return 0;
}
