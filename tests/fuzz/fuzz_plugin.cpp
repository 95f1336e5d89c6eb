// Fuzz harness of the plug-in loader's checks: the C ABI's table a plug-in
// returns (controllers/plugin/vrths_plugin.h) read into a registration
// (controllers/Plugin.h pluginControllerInfo: the ABI version, the table's
// size, its pointers) and the checks of that registration
// (controllers/Controller.h validateControllerInfo, which
// ControllerRegistry::add runs on every registration), and loadPlugin on a
// file that is not a library. The input is a table as text, one field per
// line:
//   name=N            desc=D           factory=0 (no create)   specimen=1
//   abi=A (abi_version; default the host's)   size=S (struct_size; default sizeof)
//   param=KEY|TYPE|DEFAULT|CHECK|UNIT|HELP|CHOICE,CHOICE,...
//         TYPE r(eal) i(nt) l(ist) c(hoice) t(ext), any other letter an
//         unknown type; CHECK n(one) p(ositive) z (non-negative) e (non-empty)
//   tunable=NAME|lin or log|LOWER|UPPER|MAX_RATE_FRACTION|UNIT|HELP
// or "file:" and the bytes of a file given to loadPlugin (not an ELF file:
// dlopen is glibc's, not fuzzed here). Either is accepted or refused with a
// ConfigError of one short printable line.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "FuzzSupport.h"
#include "controllers/Controller.h"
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

/// The C table of a registration and the storage its pointers point into.
struct Table {
    std::deque<std::string> strings;  // a deque: the c_str() pointers stay where they are
    std::vector<std::vector<const char*>> choices;
    std::vector<vrths_param> params;
    std::vector<vrths_tunable> tunables;
    vrths_plugin plugin{};

    const char* keep(const std::string& s) {
        strings.push_back(s);
        return strings.back().c_str();
    }
};

vrths_param paramOf(Table& table, const std::string& text) {
    const auto f = fields(text);
    vrths_param p{};
    p.key = table.keep(field(f, 0));
    const std::string type = field(f, 1), check = field(f, 3);
    p.type = type == "r" || type.empty() ? VRTHS_PARAM_REAL
             : type == "i"               ? VRTHS_PARAM_INT
             : type == "l"               ? VRTHS_PARAM_REAL_LIST
             : type == "c"               ? VRTHS_PARAM_CHOICE
             : type == "t"               ? VRTHS_PARAM_TEXT
                                         : int32_t(static_cast<unsigned char>(type[0]));
    p.default_value = table.keep(field(f, 2));
    p.check = check == "p"   ? VRTHS_CHECK_POSITIVE
              : check == "z" ? VRTHS_CHECK_NON_NEGATIVE
              : check == "e" ? VRTHS_CHECK_NON_EMPTY
                             : VRTHS_CHECK_NONE;
    p.unit = table.keep(field(f, 4));
    p.help = table.keep(field(f, 5));
    std::vector<const char*> choices;
    std::istringstream in(field(f, 6));
    for (std::string c; std::getline(in, c, ',');) choices.push_back(table.keep(c));
    table.choices.push_back(std::move(choices));
    p.n_choices = uint32_t(table.choices.back().size());
    return p;
}

vrths_tunable tunableOf(Table& table, const std::string& text) {
    const auto f = fields(text);
    vrths_tunable t{};
    t.name = table.keep(field(f, 0));
    t.scale = field(f, 1) == "log" ? VRTHS_TUNE_LOG : VRTHS_TUNE_LINEAR;
    t.lower = std::strtod(field(f, 2).c_str(), nullptr);
    t.upper = std::strtod(field(f, 3).c_str(), nullptr);
    t.max_rate_fraction = std::strtod(field(f, 4).c_str(), nullptr);
    t.unit = table.keep(field(f, 5));
    t.help = table.keep(field(f, 6));
    return t;
}

vrths_status noCreate(const vrths_context*, void**, char*, uint32_t) { return VRTHS_FAILED; }
void noDestroy(void*) {}
vrths_status noUpdate(void*, double, const vrths_measurement*, double*, char*, uint32_t) {
    return VRTHS_FAILED;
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
    Table table;
    vrths_plugin& t = table.plugin;
    t.abi_version = VRTHS_PLUGIN_ABI_VERSION;
    t.struct_size = sizeof(vrths_plugin);
    t.create = noCreate;
    t.destroy = noDestroy;
    t.update = noUpdate;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        const auto eq = line.find('=');
        const std::string tag = line.substr(0, eq),
                          value = eq == std::string::npos ? "" : line.substr(eq + 1);
        if (tag == "name")
            t.name = table.keep(value);
        else if (tag == "desc")
            t.description = table.keep(value);
        else if (tag == "factory" && value == "0")
            t.create = nullptr;
        else if (tag == "abi")
            t.abi_version = uint32_t(std::strtoul(value.c_str(), nullptr, 10));
        else if (tag == "size")
            t.struct_size = uint32_t(std::strtoul(value.c_str(), nullptr, 10));
        else if (tag == "param")
            table.params.push_back(paramOf(table, value));
        else if (tag == "tunable")
            table.tunables.push_back(tunableOf(table, value));
        else if (tag == "specimen")
            t.uses_specimen = value == "1";
    }
    for (size_t i = 0; i < table.params.size(); ++i) table.params[i].choices = table.choices[i].data();
    t.params = table.params.data();
    t.n_params = uint32_t(table.params.size());
    t.tunables = table.tunables.data();
    t.n_tunables = uint32_t(table.tunables.size());
    try {
        const ControllerInfo info = pluginControllerInfo(&t, "fuzz.so");
        validateControllerInfo(info);
        // Accepted: every default is a value its key takes, every name a word.
        for (const auto& p : info.parameters) checkParameterValue(p, p.defaultValue);
        fuzz::checkMessage(info.name);
    } catch (const ConfigError& e) {
        fuzz::checkMessage(e.what());
    } catch (const std::exception& e) {
        fuzz::violated("the plug-in's table was refused with something else than ConfigError", e.what());
    }
    return 0;
}
