/*
 * crane-sim engine: the serial N_Vector operations CVODES and IDAS spend most of a step in,
 * compiled here with the kernels and installed in the solver's template vector (its clones
 * copy the operation table).
 *
 * Why: a SUNDIALS library may be built without optimisation (Debian's libsundials 6.4.1 is:
 * every local spilled to the stack, ~20 instructions per element of a linear sum). These
 * loops are the serial module's arithmetic, unchanged, at the driver's optimisation level,
 * and the fused operations (linear combination, scale-add-multi, vector arrays) replace
 * SUNDIALS' fallback of one linear sum per term. Only the data layout of
 * N_VNew_Serial is relied on (NV_DATA_S, NV_LENGTH_S).
 */
#include <math.h>
#include <nvector/nvector_serial.h>

/* The element loops are also compiled for AVX2 and picked at load time (GCC's function multi-versioning
   on x86-64 Linux); no FMA, so every element's arithmetic is the same IEEE operations on either path. */
#ifndef CN_SIMD
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define CN_SIMD __attribute__((target_clones("avx2", "default")))
#else
#define CN_SIMD
#endif
#endif

#define CN_D(v) NV_DATA_S(v)
#define CN_N(v) NV_LENGTH_S(v)

CN_SIMD static void cn_linearsum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
    const realtype *xd = CN_D(x), *yd = CN_D(y);
    realtype *zd = CN_D(z);
    sunindextype i, n = CN_N(x);
    for (i = 0; i < n; i++) zd[i] = a * xd[i] + b * yd[i];
}

CN_SIMD static void cn_const(realtype c, N_Vector z) {
    realtype *zd = CN_D(z);
    sunindextype i, n = CN_N(z);
    for (i = 0; i < n; i++) zd[i] = c;
}

CN_SIMD static void cn_prod(N_Vector x, N_Vector y, N_Vector z) {
    const realtype *xd = CN_D(x), *yd = CN_D(y);
    realtype *zd = CN_D(z);
    sunindextype i, n = CN_N(x);
    for (i = 0; i < n; i++) zd[i] = xd[i] * yd[i];
}

CN_SIMD static void cn_div(N_Vector x, N_Vector y, N_Vector z) {
    const realtype *xd = CN_D(x), *yd = CN_D(y);
    realtype *zd = CN_D(z);
    sunindextype i, n = CN_N(x);
    for (i = 0; i < n; i++) zd[i] = xd[i] / yd[i];
}

CN_SIMD static void cn_scale(realtype c, N_Vector x, N_Vector z) {
    const realtype *xd = CN_D(x);
    realtype *zd = CN_D(z);
    sunindextype i, n = CN_N(x);
    for (i = 0; i < n; i++) zd[i] = c * xd[i];
}

CN_SIMD static void cn_abs(N_Vector x, N_Vector z) {
    const realtype *xd = CN_D(x);
    realtype *zd = CN_D(z);
    sunindextype i, n = CN_N(x);
    for (i = 0; i < n; i++) zd[i] = fabs(xd[i]);
}

CN_SIMD static void cn_inv(N_Vector x, N_Vector z) {
    const realtype *xd = CN_D(x);
    realtype *zd = CN_D(z);
    sunindextype i, n = CN_N(x);
    for (i = 0; i < n; i++) zd[i] = 1.0 / xd[i];
}

static void cn_addconst(N_Vector x, realtype b, N_Vector z) {
    const realtype *xd = CN_D(x);
    realtype *zd = CN_D(z);
    sunindextype i, n = CN_N(x);
    for (i = 0; i < n; i++) zd[i] = xd[i] + b;
}

static realtype cn_dotprod(N_Vector x, N_Vector y) {
    const realtype *xd = CN_D(x), *yd = CN_D(y);
    realtype s = 0.0;
    sunindextype i, n = CN_N(x);
    for (i = 0; i < n; i++) s += xd[i] * yd[i];
    return s;
}

static realtype cn_maxnorm(N_Vector x) {
    const realtype *xd = CN_D(x);
    realtype m = 0.0;
    sunindextype i, n = CN_N(x);
    for (i = 0; i < n; i++) if (fabs(xd[i]) > m) m = fabs(xd[i]);
    return m;
}

CN_SIMD static realtype cn_wsqrsum(N_Vector x, N_Vector w) {
    const realtype *xd = CN_D(x), *wd = CN_D(w);
    realtype s = 0.0;
    sunindextype i, n = CN_N(x);
    for (i = 0; i < n; i++) { realtype p = xd[i] * wd[i]; s += p * p; }
    return s;
}

CN_SIMD static realtype cn_wsqrsummask(N_Vector x, N_Vector w, N_Vector id) {
    const realtype *xd = CN_D(x), *wd = CN_D(w), *idd = CN_D(id);
    realtype s = 0.0;
    sunindextype i, n = CN_N(x);
    for (i = 0; i < n; i++) if (idd[i] > 0.0) { realtype p = xd[i] * wd[i]; s += p * p; }
    return s;
}

static realtype cn_wrmsnorm(N_Vector x, N_Vector w) { return sqrt(cn_wsqrsum(x, w) / (realtype)CN_N(x)); }

static realtype cn_wrmsnormmask(N_Vector x, N_Vector w, N_Vector id) { return sqrt(cn_wsqrsummask(x, w, id) / (realtype)CN_N(x)); }

static realtype cn_min(N_Vector x) {
    const realtype *xd = CN_D(x);
    realtype m = xd[0];
    sunindextype i, n = CN_N(x);
    for (i = 1; i < n; i++) if (xd[i] < m) m = xd[i];
    return m;
}

