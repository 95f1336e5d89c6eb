/*
 * The C ABI of a vrths controller plug-in (docs/CONTROLLERS.md, "A controller
 * plug-in"). Pure C (C99), usable from C and C++; nothing of vrths's C++ types
 * crosses dlopen: only the C types and the structs below, each string a
 * NUL-terminated UTF-8 `const char*`.
 *
 * A plug-in is a shared object that exports
 *
 *     const vrths_plugin* vrths_plugin_entry(void);
 *
 * which returns its table: a vrths_plugin whose first two fields are
 * abi_version and struct_size, then the registration (name, description,
 * parameters, tunables, whether it uses the specimen) and the instance's
 * functions (create, destroy, reset, update, signals). The host calls the
 * entry once, when it loads the file, and copies the table (its strings and
 * arrays must stay valid while the library is loaded: static storage).
 *
 * Versions. abi_version names the meaning of every field; the host speaks
 * VRTHS_PLUGIN_ABI_VERSION and refuses another (exit 2). Within one version
 * fields are only appended, never moved or changed: each versioned struct
 * (vrths_plugin, vrths_context, vrths_measurement, vrths_host) starts with its
 * struct_size, and a reader uses a field only when struct_size covers it
 * (VRTHS_PLUGIN_HAS). The host refuses a table smaller than it needs. The
 * element structs of arrays (vrths_param, vrths_tunable) are fixed for a
 * version: changing one bumps abi_version.
 *
 * Errors. A function that can fail returns a vrths_status (VRTHS_OK = 0) and
 * writes a one-line message into err[0..err_size) (NUL-terminated, truncated
 * to fit). A plug-in must not let a C++ exception or a longjmp leave one of
 * its functions. VRTHS_BAD_CONFIG from create is bad input (exit 2, the
 * message shown as it is); VRTHS_FAILED from update is a controller failure:
 * the loop holds the previous command and stops the run (limit
 * controller.error, exit 3).
 *
 * Timing contract of an instance (as every vrths controller): update is
 * called once per sample t_k = k*T_s, in order from k = 0, and returns the
 * command u[k] [m] held on [t_k, t_k+1). One instance per table; the host
 * calls an instance from one thread at a time.
 */
#ifndef VRTHS_PLUGIN_H
#define VRTHS_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The ABI this header describes. 1: the first C ABI (replacing the C++
 * plug-in API 1-4 of vrths_plugin_register). */
#define VRTHS_PLUGIN_ABI_VERSION 1u

/* The entry point's name, for dlsym. */
#define VRTHS_PLUGIN_ENTRY_NAME "vrths_plugin_entry"

/* Whether a versioned struct *s (its struct_size) holds the field f. */
#define VRTHS_PLUGIN_HAS(s, type, f) ((s)->struct_size >= offsetof(type, f) + sizeof((s)->f))

/* The entry point's visibility (a plug-in may hide everything else). */
#if defined(__GNUC__)
#define VRTHS_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define VRTHS_PLUGIN_EXPORT
#endif

typedef int32_t vrths_status;
#define VRTHS_OK 0
#define VRTHS_FAILED 1     /* a run-time failure (the controller's, or an inner one's) */
#define VRTHS_BAD_CONFIG 2 /* bad input: a key's value, a missing key, specimen knowledge */

/* A parameter's type and check (vrths's ParamType, ParamCheck). */
typedef enum vrths_param_type {
    VRTHS_PARAM_REAL = 0,      /* one floating-point number */
    VRTHS_PARAM_INT = 1,       /* one integer */
    VRTHS_PARAM_REAL_LIST = 2, /* comma-separated numbers */
    VRTHS_PARAM_CHOICE = 3,    /* one of choices (on|off for a flag) */
    VRTHS_PARAM_TEXT = 4       /* free text */
} vrths_param_type;

typedef enum vrths_param_check {
    VRTHS_CHECK_NONE = 0,
    VRTHS_CHECK_POSITIVE = 1,     /* > 0 (every element of a list) */
    VRTHS_CHECK_NON_NEGATIVE = 2, /* >= 0 (every element of a list) */
    VRTHS_CHECK_NON_EMPTY = 3     /* a list: one element at least; text: not empty */
} vrths_param_check;

/* One configuration key of the controller (becomes `--key VALUE` and an INI
 * key; `vrths config` prints it). */
typedef struct vrths_param {
    const char* key;            /* dotted words, e.g. "mylaw.gain" */
    int32_t type;               /* vrths_param_type */
    const char* default_value;  /* as written in an INI file, e.g. "0.004" */
    const char* unit;           /* SI, "-" for dimensionless */
    const char* help;           /* one line */
    int32_t check;              /* vrths_param_check */
    const char* const* choices; /* VRTHS_PARAM_CHOICE: n_choices words */
    uint32_t n_choices;
} vrths_param;

