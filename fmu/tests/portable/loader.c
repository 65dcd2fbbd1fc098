/* A minimal FMI 2.0 Co-Simulation host for the portability check: loads BatWing.so with
 * dlopen, resolves all 44 FMI 2.0 functions (as FMPy does), starts on the trimmed orbit and
 * flies one wingbeat in 400 communication steps, then prints the frequency, X and the cost
 * of transport. Built with `zig cc -target x86_64-linux-gnu.2.17`, so that it runs on any
 * glibc from 2.17 on.
 *
 * usage: loader BatWing.so GUID vr_start_on_trim vr_trim_fold vr_frequency vr_x vr_cot
 * exit status 0 when every call returned fmi2OK and the results are finite. */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Status;
typedef struct {
    void (*logger)(void *, const char *, fmi2Status, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

static const char *NAMES[44] = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal",
    "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger",
    "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate",
    "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate", "fmi2GetDirectionalDerivative", "fmi2EnterEventMode",
    "fmi2NewDiscreteStates", "fmi2EnterContinuousTimeMode", "fmi2CompletedIntegratorStep",
    "fmi2SetTime", "fmi2SetContinuousStates", "fmi2GetDerivatives", "fmi2GetEventIndicators",
    "fmi2GetContinuousStates", "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep",
    "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus", "fmi2GetStringStatus"};

static void logger(void *env, const char *name, fmi2Status status, const char *category,
                   const char *message, ...) {
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s %s %d] ", name, category, status);
    vfprintf(stderr, message, args);
    fprintf(stderr, "\n");
    va_end(args);
    (void)env;
}

#define CHECK(call)                                                                        \
    do {                                                                                   \
        fmi2Status s_ = (call);                                                            \
        if (s_ != 0) {                                                                     \
            fprintf(stderr, "%s returned %d\n", #call, s_);                                \
            return 1;                                                                      \
        }                                                                                  \
    } while (0)

int main(int argc, char **argv) {
    if (argc != 8) {
        fprintf(stderr, "usage: %s BatWing.so GUID vr_start_on_trim vr_trim_fold vr_frequency vr_x vr_cot\n", argv[0]);
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 1;
    }
    for (int k = 0; k < 44; k++) {
        if (!dlsym(lib, NAMES[k])) {
            fprintf(stderr, "missing symbol %s\n", NAMES[k]);
            return 1;
        }
    }
    fmi2Component (*instantiate)(const char *, int, const char *, const char *,
                                 const fmi2CallbackFunctions *, int, int) =
        dlsym(lib, "fmi2Instantiate");
    fmi2Status (*setup)(fmi2Component, int, double, double, int, double) =
        dlsym(lib, "fmi2SetupExperiment");
    fmi2Status (*enter)(fmi2Component) = dlsym(lib, "fmi2EnterInitializationMode");
    fmi2Status (*exit_init)(fmi2Component) = dlsym(lib, "fmi2ExitInitializationMode");
    fmi2Status (*set_real)(fmi2Component, const fmi2ValueReference *, size_t, const double *) =
        dlsym(lib, "fmi2SetReal");
    fmi2Status (*set_bool)(fmi2Component, const fmi2ValueReference *, size_t, const int *) =
        dlsym(lib, "fmi2SetBoolean");
    fmi2Status (*get_real)(fmi2Component, const fmi2ValueReference *, size_t, double *) =
        dlsym(lib, "fmi2GetReal");
    fmi2Status (*do_step)(fmi2Component, double, double, int) = dlsym(lib, "fmi2DoStep");
    fmi2Status (*terminate)(fmi2Component) = dlsym(lib, "fmi2Terminate");
    void (*free_instance)(fmi2Component) = dlsym(lib, "fmi2FreeInstance");

    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("portable", 1, argv[2], "", &cb, 0, 0);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate returned NULL\n");
        return 1;
    }
    fmi2ValueReference on_trim = atoi(argv[3]), fold = atoi(argv[4]), freq = atoi(argv[5]),
                       x = atoi(argv[6]), cot = atoi(argv[7]);
    int yes = 1;
    double zero = 0.0;
    CHECK(set_bool(c, &on_trim, 1, &yes));
    CHECK(set_real(c, &fold, 1, &zero));
    CHECK(setup(c, 0, 0.0, 0.0, 0, 0.0));
    CHECK(enter(c));
    CHECK(exit_init(c));
    double f = 0.0;
    CHECK(get_real(c, &freq, 1, &f));
    double period = 1.0 / f, t = 0.0;
    for (int k = 0; k < 400; k++) {
        double h = (k == 399) ? period - t : period / 400.0;
        CHECK(do_step(c, t, h, 1));
        t += h;
    }
    double xv = 0.0, cotv = 0.0;
    CHECK(get_real(c, &x, 1, &xv));
    CHECK(get_real(c, &cot, 1, &cotv));
    CHECK(terminate(c));
    free_instance(c);
    printf("frequency %.15g Hz, X %.15g m, cost_of_transport %.15g\n", f, xv, cotv);
    if (!(isfinite(f) && f > 0.0 && isfinite(xv) && xv > 0.0 && isfinite(cotv) && cotv > 0.0)) {
        fprintf(stderr, "results not finite and positive\n");
        return 1;
    }
    return 0;
}
