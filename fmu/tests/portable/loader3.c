/* A minimal FMI 3.0 Co-Simulation host for the portability check: loads BatWing3.so with
 * dlopen, resolves all 75 FMI 3.0 functions, starts on the trimmed orbit and flies one
 * wingbeat in 400 communication steps, then prints the frequency, X, the cost of transport
 * and the lift of the first blade element (an array read with nValues). Built with
 * `zig cc -target x86_64-linux-gnu.2.17`, so that it runs on any glibc from 2.17 on.
 *
 * usage: loader3 BatWing3.so TOKEN vr_start_on_trim vr_trim_fold vr_frequency vr_x vr_cot
 *        vr_segments vr_segment_lift
 * exit status 0 when every call returned fmi3OK and the results are finite. */
#include <dlfcn.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

typedef void *fmi3Instance;
typedef uint32_t vr_t;
typedef int fmi3Status;

static const char *NAMES[75] = {
    "fmi3GetVersion", "fmi3SetDebugLogging", "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation", "fmi3InstantiateScheduledExecution", "fmi3FreeInstance",
    "fmi3EnterInitializationMode", "fmi3ExitInitializationMode", "fmi3EnterEventMode",
    "fmi3Terminate", "fmi3Reset", "fmi3EnterContinuousTimeMode", "fmi3EvaluateDiscreteStates",
    "fmi3EnterStepMode", "fmi3GetFloat64", "fmi3SetFloat64", "fmi3GetInt32", "fmi3SetInt32",
    "fmi3GetUInt64", "fmi3SetUInt64", "fmi3GetBoolean", "fmi3SetBoolean", "fmi3GetFloat32",
    "fmi3SetFloat32", "fmi3GetInt8", "fmi3SetInt8", "fmi3GetUInt8", "fmi3SetUInt8",
    "fmi3GetInt16", "fmi3SetInt16", "fmi3GetUInt16", "fmi3SetUInt16", "fmi3GetUInt32",
    "fmi3SetUInt32", "fmi3GetInt64", "fmi3SetInt64", "fmi3GetString", "fmi3SetString",
    "fmi3GetBinary", "fmi3SetBinary", "fmi3GetClock", "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies", "fmi3GetVariableDependencies", "fmi3GetFMUState",
    "fmi3SetFMUState", "fmi3FreeFMUState", "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState", "fmi3DeserializeFMUState", "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative", "fmi3EnterConfigurationMode", "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal", "fmi3GetIntervalFraction", "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction", "fmi3SetIntervalDecimal", "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal", "fmi3SetShiftFraction", "fmi3ActivateModelPartition",
    "fmi3UpdateDiscreteStates", "fmi3CompletedIntegratorStep", "fmi3SetTime",
    "fmi3SetContinuousStates", "fmi3GetContinuousStateDerivatives", "fmi3GetEventIndicators",
    "fmi3GetContinuousStates", "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators", "fmi3GetNumberOfContinuousStates",
    "fmi3GetOutputDerivatives", "fmi3DoStep"};

static void logger(void *env, fmi3Status status, const char *category, const char *message) {
    fprintf(stderr, "[%s %d] %s\n", category, status, message);
    (void)env;
}

