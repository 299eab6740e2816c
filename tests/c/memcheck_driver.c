/*
 * A plain C importer for running the FMU under valgrind memcheck (scripts/valgrind.sh).
 *
 * It loads the shared library with dlopen, the way an FMI master does, and
 *   1. runs a scenario file (fmpy CSV input format: time + the 8 inputs, a staircase) for
 *      N steps of 1 ms, applying each row's inputs with fmi2SetReal/fmi2SetBoolean at its
 *      time and reading every output after every step;
 *   2. takes an FMU state half-way, serializes it, deserializes it, sets it and re-runs the
 *      second half, which must end bit-identical to the first run;
 *   3. runs 200 instantiate/free cycles that free the instance from different states
 *      (instantiated, initialized, terminated, after reset, in the Error state) and one
 *      refused instantiation (wrong GUID) per cycle.
 * The logger is variadic as the standard declares it and formats with vsnprintf into a
 * heap buffer, so valgrind checks the arguments the FMU passes.
 *
 * Usage: memcheck_driver LIB.so modelDescription.xml RESOURCE_URI SCENARIO.csv [STEPS]
 * Exit status 0 on success; 1 with a message on stderr on any unexpected status or value.
 * Compiled against the standard's headers (fmpy ships them) by scripts/valgrind.sh.
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#define FAIL(...)                                                                         \
    do {                                                                                  \
        fprintf(stderr, "memcheck_driver: " __VA_ARGS__);                                 \
        fputc('\n', stderr);                                                              \
        exit(1);                                                                          \
    } while (0)

/* ----------------------------------------------------------------- the loaded API */

typedef struct {
    void *lib;
    fmi2SetDebugLoggingTYPE *SetDebugLogging;
    fmi2InstantiateTYPE *Instantiate;
    fmi2FreeInstanceTYPE *FreeInstance;
    fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *ExitInitializationMode;
    fmi2TerminateTYPE *Terminate;
    fmi2ResetTYPE *Reset;
    fmi2GetRealTYPE *GetReal;
    fmi2GetIntegerTYPE *GetInteger;
    fmi2GetBooleanTYPE *GetBoolean;
    fmi2SetRealTYPE *SetReal;
    fmi2SetBooleanTYPE *SetBoolean;
    fmi2GetFMUstateTYPE *GetFMUstate;
    fmi2SetFMUstateTYPE *SetFMUstate;
    fmi2FreeFMUstateTYPE *FreeFMUstate;
    fmi2SerializedFMUstateSizeTYPE *SerializedFMUstateSize;
    fmi2SerializeFMUstateTYPE *SerializeFMUstate;
    fmi2DeSerializeFMUstateTYPE *DeSerializeFMUstate;
    fmi2DoStepTYPE *DoStep;
} Api;

static void *symbol(void *lib, const char *name) {
    void *p = dlsym(lib, name);
    if (p == NULL) FAIL("the library does not export %s", name);
    return p;
}

/* ISO C forbids converting void* to a function pointer; POSIX dlsym requires it to work. */
#define LOAD(api, name) memcpy(&(api).name, &(void *){symbol((api).lib, "fmi2" #name)}, sizeof(void *))

static Api load(const char *path) {
    Api api;
    api.lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (api.lib == NULL) FAIL("dlopen %s: %s", path, dlerror());
    LOAD(api, SetDebugLogging);
    LOAD(api, Instantiate);
    LOAD(api, FreeInstance);
    LOAD(api, SetupExperiment);
    LOAD(api, EnterInitializationMode);
    LOAD(api, ExitInitializationMode);
    LOAD(api, Terminate);
    LOAD(api, Reset);
    LOAD(api, GetReal);
    LOAD(api, GetInteger);
    LOAD(api, GetBoolean);
    LOAD(api, SetReal);
    LOAD(api, SetBoolean);
    LOAD(api, GetFMUstate);
    LOAD(api, SetFMUstate);
    LOAD(api, FreeFMUstate);
    LOAD(api, SerializedFMUstateSize);
    LOAD(api, SerializeFMUstate);
    LOAD(api, DeSerializeFMUstate);
    LOAD(api, DoStep);
    return api;
}

/* ----------------------------------------------------------------- the logger */

static unsigned long messages[5]; /* per fmi2Status */
static int verbose;