CN_SIMD static int cn_linearcombination(int nv, realtype *c, N_Vector *X, N_Vector z) {
    realtype *zd = CN_D(z);
    sunindextype i, n = CN_N(z);
    int k;
    if (nv < 1) return -1;
    if (X[0] == z) {
        if (c[0] != 1.0) for (i = 0; i < n; i++) zd[i] *= c[0];
    } else {
        const realtype *x0 = CN_D(X[0]);
        for (i = 0; i < n; i++) zd[i] = c[0] * x0[i];
    }
    for (k = 1; k < nv; k++) {
        const realtype *xk = CN_D(X[k]);
        realtype ck = c[k];
        for (i = 0; i < n; i++) zd[i] += ck * xk[i];
    }
    return 0;
}

CN_SIMD static int cn_scaleaddmulti(int nv, realtype *a, N_Vector x, N_Vector *Y, N_Vector *Z) {
    const realtype *xd = CN_D(x);
    sunindextype i, n = CN_N(x);
    int k;
    for (k = 0; k < nv; k++) {
        const realtype *yd = CN_D(Y[k]);
        realtype *zd = CN_D(Z[k]), ak = a[k];
        for (i = 0; i < n; i++) zd[i] = ak * xd[i] + yd[i];
    }
    return 0;
}

static int cn_dotprodmulti(int nv, N_Vector x, N_Vector *Y, realtype *d) {
    int k;
    for (k = 0; k < nv; k++) d[k] = cn_dotprod(x, Y[k]);
    return 0;
}

static int cn_linearsumvectorarray(int nv, realtype a, N_Vector *X, realtype b, N_Vector *Y, N_Vector *Z) {
    int k;
    for (k = 0; k < nv; k++) cn_linearsum(a, X[k], b, Y[k], Z[k]);
    return 0;
}

static int cn_scalevectorarray(int nv, realtype *c, N_Vector *X, N_Vector *Z) {
    int k;
    for (k = 0; k < nv; k++) cn_scale(c[k], X[k], Z[k]);
    return 0;
}

static int cn_constvectorarray(int nv, realtype c, N_Vector *Z) {
    int k;
    for (k = 0; k < nv; k++) cn_const(c, Z[k]);
    return 0;
}

static int cn_wrmsnormvectorarray(int nv, N_Vector *X, N_Vector *W, realtype *m) {
    int k;
    for (k = 0; k < nv; k++) m[k] = cn_wrmsnorm(X[k], W[k]);
    return 0;
}

static int cn_wrmsnormmaskvectorarray(int nv, N_Vector *X, N_Vector *W, N_Vector id, realtype *m) {
    int k;
    for (k = 0; k < nv; k++) m[k] = cn_wrmsnormmask(X[k], W[k], id);
    return 0;
}

static int cn_scaleaddmultivectorarray(int nvec, int nsum, realtype *a, N_Vector *X, N_Vector **Y, N_Vector **Z) {
    int j, k;
    for (j = 0; j < nvec; j++)
        for (k = 0; k < nsum; k++) cn_linearsum(a[k], X[j], 1.0, Y[k][j], Z[k][j]);
    return 0;
}

CN_SIMD static int cn_linearcombinationvectorarray(int nvec, int nsum, realtype *c, N_Vector **X, N_Vector *Z) {
    int j, k;
    for (j = 0; j < nvec; j++) {
        realtype *zd = CN_D(Z[j]);
        sunindextype i, n = CN_N(Z[j]);
        if (X[0][j] == Z[j]) {
            if (c[0] != 1.0) for (i = 0; i < n; i++) zd[i] *= c[0];
        } else {
            const realtype *x0 = CN_D(X[0][j]);
            for (i = 0; i < n; i++) zd[i] = c[0] * x0[i];
        }
        for (k = 1; k < nsum; k++) {
            const realtype *xk = CN_D(X[k][j]);
            for (i = 0; i < n; i++) zd[i] += c[k] * xk[i];
        }
    }
    return 0;
}

/* Install the operations above in v (before any solver clones it). */
static void crane_fast_nvector(N_Vector v) {
    N_Vector_Ops o = v->ops;
    o->nvlinearsum = cn_linearsum;
    o->nvconst = cn_const;
    o->nvprod = cn_prod;
    o->nvdiv = cn_div;
    o->nvscale = cn_scale;
    o->nvabs = cn_abs;
    o->nvinv = cn_inv;
    o->nvaddconst = cn_addconst;
    o->nvdotprod = cn_dotprod;
    o->nvmaxnorm = cn_maxnorm;
    o->nvwrmsnorm = cn_wrmsnorm;
    o->nvwrmsnormmask = cn_wrmsnormmask;
    o->nvmin = cn_min;
    o->nvdotprodlocal = cn_dotprod;
    o->nvmaxnormlocal = cn_maxnorm;
    o->nvminlocal = cn_min;
    o->nvwsqrsumlocal = cn_wsqrsum;
    o->nvwsqrsummasklocal = cn_wsqrsummask;
    o->nvlinearcombination = cn_linearcombination;
    o->nvscaleaddmulti = cn_scaleaddmulti;
    o->nvdotprodmulti = cn_dotprodmulti;
    o->nvlinearsumvectorarray = cn_linearsumvectorarray;
    o->nvscalevectorarray = cn_scalevectorarray;
    o->nvconstvectorarray = cn_constvectorarray;
    o->nvwrmsnormvectorarray = cn_wrmsnormvectorarray;
    o->nvwrmsnormmaskvectorarray = cn_wrmsnormmaskvectorarray;
    o->nvscaleaddmultivectorarray = cn_scaleaddmultivectorarray;
    o->nvlinearcombinationvectorarray = cn_linearcombinationvectorarray;
}
