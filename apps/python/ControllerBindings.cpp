// The controllers from Python: the Measurement a Python controller gets,
// the registry's controllers and standard models, controller plug-ins.
#include <dlfcn.h>

#include <mutex>

#include "Module.h"
#include "controllers/Controller.h"
#include "controllers/Plugin.h"

namespace vrths::python {

namespace {

/// {name: {description, uses_specimen_knowledge, tunables, kind}}: what
/// `vrths controllers` and `vrths controllers --tunables` print, the
/// tunables' upper bounds at the configuration's control.rate_hz.
py::dict controllers(py::object config, py::kwargs kw) {
    const double rateHz = makeConfig(config, kw).cfg.getReal("control.rate_hz");
    py::dict d;
    for (const auto& c : ControllerRegistry::instance().all()) {
        py::list tunables;
        for (const auto& t : c.tunables) {
            py::dict x;
            x["name"] = t.name;
            x["scale"] = t.scale == TuneScale::Log ? "log" : "linear";
            x["lower"] = t.lower;
            x["upper"] = t.upperAt(rateHz);
            x["unit"] = t.unit;
            x["help"] = t.help;
            tunables.append(x);
        }
        py::dict x;
        x["description"] = c.description;
        x["uses_specimen_knowledge"] = c.usesSpecimen;
        x["tunables"] = tunables;
        x["kind"] = "controller";
        d[py::str(c.name)] = x;
    }
    for (const StandardModelInfo& s : standardModels()) {
        py::dict x;
        x["description"] = s.description;
        x["uses_specimen_knowledge"] = false;
        x["tunables"] = py::list();
        x["kind"] = "standard model";
        d[s.name] = x;
    }
    return d;
}

/// Makes the module's symbols global, so a plug-in resolves the registry
/// from it as from the vrths binary (Python loads extensions RTLD_LOCAL).
void loadPluginFromPython(const std::string& path) {
    static std::once_flag global;
    std::call_once(global, [] {
        Dl_info self{};
        if (dladdr(reinterpret_cast<void*>(&loadPluginFromPython), &self) && self.dli_fname)
            dlopen(self.dli_fname, RTLD_NOW | RTLD_GLOBAL | RTLD_NOLOAD);
    });
    loadPlugin(path);
}

}  // namespace

void bindMeasurement(py::module_& m) {
    py::class_<Measurement>(m, "Measurement", "The sensor readings a controller gets at a sample (SI units).")
        .def_readonly("t", &Measurement::t, "sample time [s]")
        .def_readonly("x_table", &Measurement::x_table, "platen displacement [m]")
        .def_readonly("a_table", &Measurement::a_table, "platen acceleration [m/s^2]")
        .def_readonly("F_actuator", &Measurement::F_actuator, "actuator force [N]")
        .def_readonly("a_masses", &Measurement::a_masses,
                      "sprung-mass accelerations, wheel set upward [m/s^2]")
        .def("__repr__", [](const Measurement& y) {
            return "Measurement(t=" + std::to_string(y.t) + ", x_table=" + std::to_string(y.x_table) + ")";
        });
}

void bindControllers(py::module_& m) {
    m.def("controllers", &controllers, py::arg("config") = py::none(),
          R"(The registered table controllers and the standard models (`vrths controllers`,
`vrths controllers --tunables`), in the CLI's order: {name: {"description": str,
"uses_specimen_knowledge": bool, "tunables": [{"name", "scale" ('log'|'linear'),
"lower", "upper" (at the configuration's control.rate_hz), "unit", "help"}],
"kind": 'controller' | 'standard model'}}. config/keys as for chirp().)");
}

void bindPlugins(py::module_& m) {
    m.def("load_plugin", &loadPluginFromPython, py::arg("path"),
          "Loads a controller plug-in (PATH.so, as `--plugin`): its controllers and keys become usable.");
}

}  // namespace vrths::python