typedef enum vrths_tune_scale {
    VRTHS_TUNE_LINEAR = 0, /* searched uniformly between the bounds */
    VRTHS_TUNE_LOG = 1     /* searched uniformly in log10 (lower > 0) */
} vrths_tune_scale;

/* A coordinate `vrths tune` may search: a declared key (read and written as
 * a number), or KEY.pair_hz / KEY.pair_zeta / KEY.real_hz of a pole-list key
 * (a complex pair and a real pole, docs/MODEL.md section 13). */
typedef struct vrths_tunable {
    const char* name;
    const char* unit;
    const char* help;
    int32_t scale; /* vrths_tune_scale */
    double lower, upper;
    double max_rate_fraction; /* > 0: the upper bound is at most this fraction of control.rate_hz */
} vrths_tunable;

/* The sensor readings at one sample instant (SI units). */
typedef struct vrths_measurement {
    uint32_t struct_size;
    uint32_t n_masses;      /* a_masses' length: the quarter vehicle's sprung masses, 0 otherwise */
    double t;               /* sample time [s] */
    double x_table;         /* platen displacement (LVDT) [m] */
    double a_table;         /* platen acceleration [m/s^2] */
    double F_actuator;      /* actuator force A_p*p_L (load cell) [N] */
    const double* a_masses; /* the sprung masses' accelerations, wheel set upward [m/s^2] */
} vrths_measurement;

struct vrths_host;

/* What an instance may know when it is built: what a laboratory knows of its
 * own table (docs/CONTROLLERS.md, "What a controller knows"), the specimen
 * only for a plug-in registered with uses_specimen. Owned by the host; valid
 * from create to destroy of the instance it was given to. */
typedef struct vrths_context {
    uint32_t struct_size;
    uint32_t abi_version; /* the host's VRTHS_PLUGIN_ABI_VERSION */
    double Ts;            /* sample period [s] */
    /* The table's nominal parameters (Tab. 2; table.scale folded in). */
    double valve_gain;      /* C_d*w*k_sv [SI] */
    double kp;              /* inner proportional loop gain k_p [-] */
    double supply_pressure; /* p_s [Pa] */
    double oil_density;     /* rho [kg/m^3] */
    double piston_area;     /* A_p [m^2] */
    double leakage;         /* C_tl [m^3/(s*Pa)] */
    double volume;          /* V_t [m^3] */
    double bulk_modulus;    /* beta_e [Pa] */
    double platen_mass;     /* m_t [kg] */
    /* The identified bare-table model (Eq. 5, model.*): x''' = a31 x + a32 x' + a33 x'' + b3 u. */
    double model_a31;         /* [1/s^3] */
    double model_a32;         /* [1/s^2] */
    double model_a33;         /* [1/s] */
    double model_b3;          /* [1/s^3] */
    double model_platen_mass; /* m_t of Eq. 4 and Eq. 7 (model.platen_mass, 0 there = platen_mass) [kg] */
    /* The sensors' noise (sensors.*): RMS of the seeded Gaussian noise, 0 when sensors.noise = off. */
    int32_t sensor_noise;          /* 1: on */
    double displacement_noise_rms; /* [m] */
    double acceleration_noise_rms; /* [m/s^2] */
    double force_noise_rms;        /* [N] */
    /* The specimen (uses_specimen only; has_specimen 0 otherwise, the rest 0). */
    int32_t has_specimen;      /* 1: the fields below are the specimen's */
    int32_t specimen;          /* 0 off, 1 quarter vehicle, 2 car */
    int32_t tables;            /* shaking tables of the plant (1 for the quarter vehicle) */
    double wheel_mass;         /* the quarter vehicle's wheel set m_w [kg] */
    uint32_t n_masses;         /* the quarter vehicle's sprung masses (0 for the car: read car.* keys) */
    const double* masses;      /* [kg], n_masses */
    const double* stiffnesses; /* [N/m], n_masses: the suspension below each mass */
    const double* dampings;    /* [N*s/m], n_masses */
    /* The host's services for this instance (valid as long as the context). */
    const struct vrths_host* host;
    void* host_data; /* the host's; pass the context, never this, to the host's functions */
} vrths_context;

/* A controller the host built (by name, with the instance's context): a
 * plug-in may wrap a built-in or another plug-in's controller. */
typedef struct vrths_inner vrths_inner;

