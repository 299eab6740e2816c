/* Compiled by tests/c_abi.rs against the FMI 2.0 standard headers (from fmpy) and the
 * cbindgen header of this FMU. Every exported function is assigned to the standard's
 * function-pointer type, so any signature drift is a compile error (-Werror).
 * Linked against the built shared library and run: checks version and platform. */
#include <stdio.h>
#include <string.h>

#include "fmi2Functions.h"
#include "HybridTransmission.h"

/* Common functions */
static fmi2GetTypesPlatformTYPE *const p_GetTypesPlatform = fmi2GetTypesPlatform;
static fmi2GetVersionTYPE *const p_GetVersion = fmi2GetVersion;
static fmi2SetDebugLoggingTYPE *const p_SetDebugLogging = fmi2SetDebugLogging;
static fmi2InstantiateTYPE *const p_Instantiate = fmi2Instantiate;
static fmi2FreeInstanceTYPE *const p_FreeInstance = fmi2FreeInstance;
static fmi2SetupExperimentTYPE *const p_SetupExperiment = fmi2SetupExperiment;
static fmi2EnterInitializationModeTYPE *const p_EnterInitializationMode = fmi2EnterInitializationMode;
static fmi2ExitInitializationModeTYPE *const p_ExitInitializationMode = fmi2ExitInitializationMode;
static fmi2TerminateTYPE *const p_Terminate = fmi2Terminate;
static fmi2ResetTYPE *const p_Reset = fmi2Reset;
static fmi2GetRealTYPE *const p_GetReal = fmi2GetReal;
static fmi2GetIntegerTYPE *const p_GetInteger = fmi2GetInteger;
static fmi2GetBooleanTYPE *const p_GetBoolean = fmi2GetBoolean;
static fmi2GetStringTYPE *const p_GetString = fmi2GetString;
static fmi2SetRealTYPE *const p_SetReal = fmi2SetReal;
static fmi2SetIntegerTYPE *const p_SetInteger = fmi2SetInteger;
static fmi2SetBooleanTYPE *const p_SetBoolean = fmi2SetBoolean;
static fmi2SetStringTYPE *const p_SetString = fmi2SetString;
static fmi2GetFMUstateTYPE *const p_GetFMUstate = fmi2GetFMUstate;
static fmi2SetFMUstateTYPE *const p_SetFMUstate = fmi2SetFMUstate;
static fmi2FreeFMUstateTYPE *const p_FreeFMUstate = fmi2FreeFMUstate;
static fmi2SerializedFMUstateSizeTYPE *const p_SerializedFMUstateSize = fmi2SerializedFMUstateSize;
static fmi2SerializeFMUstateTYPE *const p_SerializeFMUstate = fmi2SerializeFMUstate;
static fmi2DeSerializeFMUstateTYPE *const p_DeSerializeFMUstate = fmi2DeSerializeFMUstate;
static fmi2GetDirectionalDerivativeTYPE *const p_GetDirectionalDerivative = fmi2GetDirectionalDerivative;
/* Co-simulation functions */
static fmi2SetRealInputDerivativesTYPE *const p_SetRealInputDerivatives = fmi2SetRealInputDerivatives;
static fmi2GetRealOutputDerivativesTYPE *const p_GetRealOutputDerivatives = fmi2GetRealOutputDerivatives;
static fmi2DoStepTYPE *const p_DoStep = fmi2DoStep;
static fmi2CancelStepTYPE *const p_CancelStep = fmi2CancelStep;
static fmi2GetStatusTYPE *const p_GetStatus = fmi2GetStatus;
static fmi2GetRealStatusTYPE *const p_GetRealStatus = fmi2GetRealStatus;
static fmi2GetIntegerStatusTYPE *const p_GetIntegerStatus = fmi2GetIntegerStatus;
static fmi2GetBooleanStatusTYPE *const p_GetBooleanStatus = fmi2GetBooleanStatus;
static fmi2GetStringStatusTYPE *const p_GetStringStatus = fmi2GetStringStatus;

/* All 34, so none is unused and a missing one is noticed by the count. */
static const void *const all[] = {
    (const void *)&p_GetTypesPlatform, (const void *)&p_GetVersion,
    (const void *)&p_SetDebugLogging, (const void *)&p_Instantiate,
    (const void *)&p_FreeInstance, (const void *)&p_SetupExperiment,
    (const void *)&p_EnterInitializationMode, (const void *)&p_ExitInitializationMode,
    (const void *)&p_Terminate, (const void *)&p_Reset,
    (const void *)&p_GetReal, (const void *)&p_GetInteger,
    (const void *)&p_GetBoolean, (const void *)&p_GetString,
    (const void *)&p_SetReal, (const void *)&p_SetInteger,
    (const void *)&p_SetBoolean, (const void *)&p_SetString,
    (const void *)&p_GetFMUstate, (const void *)&p_SetFMUstate,
    (const void *)&p_FreeFMUstate, (const void *)&p_SerializedFMUstateSize,
    (const void *)&p_SerializeFMUstate, (const void *)&p_DeSerializeFMUstate,
    (const void *)&p_GetDirectionalDerivative, (const void *)&p_SetRealInputDerivatives,
    (const void *)&p_GetRealOutputDerivatives, (const void *)&p_DoStep,
    (const void *)&p_CancelStep, (const void *)&p_GetStatus,
    (const void *)&p_GetRealStatus, (const void *)&p_GetIntegerStatus,
    (const void *)&p_GetBooleanStatus, (const void *)&p_GetStringStatus,
};

int main(void) {
    const char *version = p_GetVersion();
    const char *platform = p_GetTypesPlatform();
    size_t n = sizeof all / sizeof all[0];
    if (n != 34) {
        fprintf(stderr, "expected 34 functions, have %u\n", (unsigned)n);
        return 1;
    }
    if (version == NULL || strcmp(version, fmi2Version) != 0 || strcmp(version, "2.0") != 0) {
        fprintf(stderr, "fmi2GetVersion() = \"%s\", expected \"2.0\"\n", version ? version : "(NULL)");
        return 2;
    }
    if (platform == NULL || strcmp(platform, fmi2TypesPlatform) != 0 || strcmp(platform, "default") != 0) {
        fprintf(stderr, "fmi2GetTypesPlatform() = \"%s\", expected \"default\"\n", platform ? platform : "(NULL)");
        return 3;
    }
    /* A NULL component must be refused, not dereferenced. */
    if (p_DoStep(NULL, 0.0, 0.1, fmi2True) != fmi2Error) {
        fprintf(stderr, "fmi2DoStep(NULL, ...) did not return fmi2Error\n");
        return 4;
    }
    printf("OK %s %s %u\n", version, platform, (unsigned)n);
    return 0;
}
