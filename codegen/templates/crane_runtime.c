/* crane-sim runtime helpers: see crane_runtime.h. */
#include "crane_runtime.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int crane_kernel_init(crane_kernel *k, crane_eval_fn eval, crane_work_fn work) {
    casadi_int n_arg, n_res, n_iw, n_w;
    memset(k, 0, sizeof(*k));
    if (work(&n_arg, &n_res, &n_iw, &n_w)) return -1;
    k->eval = eval;
    k->arg = (const casadi_real **)calloc((size_t)(n_arg > 3 ? n_arg : 3), sizeof(casadi_real *));
    k->res = (casadi_real **)calloc((size_t)(n_res > 1 ? n_res : 1), sizeof(casadi_real *));
    k->iw = (casadi_int *)calloc((size_t)(n_iw > 0 ? n_iw : 1), sizeof(casadi_int));
    k->w = (casadi_real *)calloc((size_t)(n_w > 0 ? n_w : 1), sizeof(casadi_real));
    return (k->arg && k->res && k->iw && k->w) ? 0 : -1;
}

void crane_kernel_free(crane_kernel *k) {
    free((void *)k->arg); free(k->res); free(k->iw); free(k->w);
    memset(k, 0, sizeof(*k));
}

int crane_kernel_call(crane_kernel *k, const double *a0, const double *a1, const double *a2, double *r0) {
    k->arg[0] = a0; k->arg[1] = a1; k->arg[2] = a2;
    k->res[0] = r0;
    return k->eval(k->arg, k->res, k->iw, k->w, 0);
}

void crane_scatter(const casadi_int *sp, const double *nz, double *dense) {
    casadi_int nrow = sp[0], ncol = sp[1], c, k;
    const casadi_int *colind = sp + 2, *row = sp + 2 + ncol + 1;
    memset(dense, 0, sizeof(double) * (size_t)(nrow * ncol));
    for (c = 0; c < ncol; c++)
        for (k = colind[c]; k < colind[c + 1]; k++) dense[row[k] + c * nrow] = nz[k];
}

int crane_param_index(const char *name) {
    int i;
    for (i = 0; i < NP; i++)
        if (strcmp(MODEL_PARAM_INFO[i].name, name) == 0) return i;
    return -1;
}

int crane_lu_solve(int n, double *A, double *b, int *piv) {
    int i, j, k;
    for (k = 0; k < n; k++) {              /* LU with partial pivoting */
        int p = k;
        double best = fabs(A[k + k * n]);
        for (i = k + 1; i < n; i++)
            if (fabs(A[i + k * n]) > best) { best = fabs(A[i + k * n]); p = i; }
        if (!(best > 0.0)) return -1;
        piv[k] = p;
        if (p != k) {
            for (j = 0; j < n; j++) { double t = A[k + j * n]; A[k + j * n] = A[p + j * n]; A[p + j * n] = t; }
        }
        for (i = k + 1; i < n; i++) {
            double l = A[i + k * n] /= A[k + k * n];
            for (j = k + 1; j < n; j++) A[i + j * n] -= l * A[k + j * n];
        }
    }
    for (k = 0; k < n; k++) {              /* forward: L y = P b */
        double t = b[piv[k]]; b[piv[k]] = b[k]; b[k] = t;
        for (i = k + 1; i < n; i++) b[i] -= A[i + k * n] * b[k];
    }
    for (k = n - 1; k >= 0; k--) {         /* backward: U z = y */
        for (j = k + 1; j < n; j++) b[k] -= A[k + j * n] * b[j];
        b[k] /= A[k + k * n];
    }
    return 0;
}

static double max_abs(int n, const double *v) {
    double m = 0.0;
    int i;
    for (i = 0; i < n; i++) {
        if (!isfinite(v[i])) return INFINITY;
        if (fabs(v[i]) > m) m = fabs(v[i]);
    }
    return m;
}