/* Variadic, as fmi2CallbackLogger is: sizes the text with a va_copy, then formats it. */
static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String format, ...) {
    va_list args, sizing;
    va_start(args, format);
    va_copy(sizing, args);
    int n = vsnprintf(NULL, 0, format, sizing);
    va_end(sizing);
    if (n < 0) FAIL("vsnprintf failed on a message of %s", instance ? instance : "(NULL)");
    char *text = malloc((size_t)n + 1);
    if (text == NULL) FAIL("out of memory");
    vsnprintf(text, (size_t)n + 1, format, args);
    va_end(args);
    if (env != (fmi2ComponentEnvironment)&messages) FAIL("wrong componentEnvironment");
    if ((int)status >= 0 && (int)status < 5) messages[status]++;
    if (verbose)
        fprintf(stderr, "[%s %d %s] %s\n", instance ? instance : "(NULL)", (int)status,
                category ? category : "(NULL)", text);
    free(text);
}

static const fmi2CallbackFunctions callbacks = {
    logger, calloc, free, NULL, (fmi2ComponentEnvironment)&messages};

/* ----------------------------------------------------------------- variables */

/* Value references from modelDescription/variables.toml. */
enum { N_INPUTS = 8 };
static const char *const input_names[N_INPUTS] = {
    "ignition", "accelerator", "brake", "reverse",
    "engine_failed", "autonomous", "speed_command", "load_torque"};
static const fmi2ValueReference input_vr[N_INPUTS] = {1, 2, 3, 4, 5, 6, 7, 8};
static const int input_is_boolean[N_INPUTS] = {1, 0, 0, 1, 1, 1, 0, 0};

static const fmi2ValueReference real_out[] = {
    100, 101, 102, 103, 104, 105, 106, 107, 108, 109, 110, 111, 112, 113, 114,
    117, 118, 119, 120, 126, 127, 140, 141, 142, 143, 144, 145};
#define N_REAL_OUT (sizeof real_out / sizeof real_out[0])
static const fmi2ValueReference bool_out[] = {121, 122, 123, 124, 125};
#define N_BOOL_OUT (sizeof bool_out / sizeof bool_out[0])
static const fmi2ValueReference int_out[] = {115, 116}; /* driving_condition (+ code) */
#define N_INT_OUT (sizeof int_out / sizeof int_out[0])

/* ----------------------------------------------------------------- the scenario */

typedef struct {
    long ms; /* row time in whole milliseconds (rows lie on the 0.1 s grid) */
    double value[N_INPUTS];
} Row;

typedef struct {
    Row *rows;
    size_t n;
} Scenario;

static Scenario read_scenario(const char *path) {
    FILE *f = fopen(path, "r");
    if (f == NULL) FAIL("cannot open %s", path);
    char line[1024];
    if (fgets(line, sizeof line, f) == NULL) FAIL("%s is empty", path);
    /* The header must name the inputs in our order. */
    char *tok = strtok(line, ",\r\n");
    if (tok == NULL || strcmp(tok, "time") != 0) FAIL("%s: first column is not time", path);
    for (int i = 0; i < N_INPUTS; i++) {
        tok = strtok(NULL, ",\r\n");
        if (tok == NULL || strcmp(tok, input_names[i]) != 0)
            FAIL("%s: column %d is not %s", path, i + 1, input_names[i]);
    }
    Scenario s = {NULL, 0};
    size_t cap = 0;
    while (fgets(line, sizeof line, f) != NULL) {
        if (line[0] == '\n' || line[0] == '\0') continue;
        if (s.n == cap) {
            cap = cap ? 2 * cap : 64;
            Row *grown = realloc(s.rows, cap * sizeof *grown);
            if (grown == NULL) FAIL("out of memory");
            s.rows = grown;
        }
        Row *r = &s.rows[s.n];
        char *p = line, *end;
        double t = strtod(p, &end);
        if (end == p) FAIL("%s: row %zu: bad time", path, s.n + 1);
        r->ms = lround(t * 1000.0);
        for (int i = 0; i < N_INPUTS; i++) {
            if (*end != ',') FAIL("%s: row %zu: missing column %d", path, s.n + 1, i + 1);
            p = end + 1;
            r->value[i] = strtod(p, &end);
            if (end == p) FAIL("%s: row %zu: bad column %d", path, s.n + 1, i + 1);
        }
        s.n++;
    }
    fclose(f);
    if (s.n == 0) FAIL("%s has no rows", path);
    return s;
}

