/* A controller plug-in in plain C, for the tests of the C ABI
 * (tests/test_controller_runs.cpp, PluginAbi.*): it is compiled as C, so the
 * header is C, and it uses nothing but controllers/plugin/vrths_plugin.h.
 * Built with the tests only, never installed, three ways:
 *   libvrths_test_abi.so        the table as this vrths speaks it
 *   libvrths_test_abi_next.so   abi_version + 1 (ABI_OFFSET = 1): refused
 *   libvrths_test_abi_small.so  a struct_size that ends before update: refused
 *
 * controller = c-abi passes the reference through (u[k] = x_r[k], as `none`)
 * and records its samples as the signal c_abi_samples; with cabi.fail_after =
 * N >= 0 its update returns VRTHS_FAILED at sample N, with a message; create
 * reads the key cabi.read_key names (specimen knowledge: refused, exit 2). */
#include <stdio.h>
#include <stdlib.h>

#include "controllers/plugin/vrths_plugin.h"

#ifndef ABI_OFFSET
#define ABI_OFFSET 0
#endif
#ifndef TABLE_SIZE
#define TABLE_SIZE sizeof(vrths_plugin)
#endif

typedef struct instance {
    long samples;
    long fail_after;
} instance;

static void put(char* err, uint32_t size, const char* text) {
    if (err && size) snprintf(err, size, "%s", text);
}

static vrths_status create(const vrths_context* ctx, void** out, char* err, uint32_t size) {
    int64_t fail_after = -1;
    const vrths_status s = ctx->host->get_int(ctx, "cabi.fail_after", &fail_after, err, size);
    if (s != VRTHS_OK) return s;
    /* cabi.read_key: any key, read as text (specimen knowledge is refused by the host). */
    char key[128], value[256];
    uint32_t length = 0;
    if (ctx->host->get_text(ctx, "cabi.read_key", key, sizeof key, &length, err, size) != VRTHS_OK)
        return VRTHS_FAILED;
    if (key[0]) {
        const vrths_status r = ctx->host->get_text(ctx, key, value, sizeof value, &length, err, size);
        if (r == VRTHS_BAD_CONFIG) return r;
    }
    /* The context's period is the configured rate's. */
    double rate = 0;
    if (ctx->host->get_real(ctx, "control.rate_hz", &rate, err, size) != VRTHS_OK) return VRTHS_FAILED;
    if (rate * ctx->Ts < 0.999 || rate * ctx->Ts > 1.001) {
        put(err, size, "c-abi: Ts is not 1/control.rate_hz");
        return VRTHS_FAILED;
    }
    instance* in = (instance*)calloc(1, sizeof(instance));
    if (!in) {
        put(err, size, "c-abi: out of memory");
        return VRTHS_FAILED;
    }
    in->fail_after = (long)fail_after;
    *out = in;
    return VRTHS_OK;
}

static void destroy(void* p) { free(p); }

static vrths_status reset(void* p, char* err, uint32_t size) {
    (void)err;
    (void)size;
    ((instance*)p)->samples = 0;
    return VRTHS_OK;
}

static vrths_status update(void* p, double x_ref, const vrths_measurement* y, double* u, char* err,
                           uint32_t size) {
    instance* in = (instance*)p;
    (void)y;
    if (in->fail_after >= 0 && in->samples >= in->fail_after) {
        if (err && size) snprintf(err, size, "c-abi: update failed on purpose at sample %ld", in->samples);
        return VRTHS_FAILED;
    }
    ++in->samples;
    *u = x_ref;
    return VRTHS_OK;
}

static uint32_t signal_count(void* p) {
    (void)p;
    return 1;
}

static const char* signal_name(void* p, uint32_t i) {
    (void)p;
    return i == 0 ? "c_abi_samples" : "";
}

static vrths_status signal_values(void* p, double* out, uint32_t n, char* err, uint32_t size) {
    (void)err;
    (void)size;
    if (n > 0) out[0] = (double)((instance*)p)->samples;
    return VRTHS_OK;
}

static const vrths_param params[] = {
    {"cabi.fail_after", VRTHS_PARAM_INT, "-1", "-", "sample at which update fails (-1: never)",
     VRTHS_CHECK_NONE, NULL, 0},
    {"cabi.read_key", VRTHS_PARAM_TEXT, "", "-", "a key create reads (empty: none)", VRTHS_CHECK_NONE, NULL,
     0},
};

static const vrths_plugin table = {
    VRTHS_PLUGIN_ABI_VERSION + ABI_OFFSET,
    (uint32_t)(TABLE_SIZE),
    "c-abi",
    "test plug-in in C: the reference passed through, failing at cabi.fail_after",
    params,
    2,
    NULL,
    0,
    0,
    create,
    destroy,
    reset,
    update,
    signal_count,
    signal_name,
    signal_values,
    NULL,
};

VRTHS_PLUGIN_EXPORT const vrths_plugin* vrths_plugin_entry(void) { return &table; }