int crane_solve_equilibrium(const double *p_in, double *x_out, double *p_out, char *msg, size_t msglen) {
    enum { NW = NX + NDERIVED };
    const double tol = 1e-9;
    const int max_iter = 60;
    crane_kernel G, J, OUT;
    double w[NW], wn[NW], r[NW], rn[NW], step[NW], scale[NW], plin[NP], y[NY], u0[NU > 0 ? NU : 1];
    double *A = (double *)malloc(sizeof(double) * NW * NW);
    const casadi_int *jsp = MODEL_FN(MODEL_STATIC_JAC, sparsity_out)(0);
    double *jnz = (double *)malloc(sizeof(double) * (size_t)(jsp[2 + jsp[1]] + 1));
    int piv[NW], i, it, rc = 0;
    double norm, nnew = INFINITY;

    if (!A || !jnz || CRANE_KERNEL_INIT(&G, MODEL_STATIC) || CRANE_KERNEL_INIT(&J, MODEL_STATIC_JAC) || CRANE_KERNEL_INIT(&OUT, MODEL_OUT)) {
        snprintf(msg, msglen, "out of memory");
        free(A); free(jnz);
        return -1;
    }
    memcpy(plin, p_in, sizeof(plin));
    if (P_LIFT_OFF_INDEX >= 0) plin[P_LIFT_OFF_INDEX] = 0.0;   /* tires linear while solving */
    for (i = 0; i < NX; i++) { w[i] = MODEL_X0[i]; scale[i] = MODEL_X_NOMINAL[i]; }
    for (i = 0; i < NDERIVED; i++) {
        w[NX + i] = p_in[MODEL_DERIVED[i]];
        scale[NX + i] = fabs(w[NX + i]) > 1e-300 ? fabs(w[NX + i]) : 1e-300;
    }
    crane_kernel_call(&G, w, plin, NULL, r);
    norm = max_abs(NW, r);
    for (it = 1; it <= max_iter; it++) {
        double lam = 1.0, smax = 0.0;
        crane_kernel_call(&J, w, plin, NULL, jnz);
        crane_scatter(jsp, jnz, A);
        for (i = 0; i < NW; i++) step[i] = -r[i];
        if (crane_lu_solve(NW, A, step, piv)) {
            snprintf(msg, msglen, "static equilibrium of %s: singular Jacobian (a mechanism without support?)", MODEL_NAME);
            rc = -1;
            goto done;
        }
        for (;;) {
            for (i = 0; i < NW; i++) wn[i] = w[i] + lam * step[i];
            crane_kernel_call(&G, wn, plin, NULL, rn);
            nnew = max_abs(NW, rn);
            if (isfinite(nnew) && (nnew < norm || nnew <= tol)) break;
            lam *= 0.5;
            if (lam < 1e-8) break;
        }
        for (i = 0; i < NW; i++) {
            double s = fabs(lam * step[i]) / scale[i];
            if (s > smax) smax = s;
        }
        memcpy(w, wn, sizeof(w));
        memcpy(r, rn, sizeof(r));
        norm = nnew;
        if (norm <= tol * 1e-3 || (norm <= tol && smax < 1e-13)) break;
    }
    if (!isfinite(norm) || norm > tol) {
        snprintf(msg, msglen, "static equilibrium of %s did not converge: residual %.3g", MODEL_NAME, norm);
        rc = -1;
        goto done;
    }
    for (i = 0; i < NX; i++) x_out[i] = w[i];
    for (i = 0; i < MODEL_N_FIXED; i++) x_out[MODEL_FIXED_INDEX[i]] = MODEL_FIXED_VALUE[i];
    memcpy(p_out, p_in, sizeof(double) * NP);
    for (i = 0; i < NDERIVED; i++) p_out[MODEL_DERIVED[i]] = w[NX + i];
    for (i = 0; i < NU; i++) u0[i] = 0.0;
    memcpy(plin, p_out, sizeof(plin));
    if (P_LIFT_OFF_INDEX >= 0) plin[P_LIFT_OFF_INDEX] = 0.0;
    crane_kernel_call(&OUT, x_out, u0, plin, y);
    for (i = 0; i < NU; i++) {
        if (!(y[MODEL_TIRE_OUTPUT[i]] > 0.0)) {
            snprintf(msg, msglen, "%s cannot stand: tire %s would have to pull the road (static force <= 0)",
                     MODEL_NAME, MODEL_OUTPUT_INFO[MODEL_TIRE_OUTPUT[i]].name);
            rc = -1;
            goto done;
        }
    }
done:
    crane_kernel_free(&G); crane_kernel_free(&J); crane_kernel_free(&OUT);
    free(A); free(jnz);
    return rc;
}
