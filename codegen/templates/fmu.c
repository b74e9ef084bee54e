/*
 * crane-sim FMI 2.0 Model Exchange wrapper around the generated kernels.
 * Generic: the model is in model.h / model_data.c / model_kernels.c and the
 * FMU options in fmu_config.h. Value references (see modelDescription.xml):
 *
 *   [VR_P,  VR_P + NP)   parameters (derived ones: calculatedParameter)
 *   [VR_X,  VR_X + NX)   continuous states
 *   [VR_DX, VR_DX + NX)  state derivatives
 *   [VR_U,  VR_U + NU)   road velocity under each tire (inputs, or internal)
 *   [VR_Y,  VR_Y + NY)   outputs (tire forces, connection forces, others)
 *   [VR_R, ...)          internal road only: speed, then the profile t[], z[]
 *
 * Initialisation: the states start at the static equilibrium. If a
 * parameter was changed before fmi2ExitInitializationMode, the equilibrium
 * (and the derived parameters) is re-solved there from the new values.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "crane_runtime.h"
#include "fmu_config.h"
#include "model.h"

#define VR_P  0
#define VR_X  (VR_P + NP)
#define VR_DX (VR_X + NX)
#define VR_U  (VR_DX + NX)
#define VR_Y  (VR_U + NU)
#define VR_R  (VR_Y + NY)
#if FMU_INTERNAL_ROAD
#define NROAD (1 + 2 * FMU_ROAD_N)
#else
#define NROAD 0
#endif
#define NVR (VR_R + NROAD)

enum { S_INSTANTIATED, S_INIT, S_EVENT, S_CONT, S_TERMINATED, S_ERROR };

typedef struct {
    double r[NVR];
    double time;
    int state;
    int dirty_ode, dirty_out, dirty_jac, params_set;
    int logging;
    char *name;
    fmi2CallbackFunctions cb;
    crane_kernel ode, out, jac;
    double *J;                 /* [ode; y] x [x; u], dense column-major */
    double *Jnz;               /* its nonzeros (generated kernel output) */
    const casadi_int *Jsp;
#if FMU_INTERNAL_ROAD
    int seg[NU > 0 ? NU : 1];  /* current profile segment of each tire */
#endif
} inst_t;

static void logf_(inst_t *c, fmi2Status st, const char *cat, const char *fmt, ...) {
    char buf[1024];
    va_list ap;
    if (!c || !c->cb.logger) return;
    if (st == fmi2OK && !c->logging) return;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    c->cb.logger(c->cb.componentEnvironment, c->name, st, cat, "%s", buf);
}

/* ----------------------------------------------------------- internal road */
#if FMU_INTERNAL_ROAD
static const double *road_t(const inst_t *c) { return c->r + VR_R + 1; }
static const double *road_z(const inst_t *c) { return c->r + VR_R + 1 + FMU_ROAD_N; }
static double road_tau(const inst_t *c, int i) { return MODEL_TIRE_X[i] / c->r[VR_R]; }

static double seg_slope(const inst_t *c, int j) {
    const double *t = road_t(c), *z = road_z(c);
    if (j < 0 || j >= FMU_ROAD_N - 1) return 0.0;
    return (z[j + 1] - z[j]) / (t[j + 1] - t[j]);
}

static double road_tol(const inst_t *c) { return 1e-9 * fmax(1.0, fabs(c->time)); }

/* Advance every tire's segment to the current time (right-continuous). */
static void road_update(inst_t *c) {
    const double *t = road_t(c);
    int i;
    for (i = 0; i < NU; i++) {
        double tau = road_tau(c, i), tol = road_tol(c);
        while (c->seg[i] + 1 < FMU_ROAD_N && t[c->seg[i] + 1] + tau <= c->time + tol) c->seg[i]++;
        c->r[VR_U + i] = seg_slope(c, c->seg[i]);
    }
    c->dirty_ode = c->dirty_out = c->dirty_jac = 1;
}

static double road_next_event(const inst_t *c) {
    const double *t = road_t(c);
    double next = INFINITY;
    int i;
    for (i = 0; i < NU; i++) {
        int j = c->seg[i] + 1;
        if (j < FMU_ROAD_N) {
            double te = t[j] + road_tau(c, i);
            if (te < next) next = te;
        }
    }
    return next;
}
#endif

/* ---------------------------------------------------------------- kernels */
static int eval_ode(inst_t *c) {
    if (c->dirty_ode) {
        if (crane_kernel_call(&c->ode, c->r + VR_X, c->r + VR_U, c->r + VR_P, c->r + VR_DX)) return -1;
        c->dirty_ode = 0;
    }
    return 0;
}