#define CHECK(call)                                                                        \
    do {                                                                                   \
        fmi3Status s_ = (call);                                                            \
        if (s_ != 0) {                                                                     \
            fprintf(stderr, "%s returned %d\n", #call, s_);                                \
            return 1;                                                                      \
        }                                                                                  \
    } while (0)

int main(int argc, char **argv) {
    if (argc != 10) {
        fprintf(stderr, "usage: %s BatWing3.so TOKEN vr_start_on_trim vr_trim_fold vr_frequency vr_x vr_cot vr_segments vr_segment_lift\n", argv[0]);
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 1;
    }
    for (int k = 0; k < 75; k++) {
        if (!dlsym(lib, NAMES[k])) {
            fprintf(stderr, "missing symbol %s\n", NAMES[k]);
            return 1;
        }
    }
    fmi3Instance (*instantiate)(const char *, const char *, const char *, bool, bool, bool, bool,
                                const vr_t *, size_t, void *,
                                void (*)(void *, fmi3Status, const char *, const char *),
                                void *) = dlsym(lib, "fmi3InstantiateCoSimulation");
    fmi3Status (*enter)(fmi3Instance, bool, double, double, bool, double) =
        dlsym(lib, "fmi3EnterInitializationMode");
    fmi3Status (*exit_init)(fmi3Instance) = dlsym(lib, "fmi3ExitInitializationMode");
    fmi3Status (*set_f64)(fmi3Instance, const vr_t *, size_t, const double *, size_t) =
        dlsym(lib, "fmi3SetFloat64");
    fmi3Status (*get_f64)(fmi3Instance, const vr_t *, size_t, double *, size_t) =
        dlsym(lib, "fmi3GetFloat64");
    fmi3Status (*set_bool)(fmi3Instance, const vr_t *, size_t, const bool *, size_t) =
        dlsym(lib, "fmi3SetBoolean");
    fmi3Status (*get_u64)(fmi3Instance, const vr_t *, size_t, uint64_t *, size_t) =
        dlsym(lib, "fmi3GetUInt64");
    fmi3Status (*do_step)(fmi3Instance, double, double, bool, bool *, bool *, bool *, double *) =
        dlsym(lib, "fmi3DoStep");
    fmi3Status (*terminate)(fmi3Instance) = dlsym(lib, "fmi3Terminate");
    void (*free_instance)(fmi3Instance) = dlsym(lib, "fmi3FreeInstance");

    fmi3Instance c = instantiate("portable", argv[2], "", false, false, false, false, NULL, 0,
                                 NULL, logger, NULL);
    if (!c) {
        fprintf(stderr, "fmi3InstantiateCoSimulation returned NULL\n");
        return 1;
    }
    vr_t on_trim = atoi(argv[3]), fold = atoi(argv[4]), freq = atoi(argv[5]), x = atoi(argv[6]),
         cot = atoi(argv[7]), segments = atoi(argv[8]), lift = atoi(argv[9]);
    bool yes = true;
    double zero = 0.0;
    CHECK(set_bool(c, &on_trim, 1, &yes, 1));
    CHECK(set_f64(c, &fold, 1, &zero, 1));
    CHECK(enter(c, false, 0.0, 0.0, false, 0.0));
    CHECK(exit_init(c));
    double f = 0.0;
    CHECK(get_f64(c, &freq, 1, &f, 1));
    double period = 1.0 / f, t = 0.0;
    bool event, stop, early;
    double last;
    for (int k = 0; k < 400; k++) {
        double h = (k == 399) ? period - t : period / 400.0;
        CHECK(do_step(c, t, h, true, &event, &stop, &early, &last));
        t += h;
    }
    double xv = 0.0, cotv = 0.0;
    uint64_t n = 0;
    CHECK(get_f64(c, &x, 1, &xv, 1));
    CHECK(get_f64(c, &cot, 1, &cotv, 1));
    CHECK(get_u64(c, &segments, 1, &n, 1));
    double *elements = calloc(n, sizeof(double));
    CHECK(get_f64(c, &lift, 1, elements, n));
    double first = elements[0];
    free(elements);
    CHECK(terminate(c));
    free_instance(c);
    printf("frequency %.15g Hz, X %.15g m, cost_of_transport %.15g, segment_lift[0] %.15g\n", f,
           xv, cotv, first);
    if (!(isfinite(f) && f > 0.0 && isfinite(xv) && xv > 0.0 && isfinite(cotv) && cotv > 0.0 &&
          isfinite(first))) {
        fprintf(stderr, "results not finite\n");
        return 1;
    }
    return 0;
}