/* The host's services. Every key function reads the run's configuration as
 * the instance may see it: its own keys, model.*, table.*, sensors.*,
 * control.*, the test signal and limits; a specimen key (vehicle.*,
 * bridge.*, ...) only with uses_specimen, VRTHS_BAD_CONFIG otherwise. */
typedef struct vrths_host {
    uint32_t struct_size;
    uint32_t abi_version;
    /* The key's value as a number / an integer; VRTHS_BAD_CONFIG naming the key otherwise. */
    vrths_status (*get_real)(const vrths_context* ctx, const char* key, double* value, char* err,
                             uint32_t err_size);
    vrths_status (*get_int)(const vrths_context* ctx, const char* key, int64_t* value, char* err,
                            uint32_t err_size);
    /* The key's text into value[0..value_size) (NUL-terminated); *length its length
     * without the NUL (so a short buffer can be retried); VRTHS_FAILED when it did not fit. */
    vrths_status (*get_text)(const vrths_context* ctx, const char* key, char* value, uint32_t value_size,
                             uint32_t* length, char* err, uint32_t err_size);
    /* The controller registered as name, built with this context (a
     * controller of several tables only is VRTHS_BAD_CONFIG). */
    vrths_status (*inner_create)(const vrths_context* ctx, const char* name, vrths_inner** inner, char* err,
                                 uint32_t err_size);
    void (*inner_destroy)(vrths_inner* inner);
    /* Its command u from x_ref and y; VRTHS_FAILED with its message when it throws. */
    vrths_status (*inner_update)(vrths_inner* inner, double x_ref, const vrths_measurement* y, double* u,
                                 char* err, uint32_t err_size);
    /* Its signals: their number, the name of signal i (valid until the inner is destroyed). */
    uint32_t (*inner_signal_count)(vrths_inner* inner);
    const char* (*inner_signal_name)(vrths_inner* inner, uint32_t i);
    vrths_status (*inner_signal_values)(vrths_inner* inner, double* out, uint32_t n, char* err,
                                        uint32_t err_size);
    /* Its warning for a reference up to max_hz (as check_reference). */
    uint32_t (*inner_check_reference)(vrths_inner* inner, double max_hz, char* warning, uint32_t size);
    /* The known part of the reference ahead (docs/CONTROLLERS.md, "The
     * preview"): out[j] at t + j*T_s, j < n; returns the number written (0:
     * none known, or not attached yet; attached before sample 0). */
    uint32_t (*preview_known)(const vrths_context* ctx, double t, double* out, uint32_t n);
} vrths_host;

/* The plug-in's table. Optional functions may be NULL. */
typedef struct vrths_plugin {
    uint32_t abi_version; /* VRTHS_PLUGIN_ABI_VERSION the plug-in was built with */
    uint32_t struct_size; /* sizeof(vrths_plugin) it was built with */
    /* Registration (the same checks as a built-in's). */
    const char* name;        /* the controller's name: A-Z a-z 0-9 _ -, at most 64 */
    const char* description; /* one line */
    const vrths_param* params;
    uint32_t n_params;
    const vrths_tunable* tunables;
    uint32_t n_tunables;
    int32_t uses_specimen; /* 1: built with the specimen's parameters and every key */
    /* Builds an instance for one table into *instance (required). */
    vrths_status (*create)(const vrths_context* ctx, void** instance, char* err, uint32_t err_size);
    /* Frees it (required; also after a failed update, never after a failed create). */
    void (*destroy)(void* instance);
    /* Back to its state just after create (optional); called before sample 0. */
    vrths_status (*reset)(void* instance, char* err, uint32_t err_size);
    /* u[k] [m] from x_r[k] [m] and y[k] (required). */
    vrths_status (*update)(void* instance, double x_ref, const vrths_measurement* y, double* u, char* err,
                           uint32_t err_size);
    /* Named internal signals of the last update, recorded as extra columns
     * (optional): their number and names, read once before sample 0 (a name
     * stays valid until destroy), their values after every update. */
    uint32_t (*signal_count)(void* instance);
    const char* (*signal_name)(void* instance, uint32_t i);
    vrths_status (*signal_values)(void* instance, double* out, uint32_t n, char* err, uint32_t err_size);
    /* A warning when a reference up to max_hz [Hz] violates an assumption of
     * the design, into warning[0..size); returns its length, 0 = fine (optional). */
    uint32_t (*check_reference)(void* instance, double max_hz, char* warning, uint32_t size);
} vrths_plugin;

/* The entry point a plug-in exports. */
typedef const vrths_plugin* (*vrths_plugin_entry_fn)(void);

#ifdef __cplusplus
}
#endif

#endif /* VRTHS_PLUGIN_H */