static int eval_out(inst_t *c) {
    if (c->dirty_out) {
        if (crane_kernel_call(&c->out, c->r + VR_X, c->r + VR_U, c->r + VR_P, c->r + VR_Y)) return -1;
        c->dirty_out = 0;
    }
    return 0;
}

static int eval_all(inst_t *c) { return eval_ode(c) || eval_out(c); }

static void touch(inst_t *c) { c->dirty_ode = c->dirty_out = c->dirty_jac = 1; }

/* --------------------------------------------------------------- lifecycle */
const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    inst_t *c = (inst_t *)comp;
    (void)n; (void)cats;
    if (!c) return fmi2Error;
    c->logging = on ? 1 : 0;
    return fmi2OK;
}

static void reset_values(inst_t *c) {
    int i;
    memset(c->r, 0, sizeof(c->r));
    memcpy(c->r + VR_P, MODEL_P, sizeof(double) * NP);
    memcpy(c->r + VR_X, MODEL_X0, sizeof(double) * NX);
#if FMU_INTERNAL_ROAD
    c->r[VR_R] = FMU_ROAD_SPEED;
    memcpy(c->r + VR_R + 1, FMU_ROAD_T, sizeof(double) * FMU_ROAD_N);
    memcpy(c->r + VR_R + 1 + FMU_ROAD_N, FMU_ROAD_Z, sizeof(double) * FMU_ROAD_N);
    for (i = 0; i < NU; i++) c->seg[i] = -1;
#else
    (void)i;
#endif
    c->time = 0.0;
    c->params_set = 0;
    touch(c);
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    inst_t *c;
    (void)location; (void)visible;
    if (!cb || !cb->allocateMemory || !cb->freeMemory) return NULL;
    if (type != fmi2ModelExchange) {
        if (cb->logger) cb->logger(cb->componentEnvironment, name, fmi2Error, "error", "%s is a Model Exchange FMU only", MODEL_NAME);
        return NULL;
    }
    if (!guid || strcmp(guid, FMU_GUID) != 0) {
        if (cb->logger) cb->logger(cb->componentEnvironment, name, fmi2Error, "error", "GUID mismatch: %s, expected %s", guid ? guid : "(null)", FMU_GUID);
        return NULL;
    }
    c = (inst_t *)cb->allocateMemory(1, sizeof(inst_t));
    if (!c) return NULL;
    c->cb = *cb;
    c->logging = logging ? 1 : 0;
    c->name = (char *)cb->allocateMemory(strlen(name ? name : "") + 1, 1);
    if (c->name) strcpy(c->name, name ? name : "");
    c->J = (double *)cb->allocateMemory((size_t)(NX + NY) * (NX + NU) + 1, sizeof(double));
    c->Jsp = MODEL_FN(MODEL_ID, fmu_jac_sparsity_out)(0);
    c->Jnz = (double *)cb->allocateMemory((size_t)c->Jsp[2 + c->Jsp[1]] + 1, sizeof(double));
    if (!c->name || !c->J || !c->Jnz || CRANE_KERNEL_INIT(&c->ode, MODEL_ODE) || CRANE_KERNEL_INIT(&c->out, MODEL_OUT) ||
        CRANE_KERNEL_INIT(&c->jac, MODEL_FN(MODEL_ID, fmu_jac))) {
        if (cb->logger) cb->logger(cb->componentEnvironment, name, fmi2Error, "error", "out of memory");
        return NULL;
    }
    reset_values(c);
    c->state = S_INSTANTIATED;
    return c;
}

void fmi2FreeInstance(fmi2Component comp) {
    inst_t *c = (inst_t *)comp;
    if (!c) return;
    crane_kernel_free(&c->ode); crane_kernel_free(&c->out); crane_kernel_free(&c->jac);
    c->cb.freeMemory(c->J);
    c->cb.freeMemory(c->Jnz);
    c->cb.freeMemory(c->name);
    c->cb.freeMemory(c);
}

/* The mode changes that only record the new state (the FMI 2.0 state machine). */
static fmi2Status enter_state(fmi2Component comp, int state) {
    inst_t *c = (inst_t *)comp;
    if (!c) return fmi2Error;
    c->state = state;
    return fmi2OK;
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean tolDef, fmi2Real tol, fmi2Real start, fmi2Boolean stopDef, fmi2Real stop) {
    inst_t *c = (inst_t *)comp;
    (void)tolDef; (void)tol; (void)stopDef; (void)stop;
    if (!c) return fmi2Error;
    c->time = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) { return enter_state(comp, S_INIT); }

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    inst_t *c = (inst_t *)comp;
    if (!c) return fmi2Error;
    if (c->params_set) {
        char msg[512];
        double pin[NP], x[NX], p[NP];
        memcpy(pin, c->r + VR_P, sizeof(pin));
        if (crane_solve_equilibrium(pin, x, p, msg, sizeof msg)) {
            logf_(c, fmi2Error, "error", "%s", msg);
            c->state = S_ERROR;
            return fmi2Error;
        }
        memcpy(c->r + VR_X, x, sizeof(x));
        memcpy(c->r + VR_P, p, sizeof(p));
        logf_(c, fmi2OK, "log", "parameters changed: static equilibrium re-solved");
    }