/* The row in force at `ms`: the last one at or before it (a repeated time stamp is a step). */
static size_t row_at(const Scenario *s, long ms) {
    size_t k = 0;
    while (k + 1 < s->n && s->rows[k + 1].ms <= ms) k++;
    return k;
}

/* ----------------------------------------------------------------- helpers */

static void check(fmi2Status got, const char *what, long step) {
    if (got != fmi2OK) FAIL("%s returned %d at step %ld", what, (int)got, step);
}

static fmi2Component instantiate(const Api *api, const char *name, const char *guid,
                                 const char *resources) {
    fmi2Component c =
        api->Instantiate(name, fmi2CoSimulation, guid, resources, &callbacks, fmi2False, fmi2True);
    if (c == NULL) FAIL("fmi2Instantiate(%s) returned NULL", name);
    return c;
}

static void initialize(const Api *api, fmi2Component c) {
    check(api->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment", -1);
    check(api->EnterInitializationMode(c), "fmi2EnterInitializationMode", -1);
    check(api->ExitInitializationMode(c), "fmi2ExitInitializationMode", -1);
}

static void apply_row(const Api *api, fmi2Component c, const Row *r, long step) {
    for (int i = 0; i < N_INPUTS; i++) {
        if (input_is_boolean[i]) {
            fmi2Boolean b = r->value[i] != 0.0 ? fmi2True : fmi2False;
            check(api->SetBoolean(c, &input_vr[i], 1, &b), "fmi2SetBoolean", step);
        } else {
            check(api->SetReal(c, &input_vr[i], 1, &r->value[i]), "fmi2SetReal", step);
        }
    }
}

/* Reads every output; all Reals must be finite. */
static void read_outputs(const Api *api, fmi2Component c, fmi2Real *reals, long step) {
    fmi2Boolean b[N_BOOL_OUT];
    fmi2Integer n[N_INT_OUT];
    check(api->GetReal(c, real_out, N_REAL_OUT, reals), "fmi2GetReal", step);
    check(api->GetBoolean(c, bool_out, N_BOOL_OUT, b), "fmi2GetBoolean", step);
    check(api->GetInteger(c, int_out, N_INT_OUT, n), "fmi2GetInteger", step);
    for (size_t i = 0; i < N_REAL_OUT; i++)
        if (!isfinite(reals[i])) FAIL("output vr %u is %g at step %ld", real_out[i], reals[i], step);
    if (n[0] != n[1]) FAIL("driving_condition %d != driving_condition_code %d", n[0], n[1]);
}

#define H 0.001 /* communication step, s */

/* Steps [from, to) of 1 ms with the scenario's inputs; outputs after the last step in `last`. */
static void run(const Api *api, fmi2Component c, const Scenario *s, long from, long to,
                fmi2Real *last) {
    size_t applied = (size_t)-1;
    for (long k = from; k < to; k++) {
        size_t r = row_at(s, k);
        if (r != applied) {
            apply_row(api, c, &s->rows[r], k);
            applied = r;
        }
        check(api->DoStep(c, (double)k * H, H, fmi2True), "fmi2DoStep", k);
        read_outputs(api, c, last, k);
    }
}

/* The GUID from modelDescription.xml (the attribute guid="..."). */
static char *read_guid(const char *path) {
    FILE *f = fopen(path, "r");
    if (f == NULL) FAIL("cannot open %s", path);
    static char xml[1 << 16];
    size_t n = fread(xml, 1, sizeof xml - 1, f);
    fclose(f);
    xml[n] = '\0';
    char *start = strstr(xml, "guid=\"");
    if (start == NULL) FAIL("%s has no guid attribute", path);
    start += strlen("guid=\"");
    char *end = strchr(start, '"');
    if (end == NULL) FAIL("%s: unterminated guid", path);
    *end = '\0';
    return start;
}

/* ----------------------------------------------------------------- main */

int main(int argc, char **argv) {
    if (argc < 5 || argc > 6)
        FAIL("usage: %s LIB.so modelDescription.xml RESOURCE_URI SCENARIO.csv [STEPS]", argv[0]);
    verbose = getenv("MEMCHECK_VERBOSE") != NULL;
    Api api = load(argv[1]);
    const char *guid = read_guid(argv[2]);
    const char *resources = argv[3];
    Scenario scenario = read_scenario(argv[4]);
    long steps = argc == 6 ? atol(argv[5]) : 10000;
    if (steps < 2) FAIL("STEPS must be at least 2");
    long half = steps / 2;

    /* 1. The scenario, with a state taken and serialized half-way. */
    fmi2Component c = instantiate(&api, "memcheck", guid, resources);
    initialize(&api, c);
    fmi2Real first[N_REAL_OUT], again[N_REAL_OUT];
    run(&api, c, &scenario, 0, half, first);
    fmi2FMUstate state = NULL;
    check(api.GetFMUstate(c, &state), "fmi2GetFMUstate", half);
    size_t size = 0;
    check(api.SerializedFMUstateSize(c, state, &size), "fmi2SerializedFMUstateSize", half);
    fmi2Byte *bytes = malloc(size);
    if (bytes == NULL) FAIL("out of memory");
    check(api.SerializeFMUstate(c, state, bytes, size), "fmi2SerializeFMUstate", half);
    check(api.FreeFMUstate(c, &state), "fmi2FreeFMUstate", half);
    if (state != NULL) FAIL("fmi2FreeFMUstate did not set the state to NULL");
    run(&api, c, &scenario, half, steps, first);

    /* 2. Back to the half-way point through the serialized bytes; the rerun must match. */
    check(api.DeSerializeFMUstate(c, bytes, size, &state), "fmi2DeSerializeFMUstate", steps);
    check(api.SetFMUstate(c, state), "fmi2SetFMUstate", steps);
    check(api.FreeFMUstate(c, &state), "fmi2FreeFMUstate", steps);
    free(bytes);
    run(&api, c, &scenario, half, steps, again);
    if (memcmp(first, again, sizeof first) != 0)
        FAIL("the run restored from the serialized state differs from the original run");
    check(api.Terminate(c), "fmi2Terminate", steps);
    api.FreeInstance(c);
    printf("scenario: %ld steps of %g s, state of %zu bytes round-tripped, wheel_speed %.6f rad/s\n",
           steps, H, size, first[2]);

    /* 3. Instantiate/free cycles, freeing from a different state each time. */
    const int cycles = 200;
    const fmi2ValueReference unknown = 99999;
    for (int i = 0; i < cycles; i++) {
        char name[32];
        snprintf(name, sizeof name, "cycle%d", i);
        if (api.Instantiate(name, fmi2CoSimulation, "{not-our-guid}", resources, &callbacks,
                            fmi2False, fmi2True) != NULL)
            FAIL("fmi2Instantiate accepted a wrong GUID");
        c = instantiate(&api, name, guid, resources);
        /* No categories = all of them: every call is logged through the variadic logger. */
        check(api.SetDebugLogging(c, fmi2True, 0, NULL), "fmi2SetDebugLogging", i);
        fmi2Real out[N_REAL_OUT];
        switch (i % 5) {
        case 0: /* freed in Instantiated */
            break;
        case 1: /* freed after Terminate */
            initialize(&api, c);
            run(&api, c, &scenario, 0, 5, out);
            check(api.Terminate(c), "fmi2Terminate", i);
            break;
        case 2: /* freed in StepComplete, holding no state */
            initialize(&api, c);
            run(&api, c, &scenario, 0, 5, out);
            break;
        case 3: /* reset, re-initialized, a state taken and freed */
            initialize(&api, c);
            run(&api, c, &scenario, 0, 3, out);
            check(api.Reset(c), "fmi2Reset", i);
            initialize(&api, c);
            run(&api, c, &scenario, 0, 3, out);
            check(api.GetFMUstate(c, &state), "fmi2GetFMUstate", i);
            check(api.FreeFMUstate(c, &state), "fmi2FreeFMUstate", i);
            break;
        default: { /* freed in the Error state after an unknown value reference */
            initialize(&api, c);
            fmi2Real x;
            if (api.GetReal(c, &unknown, 1, &x) != fmi2Error)
                FAIL("fmi2GetReal of an unknown value reference did not return fmi2Error");
            break;
        }
        }
        api.FreeInstance(c);
    }
    printf("cycles: %d instantiate/free; messages logged: %lu ok, %lu warning, %lu discard, "
           "%lu error, %lu fatal\n",
           cycles, messages[0], messages[1], messages[2], messages[3], messages[4]);
    /* Only the deliberate ones: one refused GUID per cycle and one unknown vr per 5 cycles. */
    if (messages[fmi2Fatal] != 0) FAIL("fatal messages were logged");

    free(scenario.rows);
    if (dlclose(api.lib) != 0) FAIL("dlclose: %s", dlerror());
    return 0;
}