#if FMU_INTERNAL_ROAD
    {
        int i;
        const double *t = road_t(c);
        if (!(c->r[VR_R] > 0)) { logf_(c, fmi2Error, "error", "road.speed must be > 0 m/s"); return fmi2Error; }
        for (i = 1; i < FMU_ROAD_N; i++)
            if (!(t[i] > t[i - 1])) { logf_(c, fmi2Error, "error", "road.t must increase strictly"); return fmi2Error; }
        road_update(c);
    }
#endif
    touch(c);
    c->state = S_EVENT;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp) { return enter_state(comp, S_TERMINATED); }

fmi2Status fmi2Reset(fmi2Component comp) {
    if (comp) reset_values((inst_t *)comp);
    return enter_state(comp, S_INSTANTIATED);
}

/* --------------------------------------------------------- get / set values */
fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    inst_t *c = (inst_t *)comp;
    size_t k;
    if (!c) return fmi2Error;
    if (nvr && eval_all(c)) { logf_(c, fmi2Error, "error", "model evaluation failed"); return fmi2Error; }
    for (k = 0; k < nvr; k++) {
        if (vr[k] >= NVR) { logf_(c, fmi2Error, "error", "unknown value reference %u", vr[k]); return fmi2Error; }
        value[k] = c->r[vr[k]];
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    inst_t *c = (inst_t *)comp;
    size_t k;
    if (!c) return fmi2Error;
    for (k = 0; k < nvr; k++) {
        fmi2ValueReference v = vr[k];
        if (v >= NVR) { logf_(c, fmi2Error, "error", "unknown value reference %u", v); return fmi2Error; }
        if (v < VR_X) {                                    /* parameter */
            int i = (int)v;
            if (MODEL_P_DERIVED[i]) { logf_(c, fmi2Error, "error", "%s is solved at static equilibrium, not settable", MODEL_PARAM_INFO[i].name); return fmi2Error; }
            if (c->state != S_INSTANTIATED && c->state != S_INIT) { logf_(c, fmi2Error, "error", "parameter %s is fixed after initialization", MODEL_PARAM_INFO[i].name); return fmi2Error; }
            if (!(value[k] >= MODEL_P_MIN[i] && value[k] <= MODEL_P_MAX[i])) {
                logf_(c, fmi2Error, "error", "%s = %g outside [%g, %g] %s", MODEL_PARAM_INFO[i].name, value[k], MODEL_P_MIN[i], MODEL_P_MAX[i], MODEL_PARAM_INFO[i].unit);
                return fmi2Error;
            }
            if (value[k] != c->r[v]) c->params_set = 1;
        } else if (v >= VR_X && v < VR_DX) {               /* state start value (guess) or state */
        } else if (v >= VR_U && v < VR_Y) {                /* input */
            if (FMU_INTERNAL_ROAD) { logf_(c, fmi2Error, "error", "the road is internal: road velocities are not inputs"); return fmi2Error; }
        } else if (v >= VR_R) {                            /* internal road parameters */
            if (c->state != S_INSTANTIATED && c->state != S_INIT) { logf_(c, fmi2Error, "error", "road parameters are fixed after initialization"); return fmi2Error; }
        } else {
            logf_(c, fmi2Error, "error", "value reference %u (derivative or output) cannot be set", v);
            return fmi2Error;
        }
        c->r[v] = value[k];
    }
    touch(c);
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c; (void)s; return fmi2Error; }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)c; (void)s; return fmi2Error; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c; (void)s; return fmi2Error; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) { (void)c; (void)s; (void)n; return fmi2Error; }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) { (void)c; (void)s; (void)b; (void)n; return fmi2Error; }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) { (void)c; (void)b; (void)n; (void)s; return fmi2Error; }

/* Directional derivatives of derivatives/outputs w.r.t. states/inputs from the
 * generated dense Jacobian d[ode; y]/d[x; u]. */
fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference vUnknown[], size_t nUnknown,
                                        const fmi2ValueReference vKnown[], size_t nKnown, const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    inst_t *c = (inst_t *)comp;
    size_t a, b;
    const int nrow = NX + NY;
    if (!c) return fmi2Error;
    if (c->dirty_jac) {
        if (crane_kernel_call(&c->jac, c->r + VR_X, c->r + VR_U, c->r + VR_P, c->Jnz)) return fmi2Error;
        crane_scatter(c->Jsp, c->Jnz, c->J);
        c->dirty_jac = 0;
    }
    for (a = 0; a < nUnknown; a++) {
        int row;
        double s = 0.0;
        if (vUnknown[a] >= VR_DX && vUnknown[a] < VR_U) row = (int)(vUnknown[a] - VR_DX);
        else if (vUnknown[a] >= VR_Y && vUnknown[a] < VR_R) row = NX + (int)(vUnknown[a] - VR_Y);
        else { logf_(c, fmi2Error, "error", "directional derivative: %u is not a derivative or output", vUnknown[a]); return fmi2Error; }
        for (b = 0; b < nKnown; b++) {
            int col;
            if (vKnown[b] >= VR_X && vKnown[b] < VR_DX) col = (int)(vKnown[b] - VR_X);
            else if (vKnown[b] >= VR_U && vKnown[b] < VR_Y && !FMU_INTERNAL_ROAD) col = NX + (int)(vKnown[b] - VR_U);
            else { logf_(c, fmi2Error, "error", "directional derivative: %u is not a state or input", vKnown[b]); return fmi2Error; }
            s += c->J[row + (size_t)col * nrow] * dvKnown[b];
        }
        dvUnknown[a] = s;
    }
    return fmi2OK;
}

/* ---------------------------------------------------------- model exchange */
fmi2Status fmi2EnterEventMode(fmi2Component comp) { return enter_state(comp, S_EVENT); }

fmi2Status fmi2NewDiscreteStates(fmi2Component comp, fmi2EventInfo *ev) {
    inst_t *c = (inst_t *)comp;
    if (!c || !ev) return fmi2Error;
    ev->newDiscreteStatesNeeded = fmi2False;
    ev->terminateSimulation = fmi2False;
    ev->nominalsOfContinuousStatesChanged = fmi2False;
    ev->valuesOfContinuousStatesChanged = fmi2False;
    ev->nextEventTimeDefined = fmi2False;
    ev->nextEventTime = 0.0;
#if FMU_INTERNAL_ROAD
    {
        double te;
        road_update(c);
        te = road_next_event(c);
        if (isfinite(te)) { ev->nextEventTimeDefined = fmi2True; ev->nextEventTime = te; }
    }
#endif
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component comp) { return enter_state(comp, S_CONT); }

fmi2Status fmi2CompletedIntegratorStep(fmi2Component comp, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    (void)comp; (void)noSetFMUStatePriorToCurrentPoint;
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component comp, fmi2Real time) {
    inst_t *c = (inst_t *)comp;
    if (!c) return fmi2Error;
    c->time = time;
    return fmi2OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component comp, const fmi2Real x[], size_t nx) {
    inst_t *c = (inst_t *)comp;
    if (!c || nx != NX) return fmi2Error;
    memcpy(c->r + VR_X, x, sizeof(double) * NX);
    touch(c);
    return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component comp, fmi2Real dx[], size_t nx) {
    inst_t *c = (inst_t *)comp;
    if (!c || nx != NX) return fmi2Error;
    if (eval_ode(c)) { logf_(c, fmi2Error, "error", "right-hand side evaluation failed"); return fmi2Error; }
    memcpy(dx, c->r + VR_DX, sizeof(double) * NX);
    return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component comp, fmi2Real z[], size_t nz) {
    (void)comp; (void)z;
    return nz == 0 ? fmi2OK : fmi2Error;
}

fmi2Status fmi2GetContinuousStates(fmi2Component comp, fmi2Real x[], size_t nx) {
    inst_t *c = (inst_t *)comp;
    if (!c || nx != NX) return fmi2Error;
    memcpy(x, c->r + VR_X, sizeof(double) * NX);
    return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component comp, fmi2Real xn[], size_t nx) {
    (void)comp;
    if (nx != NX) return fmi2Error;
    memcpy(xn, MODEL_X_NOMINAL, sizeof(double) * NX);
    return fmi2OK;
}

/* ------------------------------------------- co-simulation: not provided */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], const fmi2Real v[]) { (void)c; (void)vr; (void)n; (void)o; (void)v; return fmi2Error; }
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], fmi2Real v[]) { (void)c; (void)vr; (void)n; (void)o; (void)v; return fmi2Error; }
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean nsp) { (void)c; (void)t; (void)h; (void)nsp; return fmi2Error; }
fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) { (void)c; (void)s; (void)v; return fmi2Error; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) { (void)c; (void)s; (void)v; return fmi2Error; }
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) { (void)c; (void)s; (void)v; return fmi2Error; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) { (void)c; (void)s; (void)v; return fmi2Error; }
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) { (void)c; (void)s; (void)v; return fmi2Error; }
