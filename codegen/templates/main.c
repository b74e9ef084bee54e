/*
 * crane-sim stand-alone simulator driver (generic: the model is in model.h,
 * model_data.c and model_kernels.c). No Python at run time.
 *
 * usage: MODEL_sim ROAD_FILE [-o OUT.csv] [-p PARAMS_FILE] [--speed V]
 *                  [--dt DT] [--t-end T] [--rtol R] [--atol A]
 *                  [--all-outputs] [--inputs exact|interval-mean] [--no-restart]
 *                  [--max-order Q] [--stab-lim]
 *                  [--stats] [--info]
 *
 * ROAD_FILE  the road under the front axle, one of ('#' comments skipped):
 *            "t z" pairs against time (s, m; comma, semicolon or blanks; no
 *            header or a header whose first name is t/time), times strictly
 *            increasing; or the distance files of crane-sim simulate
 *            (docs/roads.md): one elevation (m) per line, FILE@SPACING_M
 *            (default 0.064 m); a "distance, elevation" CSV with a header
 *            line (m unless the header says (ft), [in], _mm...); an ERD
 *            text file, FILE.erd#CHANNEL (number or SHORTNAM, default the
 *            first; units m, mm, ft, in from its header). Distance x becomes
 *            time (x - x_first) / speed. Linear between samples, held
 *            constant outside.
 *            Tire i sees the profile delayed by MODEL_TIRE_X[i] / speed.
 *            The vehicle starts at rest in static equilibrium at the first
 *            sample time; elevations are taken relative to the first sample.
 * -o FILE    output CSV (default tire_forces.csv; "-" for stdout): header
 *            "t,<tire force names>" then one row per output time, N.
 * -p FILE    parameter overrides, "full.name = value" lines (SI, '#'
 *            comments); the static equilibrium is then re-solved.
 * --speed V  forward speed for the tire delays, m/s (default DEFAULT_SPEED).
 * --dt DT    output every DT seconds from the first sample time (default:
 *            at every road sample time).
 * --t-end T  stop time, s (default: the last road sample time).
 * --rtol R, --atol A   CVODE tolerances (default 1e-8, 1e-10).
 * --all-outputs        write every output, not only the tire forces.
 * --inputs exact|interval-mean
 *            exact (default): each tire follows the piecewise-linear profile,
 *            delayed; the solver restarts at every delayed sample time where
 *            a velocity changes. interval-mean: on every output interval
 *            each tire gets its mean road velocity over the interval (the
 *            inputs of crane_model.simulate, for like-for-like comparisons;
 *            restarts only at output times). Same result when the delays are
 *            multiples of the sample interval.
 * --no-restart         at a road-velocity jump, stop exactly there and switch
 *            the input but keep CVODE's history (no CVodeReInit). For
 *            experiments: on the quarter trucks it was less accurate and
 *            not faster at equal accuracy.
 * --max-order Q        BDF order limit 1..5 (default 5).
 * --stab-lim           CVODE's BDF stability-limit detection.
 * --stats    print solver statistics to stderr.
 * --info     print the model's states, inputs, parameters, outputs and exit.
 *
 * Integration: CVODE, BDF, Newton iteration with the generated analytic
 * Jacobian, dense LU (default) or KLU sparse LU (compiled with
 * -DCRANE_USE_KLU). The road velocity under every tire is piecewise
 * constant; the solver stops exactly at each time where some tire's road
 * velocity jumps and restarts there (CVodeReInit) -- only there. Outputs in
 * between are CVODE's interpolant (no extra steps). An output at a jump time
 * uses the input after the jump; the last output uses the input before it.
 */
#define _POSIX_C_SOURCE 200809L   /* strtok_r, strcasecmp under -std=c99 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_types.h>
#include <sundials/sundials_version.h>
#ifdef CRANE_USE_KLU
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>
#else
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#endif

#include "crane_runtime.h"
#include "model.h"

#if SUNDIALS_VERSION_MAJOR >= 7
#define CRANE_COMM_NULL SUN_COMM_NULL
#else
#define CRANE_COMM_NULL NULL
#endif

static void die(const char *fmt, const char *a) {
    fprintf(stderr, "%s_sim: error: ", MODEL_NAME);
    fprintf(stderr, fmt, a);
    fputc('\n', stderr);
    exit(2);
}

/* ---------------------------------------------------------------- input files */

typedef struct { double *t, *z; int n, cap; } road_t;

/* Road files: the formats of crane_model/roads/profile_file.py (one column
 * FILE[@SPACING_M]; "distance, elevation" with a header line, units from the
 * header; ERD text, FILE.erd[#CHANNEL]) plus this driver's own time-based
 * "t z" file. Distance x becomes time (x - x_first) / speed. */

#define ROAD_LINE 65536
#define ERD_MAXCH 256
#define DEFAULT_SPACING 0.064

static void road_fail(const char *path, int lineno, const char *what, const char *line) {
    fprintf(stderr, "%s_sim: error: road file %s", MODEL_NAME, path);
    if (lineno > 0) fprintf(stderr, " line %d", lineno);
    fprintf(stderr, ": %s", what);
    if (line) {
        size_t n = strcspn(line, "\r\n");
        fprintf(stderr, ", got: %.*s", (int)(n > 200 ? 200 : n), line);
    }
    fputc('\n', stderr);
    exit(2);
}

static void road_push(road_t *r, double a, double b, const char *path) {
    if (r->n == r->cap) {
        r->cap = r->cap ? 2 * r->cap : 1024;
        r->t = (double *)realloc(r->t, sizeof(double) * (size_t)r->cap);
        r->z = (double *)realloc(r->z, sizeof(double) * (size_t)r->cap);
        if (!r->t || !r->z) die("out of memory reading %s", path);
    }
    r->t[r->n] = a;
    r->z[r->n] = b;
    r->n++;
}

/* Blank or comment line: nothing but blanks before an optional '#'. */
static int is_blank(const char *s) {
    while (*s == ' ' || *s == '\t') s++;
    return *s == '\0' || *s == '\n' || *s == '\r' || *s == '#';
}

/* Numbers of a data line (separators , ; tab blank; '#' ends it): count, or -1 if a token is not a number. */
static int split_numbers(const char *line, double *v, int max) {
    char buf[ROAD_LINE], *s = buf, *end;
    int n = 0;
    strncpy(buf, line, sizeof buf - 1);
    buf[sizeof buf - 1] = '\0';
    if ((end = strchr(buf, '#'))) *end = '\0';
    for (char *c = buf; *c; c++) if (*c == ',' || *c == ';' || *c == '\t' || *c == '\r' || *c == '\n') *c = ' ';
    for (;;) {
        double x;
        while (*s == ' ') s++;
        if (*s == '\0') return n;
        errno = 0;
        x = strtod(s, &end);
        if (end == s || errno || (*end != ' ' && *end != '\0')) return -1;
        if (n < max) v[n] = x;
        n++;
        s = end;
    }
}

static double length_unit(const char *name) {          /* m per unit, or NAN */
    char u[32];
    size_t n = 0;
    while (*name == ' ' || *name == '\t') name++;
    for (; name[n] && !isspace((unsigned char)name[n]) && n < sizeof u - 1; n++) u[n] = (char)tolower((unsigned char)name[n]);
    u[n] = '\0';
    if (n && u[n - 1] == '.') u[--n] = '\0';
    if (!strcmp(u, "m") || !strcmp(u, "meter") || !strcmp(u, "meters") || !strcmp(u, "metre") || !strcmp(u, "metres")) return 1.0;
    if (!strcmp(u, "mm") || !strncmp(u, "millimet", 8)) return 1e-3;
    if (!strcmp(u, "ft") || !strcmp(u, "feet") || !strcmp(u, "foot")) return 0.3048;
    if (!strcmp(u, "in") || !strcmp(u, "inch") || !strcmp(u, "inches")) return 0.0254;
    return NAN;
}

/* Unit of a header column name: "x (ft)", "x [in]" (any text: must be a length) or a suffix "_mm", " ft"; m if none. */
static double header_unit(const char *name) {
    char b[256];
    size_t n;
    strncpy(b, name, sizeof b - 1);
    b[sizeof b - 1] = '\0';
    n = strlen(b);
    while (n && (b[n - 1] == ' ' || b[n - 1] == '\r' || b[n - 1] == '\n')) b[--n] = '\0';
    if (n && (b[n - 1] == ')' || b[n - 1] == ']')) {
        char open = b[n - 1] == ')' ? '(' : '[', *o = strrchr(b, open);
        if (o) { b[n - 1] = '\0'; return length_unit(o + 1); }
    }
    for (size_t k = n; k > 0; k--) {
        if (b[k - 1] == '_' || b[k - 1] == ' ') {
            double f = length_unit(b + k);
            return isnan(f) ? 1.0 : f;             /* a suffix that is no unit: part of the name */
        }
    }
    return 1.0;
}

/* Header names: split at , ; tab when the line has any, else at blanks. */
static int split_header(const char *line, char names[][256], int max) {
    const char *seps = strpbrk(line, ",;\t") ? ",;\t\r\n" : " \r\n";
    char buf[ROAD_LINE], *tok, *save = NULL;
    int n = 0;
    strncpy(buf, line, sizeof buf - 1);
    buf[sizeof buf - 1] = '\0';
    for (tok = strtok_r(buf, seps, &save); tok; tok = strtok_r(NULL, seps, &save)) {
        while (*tok == ' ') tok++;
        if (!*tok) continue;
        if (n < max) { strncpy(names[n], tok, 255); names[n][255] = '\0'; }
        n++;
    }
    return n;
}

/* Values of an ERD keyword line: blank-separated when that gives nchan values, else 8-character fields. */
static int erd_values(const char *rest, int nchan, char vals[][64], int max) {
    char buf[ROAD_LINE], *tok, *save = NULL;
    int n = 0;
    size_t len;
    strncpy(buf, rest, sizeof buf - 1);
    buf[sizeof buf - 1] = '\0';
    buf[strcspn(buf, "\r\n")] = '\0';
    len = strlen(buf);
    for (tok = strtok_r(buf, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save)) n++;
    if (n == nchan) {
        strncpy(buf, rest, sizeof buf - 1);
        buf[strcspn(buf, "\r\n")] = '\0';
        n = 0;
        for (tok = strtok_r(buf, " \t", &save); tok && n < max; tok = strtok_r(NULL, " \t", &save)) { strncpy(vals[n], tok, 63); vals[n][63] = '\0'; n++; }
        return n;
    }
    strncpy(buf, rest, sizeof buf - 1);
    buf[strcspn(buf, "\r\n")] = '\0';
    n = 0;
    for (size_t k = 0; k < len && n < max; k += 8) {
        char f[9];
        size_t a = 0, b;
        strncpy(f, buf + k, 8);
        f[8] = '\0';
        while (f[a] == ' ') a++;
        b = strlen(f);
        while (b > a && f[b - 1] == ' ') f[--b] = '\0';
        if (b > a) { strncpy(vals[n], f + a, 63); vals[n][63] = '\0'; n++; }
    }
    return n;
}

static void read_erd(FILE *f, const char *path, const char *channel, double speed, road_t *r) {
    static char line[ROAD_LINE], shortnam[ROAD_LINE], unitsnam[ROAD_LINE], xunits[ROAD_LINE];
    static char names[ERD_MAXCH][64], units[ERD_MAXCH][64];
    double head[8], dx, zf, xf, v[ERD_MAXCH];
    int lineno = 1, n, nchan, npts, ch = 0, have_s = 0, have_u = 0, have_x = 0, ended = 0, unitline = 0;
    long count = 0;
    while (fgets(line, sizeof line, f)) { lineno++; if (!is_blank(line)) break; }
    {
        char buf[ROAD_LINE];
        strncpy(buf, line, sizeof buf - 1);
        buf[sizeof buf - 1] = '\0';
        n = split_numbers(buf, head, 8);
    }
    if (n < 6) road_fail(path, lineno, "ERD format line NCHAN, NPTS, NBYTES, KEY, ..., DX expected", line);
    nchan = (int)head[0]; npts = (int)head[1]; dx = head[5];
    if (nchan < 1 || nchan > ERD_MAXCH || npts < 1 || !(dx > 0) || !isfinite(dx)) road_fail(path, lineno, "ERD format line: NCHAN 1..256, NPTS >= 1 and DX > 0 expected", line);
    if ((int)head[2] != -1) road_fail(path, lineno, "binary ERD data (NBYTES != -1, a .bin file) is not read: export the ERD file as text", line);
    if ((int)head[3] != 1) road_fail(path, lineno, "ERD KEY must be 1 (equally spaced samples)", line);
    while (fgets(line, sizeof line, f)) {
        char kw[9];
        int k;
        lineno++;
        if (is_blank(line)) continue;
        for (k = 0; k < 8 && line[k] && line[k] != '\n' && line[k] != '\r'; k++) kw[k] = (char)toupper((unsigned char)line[k]);
        kw[k] = '\0';
        while (k > 0 && kw[k - 1] == ' ') kw[--k] = '\0';
        if (!strcmp(kw, "END")) { ended = 1; break; }
        if (strlen(line) <= 8) continue;
        if (!strcmp(kw, "SHORTNAM") && !have_s) { strcpy(shortnam, line + 8); have_s = 1; }
        else if (!strcmp(kw, "UNITSNAM") && !have_u) { strcpy(unitsnam, line + 8); have_u = 1; unitline = lineno; }
        else if (!strncmp(kw, "XUNITS", 6) && !have_x) { strcpy(xunits, line + 8); have_x = 1; }
    }
    if (!ended) road_fail(path, 0, "ERD header not closed by END", NULL);
    if (!have_u) road_fail(path, 0, "ERD header has no UNITSNAM line (the channels' units m, mm, ft or in)", NULL);
    if (!have_x) road_fail(path, 0, "ERD header has no XUNITS line (the distance unit m, mm, ft or in)", NULL);
    if (erd_values(unitsnam, nchan, units, ERD_MAXCH) != nchan) road_fail(path, unitline, "UNITSNAM needs one unit per channel", unitsnam);
    if (have_s) n = erd_values(shortnam, nchan, names, ERD_MAXCH); else n = 0;
    for (; n < nchan; n++) snprintf(names[n], sizeof names[n], "ch%d", n + 1);
    if (channel && *channel) {
        char *end;
        long c = strtol(channel, &end, 10);
        ch = -1;
        if (*end == '\0' && c >= 1 && c <= nchan) ch = (int)c - 1;
        for (n = 0; ch < 0 && n < nchan; n++) if (!strcasecmp(names[n], channel)) ch = n;
        if (ch < 0) {
            fprintf(stderr, "%s_sim: error: road file %s: no channel '%s': allowed 1..%d or one of", MODEL_NAME, path, channel, nchan);
            for (n = 0; n < nchan; n++) fprintf(stderr, " %s", names[n]);
            fputc('\n', stderr);
            exit(2);
        }
    }
    zf = length_unit(units[ch]);
    if (isnan(zf)) road_fail(path, unitline, "UNITSNAM: a length unit m, mm, ft or in expected", units[ch]);
    xf = length_unit(xunits);
    if (isnan(xf)) road_fail(path, 0, "XUNITS: a length unit m, mm, ft or in expected", xunits);
    while (fgets(line, sizeof line, f)) {
        int k;
        lineno++;
        if (is_blank(line)) continue;
        n = split_numbers(line, v, ERD_MAXCH);
        if (n < 0) road_fail(path, lineno, "ERD data: numbers expected", line);
        if (n > ERD_MAXCH) road_fail(path, lineno, "ERD data: more than 256 values on a line", NULL);
        for (k = 0; k < n; k++, count++) {
            if (!isfinite(v[k])) road_fail(path, lineno, "non-finite value", line);
            if (count % nchan == ch && count / nchan < npts) road_push(r, (double)(count / nchan) * dx * xf / speed, v[k] * zf, path);
        }
    }
    if (count != (long)nchan * npts) {
        char msg[160];
        snprintf(msg, sizeof msg, "%ld data values after END, the format line says NCHAN * NPTS = %ld", count, (long)nchan * npts);
        road_fail(path, 0, msg, NULL);
    }
}

static road_t read_road(const char *arg, double speed) {
    road_t r = {NULL, NULL, 0, 0};
    static char line[ROAD_LINE], path[4096], names[4][256];
    const char *channel = NULL;
    double spacing = NAN, v[4], xf = 1.0, zf = 1.0, x_first = 0.0, x_last = 0.0;
    int lineno = 0, kind = 0, header = 0;        /* kind: 1 one column, 2 "t z", 3 distance, elevation */
    struct stat st;
    FILE *f;
    strncpy(path, arg, sizeof path - 1);
    path[sizeof path - 1] = '\0';
    if (stat(path, &st) != 0) {                  /* FILE@SPACING or FILE#CHANNEL when FILE as given does not exist */
        char *at = strrchr(path, '@'), *hash = strrchr(path, '#'), *end;
        if (at) {
            *at = '\0';
            errno = 0;
            spacing = strtod(at + 1, &end);
            if (end == at + 1 || *end != '\0' || errno || !(spacing > 0) || !isfinite(spacing))
                die("road file spacing after '@' must be a number > 0 m (FILE@SPACING_M), not '%s'", at + 1);
        } else if (hash) {
            *hash = '\0';
            channel = hash + 1;
        }
    }
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) die("road file %s is a folder, not a file", path);
    f = fopen(path, "r");
    if (!f) die("cannot open road file %s", path);
    while (fgets(line, sizeof line, f)) {
        lineno++;
        if (!is_blank(line)) break;
        line[0] = '\0';
    }
    if (!strncasecmp(line, "ERDFILE", 7)) {
        if (!isnan(spacing)) die("road file %s: an ERD file gives its own sample interval: drop the @SPACING", path);
        read_erd(f, path, channel, speed, &r);
        fclose(f);
        if (r.n < 4) die("road file %s: need at least 4 samples", path);
        return r;
    }
    if (channel) die("road file %s: a #CHANNEL only for an ERD file (first line ERDFILEV2.00)", path);
    do {
        int n;
        if (is_blank(line)) continue;
        n = split_numbers(line, v, 4);
        if (n < 0 && !header && !kind) {                /* the header line decides the format */
            int nn = split_header(line, names, 4);
            char first[256];
            size_t k;
            header = 1;
            for (k = 0; names[0][k] && k < sizeof first - 1; k++) first[k] = (char)tolower((unsigned char)names[0][k]);
            first[k] = '\0';
            if (nn == 1) kind = 1;
            else if (nn == 2 && (!strcmp(first, "t") || !strncmp(first, "t_", 2) || !strncmp(first, "t ", 2) || !strncmp(first, "t(", 2) || !strncmp(first, "time", 4))) kind = 2;
            else if (nn == 2) {
                kind = 3;
                xf = header_unit(names[0]);
                zf = header_unit(names[1]);
                if (isnan(xf) || isnan(zf)) road_fail(path, lineno, "header: units must be m, mm, ft or in", line);
            } else road_fail(path, lineno, "header of one column (elevation) or two (distance, elevation or t, z) expected", line);
            continue;
        }
        if (!kind) kind = n == 1 ? 1 : 2;            /* no header: one elevation per line, or "t z" */
        if (kind == 1) {
            if (n != 1) road_fail(path, lineno, "one elevation in m per line expected", line);
            if (!isfinite(v[0])) road_fail(path, lineno, "non-finite value", line);
            road_push(&r, r.n * (isnan(spacing) ? DEFAULT_SPACING : spacing) / speed, v[0], path);
            continue;
        }
        if (n != 2) road_fail(path, lineno, kind == 2 ? "expected two numbers \"t z\"" : "expected two numbers \"distance, elevation\"", line);
        if (!isfinite(v[0]) || !isfinite(v[1])) road_fail(path, lineno, "non-finite value", line);
        if (kind == 3) {
            double x = v[0] * xf;
            if (r.n == 0) x_first = x;
            else if (!(x > x_last)) {
                char msg[200];
                snprintf(msg, sizeof msg, "distances must increase strictly (%.17g m after %.17g m)", x, x_last);
                road_fail(path, lineno, msg, NULL);
            }
            x_last = x;
            v[0] = (x - x_first) / speed;
            v[1] *= zf;
        } else if (r.n && !(v[0] > r.t[r.n - 1])) {
            char msg[200];
            snprintf(msg, sizeof msg, "times must increase strictly (%.17g after %.17g)", v[0], r.t[r.n - 1]);
            road_fail(path, lineno, msg, NULL);
        }
        road_push(&r, v[0], v[1], path);
    } while (fgets(line, sizeof line, f) && ++lineno);
    fclose(f);
    if (!isnan(spacing) && kind != 1) die("road file %s: only a one-column file takes @SPACING (the others give their own)", path);
    if (kind == 2 && r.n < 2) die("road file %s: need at least 2 samples \"t z\"", path);
    if (kind != 2 && r.n < 4) die("road file %s: need at least 4 samples", path);
    return r;
}

static int read_params(const char *path, double *p) {
    char line[4096];
    int lineno = 0, n = 0;
    FILE *f = fopen(path, "r");
    if (!f) die("cannot open parameter file %s", path);
    while (fgets(line, sizeof line, f)) {
        char *s = line, *eq, *name, *end, *hash;
        double v;
        int i;
        lineno++;
        if ((hash = strchr(s, '#'))) *hash = '\0';
        while (*s == ' ' || *s == '\t') s++;
        if (*s == '\0' || *s == '\n' || *s == '\r') continue;
        eq = strchr(s, '=');
        if (!eq) { fprintf(stderr, "%s_sim: error: %s line %d: expected \"name = value\"\n", MODEL_NAME, path, lineno); exit(2); }
        *eq = '\0';
        name = s;
        for (end = eq - 1; end >= name && (*end == ' ' || *end == '\t'); end--) *end = '\0';
        errno = 0;
        v = strtod(eq + 1, &end);
        while (*end == ' ' || *end == '\t' || *end == '\n' || *end == '\r') end++;
        if (end == eq + 1 || *end != '\0' || errno || !isfinite(v)) {
            fprintf(stderr, "%s_sim: error: %s line %d: %s: value is not a finite number\n", MODEL_NAME, path, lineno, name);
            exit(2);
        }
        i = crane_param_index(name);
        if (i < 0) {
            fprintf(stderr, "%s_sim: error: %s line %d: no parameter named '%s' (run with --info for the list)\n", MODEL_NAME, path, lineno, name);
            exit(2);
        }
        if (MODEL_P_DERIVED[i]) {
            fprintf(stderr, "%s_sim: error: %s line %d: %s is not settable: solved at static equilibrium\n", MODEL_NAME, path, lineno, name);
            exit(2);
        }
        if (v < MODEL_P_MIN[i] || v > MODEL_P_MAX[i]) {
            fprintf(stderr, "%s_sim: error: %s line %d: %s = %g is outside [%g, %g] %s\n", MODEL_NAME, path, lineno, name, v,
                    MODEL_P_MIN[i], MODEL_P_MAX[i], MODEL_PARAM_INFO[i].unit);
            exit(2);
        }
        p[i] = v;
        n++;
    }
    fclose(f);
    return n;
}

/* ------------------------------------------------- road velocity jump schedule */

/* Times (> t0, < t_end) where the road velocity of some tire changes, with the
 * velocity vector after each; u0 gets the velocities just after t0. */
typedef struct { double *t; double *u; int n; } jumps_t;

static double seg_slope(const road_t *r, int j) {        /* slope of segment j (after sample j) */
    if (j < 0 || j >= r->n - 1) return 0.0;
    return (r->z[j + 1] - r->z[j]) / (r->t[j + 1] - r->t[j]);
}

static jumps_t schedule(const road_t *r, const double *tau, double t0, double t_end, double tol, double *u0) {
    jumps_t J = {NULL, NULL, 0};
    int cap = 0, i, *next = (int *)calloc(NU > 0 ? NU : 1, sizeof(int)), *seg = (int *)calloc(NU > 0 ? NU : 1, sizeof(int));
    double u[NU > 0 ? NU : 1];
    for (i = 0; i < NU; i++) { seg[i] = -1; next[i] = 0; u[i] = 0.0; }
    for (;;) {
        double T = INFINITY;
        int changed = 0;
        for (i = 0; i < NU; i++)
            if (next[i] < r->n && r->t[next[i]] + tau[i] < T) T = r->t[next[i]] + tau[i];
        if (!(T < t_end - tol)) break;
        for (i = 0; i < NU; i++) {                           /* every tire event at T (within tol) */
            while (next[i] < r->n && r->t[next[i]] + tau[i] <= T + tol) seg[i] = next[i]++;
            {
                double v = seg_slope(r, seg[i]);
                if (v != u[i]) { u[i] = v; changed = 1; }
            }
        }
        if (T <= t0 + tol) continue;                         /* events up to t0 set the initial input */
        if (!changed) continue;
        if (J.n == cap) {
            cap = cap ? 2 * cap : 1024;
            J.t = (double *)realloc(J.t, sizeof(double) * (size_t)cap);
            J.u = (double *)realloc(J.u, sizeof(double) * (size_t)cap * (NU > 0 ? NU : 1));
            if (!J.t || !J.u) die("%s", "out of memory (road schedule)");
        }
        J.t[J.n] = T;
        memcpy(J.u + (size_t)J.n * NU, u, sizeof(double) * NU);
        J.n++;
    }
    /* initial input: recompute from scratch at t0 */
    for (i = 0; i < NU; i++) {
        int j = -1;
        while (j + 1 < r->n && r->t[j + 1] + tau[i] <= t0 + tol) j++;
        u0[i] = seg_slope(r, j);
    }
    free(next);
    free(seg);
    return J;
}

/* Elevation of the profile at time t (linear between samples, held outside);
 * *hint is a monotone search start. */
static double road_at(const road_t *r, double t, int *hint) {
    int j = *hint;
    if (t <= r->t[0]) return r->z[0];
    if (t >= r->t[r->n - 1]) return r->z[r->n - 1];
    if (j < 0 || j >= r->n - 1 || r->t[j] > t) j = 0;
    while (j + 1 < r->n - 1 && r->t[j + 1] <= t) j++;
    *hint = j;
    return r->z[j] + (r->z[j + 1] - r->z[j]) * (t - r->t[j]) / (r->t[j + 1] - r->t[j]);
}

/* --inputs interval-mean: on every output interval [T_k, T_k+1] each tire gets
 * the mean road velocity (y_i(T_k+1) - y_i(T_k)) / (T_k+1 - T_k), as the Python
 * path (crane_model.simulate.road_inputs) does; jumps only at output times. */
static jumps_t schedule_interval_mean(const road_t *r, const double *tau, const double *tout, int nout, double *u0) {
    jumps_t J = {NULL, NULL, 0};
    int i, k, *hint = (int *)calloc(NU > 0 ? NU : 1, sizeof(int));
    double *y0 = (double *)calloc(NU > 0 ? NU : 1, sizeof(double)), *y1 = (double *)calloc(NU > 0 ? NU : 1, sizeof(double));
    double u[NU > 0 ? NU : 1], prev[NU > 0 ? NU : 1];
    J.t = (double *)malloc(sizeof(double) * (size_t)(nout > 1 ? nout : 1));
    J.u = (double *)malloc(sizeof(double) * (size_t)(nout > 1 ? nout : 1) * (NU > 0 ? NU : 1));
    if (!J.t || !J.u || !hint || !y0 || !y1) die("%s", "out of memory (road schedule)");
    for (i = 0; i < NU; i++) y0[i] = road_at(r, tout[0] - tau[i], &hint[i]);
    for (k = 0; k + 1 < nout; k++) {
        int changed = 0;
        double h = tout[k + 1] - tout[k];
        for (i = 0; i < NU; i++) {
            y1[i] = road_at(r, tout[k + 1] - tau[i], &hint[i]);
            u[i] = (y1[i] - y0[i]) / h;
            y0[i] = y1[i];
            if (k > 0 && u[i] != prev[i]) changed = 1;
        }
        memcpy(prev, u, sizeof(double) * NU);
        if (k == 0) { memcpy(u0, u, sizeof(double) * NU); continue; }
        if (!changed) continue;
        J.t[J.n] = tout[k];
        memcpy(J.u + (size_t)J.n * NU, u, sizeof(double) * NU);
        J.n++;
    }
    free(hint); free(y0); free(y1);
    return J;
}

/* ------------------------------------------------------------- CVODE callbacks */

typedef struct {
    crane_kernel ode, jac, out;
    double u[NU > 0 ? NU : 1];
    double p[NP];
    const casadi_int *sp;           /* Jacobian sparsity: nrow, ncol, colind[ncol+1], row[nnz] */
    double *jnz;                    /* Jacobian nonzeros (dense build) */
} model_t;

static int rhs(sunrealtype t, N_Vector x, N_Vector xdot, void *ud) {
    model_t *m = (model_t *)ud;
    (void)t;
    return crane_kernel_call(&m->ode, N_VGetArrayPointer(x), m->u, m->p, N_VGetArrayPointer(xdot)) ? -1 : 0;
}

static int jac(sunrealtype t, N_Vector x, N_Vector fx, SUNMatrix J, void *ud, N_Vector t1, N_Vector t2, N_Vector t3) {
    model_t *m = (model_t *)ud;
    const casadi_int *colind = m->sp + 2, *row = m->sp + 2 + NX + 1;
    casadi_int c, k;
    (void)t; (void)fx; (void)t1; (void)t2; (void)t3;
#ifdef CRANE_USE_KLU
    {
        sunindextype *ip = SM_INDEXPTRS_S(J), *iv = SM_INDEXVALS_S(J);
        for (c = 0; c <= NX; c++) ip[c] = (sunindextype)colind[c];
        for (k = 0; k < colind[NX]; k++) iv[k] = (sunindextype)row[k];
        return crane_kernel_call(&m->jac, N_VGetArrayPointer(x), m->u, m->p, SM_DATA_S(J)) ? -1 : 0;
    }
#else
    {
        sunrealtype *a = SM_DATA_D(J);
        if (crane_kernel_call(&m->jac, N_VGetArrayPointer(x), m->u, m->p, m->jnz)) return -1;
        memset(a, 0, sizeof(sunrealtype) * NX * NX);
        for (c = 0; c < NX; c++)
            for (k = colind[c]; k < colind[c + 1]; k++) a[row[k] + c * NX] = m->jnz[k];
        return 0;
    }
#endif
}

typedef struct { long nst, nfe, nje, nsetups, netf, nni, ncfn; } cv_stats;

static void add_stats(void *cv, cv_stats *s) {   /* CVodeReInit resets the counters */
    long v;
    CVodeGetNumSteps(cv, &v); s->nst += v;
    CVodeGetNumRhsEvals(cv, &v); s->nfe += v;
    CVodeGetNumJacEvals(cv, &v); s->nje += v;
    CVodeGetNumLinSolvSetups(cv, &v); s->nsetups += v;
    CVodeGetNumErrTestFails(cv, &v); s->netf += v;
    CVodeGetNumNonlinSolvIters(cv, &v); s->nni += v;
    CVodeGetNumNonlinSolvConvFails(cv, &v); s->ncfn += v;
}

static void check_flag(int flag, const char *what) {
    if (flag < 0) {
        fprintf(stderr, "%s_sim: error: CVODE %s failed: %s\n", MODEL_NAME, what, CVodeGetReturnFlagName(flag));
        exit(3);
    }
}

static void print_info(void) {
    int i;
    printf("model %s (crane-sim %s; codes: %s)\n", MODEL_NAME, CRANE_SIM_VERSION, MODEL_CODES[0] ? MODEL_CODES : "(none)");
    printf("states (%d):\n", NX);
    for (i = 0; i < NX; i++) printf("  x[%d] %s [%s] = %.10g  %s\n", i, MODEL_STATE_INFO[i].name, MODEL_STATE_INFO[i].unit, MODEL_X0[i], MODEL_STATE_INFO[i].description);
    printf("inputs (%d):\n", NU);
    for (i = 0; i < NU; i++) printf("  u[%d] %s [%s] tire_x = %g m\n", i, MODEL_INPUT_INFO[i].name, MODEL_INPUT_INFO[i].unit, MODEL_TIRE_X[i]);
    printf("parameters (%d):\n", NP);
    for (i = 0; i < NP; i++) printf("  p[%d] %s [%s] = %.17g%s  %s\n", i, MODEL_PARAM_INFO[i].name, MODEL_PARAM_INFO[i].unit, MODEL_P[i],
                                    MODEL_P_DERIVED[i] ? " (derived)" : "", MODEL_PARAM_INFO[i].description);
    printf("outputs (%d):\n", NY);
    for (i = 0; i < NY; i++) printf("  y[%d] %s [%s]  %s\n", i, MODEL_OUTPUT_INFO[i].name, MODEL_OUTPUT_INFO[i].unit, MODEL_OUTPUT_INFO[i].description);
}

static double num_arg(int argc, char **argv, int *i) {
    char *end;
    double v;
    if (*i + 1 >= argc) die("%s needs a value", argv[*i]);
    v = strtod(argv[*i + 1], &end);
    if (*end != '\0' || !isfinite(v)) die("bad number for option: %s", argv[*i + 1]);
    (*i)++;
    return v;
}

/* ----------------------------------------------------------------------- main */

int main(int argc, char **argv) {
    const char *road_path = NULL, *out_path = "tire_forces.csv", *param_path = NULL;
    double speed = DEFAULT_SPEED, dt_out = 0.0, t_end = NAN, rtol = 1e-8, atol = 1e-10;
    int all_outputs = 0, stats = 0, restart = 1, interval_mean = 0, max_order = 5, stab_lim = 0, i, k;
    model_t m;
    double x0[NX], tau[NU > 0 ? NU : 1], y[NY];
    road_t road;
    jumps_t jumps;
    double t0, tol, t, *tout_all;
    long n_reinit = 0;
    int nout, ncol, *cols;
    FILE *out;
    char tmp_path[4096];
    SUNContext ctx;
    N_Vector xv;
    SUNMatrix A;
    SUNLinearSolver LS;
    void *cv;
    N_Vector yo;
    cv_stats st = {0, 0, 0, 0, 0, 0, 0};

    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-o")) { if (++i >= argc) die("%s", "-o needs a file"); out_path = argv[i]; }
        else if (!strcmp(a, "-p")) { if (++i >= argc) die("%s", "-p needs a file"); param_path = argv[i]; }
        else if (!strcmp(a, "--speed")) speed = num_arg(argc, argv, &i);
        else if (!strcmp(a, "--dt")) dt_out = num_arg(argc, argv, &i);
        else if (!strcmp(a, "--t-end")) t_end = num_arg(argc, argv, &i);
        else if (!strcmp(a, "--rtol")) rtol = num_arg(argc, argv, &i);
        else if (!strcmp(a, "--atol")) atol = num_arg(argc, argv, &i);
        else if (!strcmp(a, "--all-outputs")) all_outputs = 1;
        else if (!strcmp(a, "--stats")) stats = 1;
        else if (!strcmp(a, "--no-restart")) restart = 0;
        else if (!strcmp(a, "--inputs")) {
            if (++i >= argc) die("%s", "--inputs needs exact or interval-mean");
            if (!strcmp(argv[i], "interval-mean")) interval_mean = 1;
            else if (strcmp(argv[i], "exact")) die("--inputs must be exact or interval-mean, not %s", argv[i]);
        }
        else if (!strcmp(a, "--max-order")) max_order = (int)num_arg(argc, argv, &i);
        else if (!strcmp(a, "--stab-lim")) stab_lim = 1;
        else if (!strcmp(a, "--info")) { print_info(); return 0; }
        else if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            printf("usage: %s ROAD_FILE [-o OUT.csv] [-p PARAMS_FILE] [--speed V] [--dt DT] [--t-end T]\n"
                   "       [--rtol R] [--atol A] [--all-outputs] [--inputs exact|interval-mean] [--no-restart]\n"
                   "       [--max-order Q] [--stab-lim] [--stats] [--info]\n", argv[0]);
            return 0;
        }
        else if (a[0] == '-' && a[1] != '\0') die("unknown option %s (see --help)", a);
        else if (road_path) die("more than one road file given (%s)", a);
        else road_path = a;
    }
    if (!road_path) die("%s", "no road file given (see --help)");
    if (!(speed > 0)) die("%s", "--speed must be > 0 m/s");
    if (dt_out < 0 || !(rtol > 0) || !(atol > 0)) die("%s", "--dt must be >= 0, --rtol and --atol > 0");

    /* parameters and initial state */
    memcpy(m.p, MODEL_P, sizeof(m.p));
    memcpy(x0, MODEL_X0, sizeof(x0));
    if (param_path && read_params(param_path, m.p) > 0) {
        char msg[512];
        double pin[NP];
        memcpy(pin, m.p, sizeof(pin));
        if (crane_solve_equilibrium(pin, x0, m.p, msg, sizeof msg)) die("%s", msg);
    }

    /* road, delays, jump schedule, output times */
    road = read_road(road_path, speed);
    t0 = road.t[0];
    if (isnan(t_end)) t_end = road.t[road.n - 1];
    if (!(t_end > t0)) die("%s", "--t-end must be after the first road sample time");
    for (i = 0; i < NU; i++) tau[i] = MODEL_TIRE_X[i] / speed;
    {
        double hmin = INFINITY;
        for (k = 1; k < road.n; k++) if (road.t[k] - road.t[k - 1] < hmin) hmin = road.t[k] - road.t[k - 1];
        tol = fmin(1e-9, 1e-6 * hmin) * fmax(1.0, fabs(t_end));
    }
    if (dt_out > 0) nout = (int)floor((t_end - t0) / dt_out * (1 + 1e-12)) + 1;
    else { for (nout = 0; nout < road.n && road.t[nout] <= t_end + tol; nout++) {} }
    if (nout < 1) die("%s", "no output times (check --dt and --t-end)");
    tout_all = (double *)malloc(sizeof(double) * (size_t)nout);
    if (!tout_all) die("%s", "out of memory (output times)");
    for (k = 0; k < nout; k++) tout_all[k] = dt_out > 0 ? t0 + k * dt_out : road.t[k];
    if (tout_all[nout - 1] > t_end) tout_all[nout - 1] = t_end;
    if (interval_mean) {
        if (nout < 2) die("%s", "--inputs interval-mean needs at least 2 output times");
        jumps = schedule_interval_mean(&road, tau, tout_all, nout, m.u);
    } else {
        jumps = schedule(&road, tau, t0, t_end, tol, m.u);
    }

    /* kernels, CVODE */
    if (CRANE_KERNEL_INIT(&m.ode, MODEL_ODE) || CRANE_KERNEL_INIT(&m.jac, MODEL_JAC) || CRANE_KERNEL_INIT(&m.out, MODEL_OUT))
        die("%s", "out of memory (kernels)");
    m.sp = MODEL_FN(MODEL_JAC, sparsity_out)(0);
    m.jnz = (double *)malloc(sizeof(double) * (size_t)(m.sp[2 + NX] > 0 ? m.sp[2 + NX] : 1));
    if (SUNContext_Create(CRANE_COMM_NULL, &ctx)) die("%s", "SUNContext_Create failed");
    xv = N_VNew_Serial(NX, ctx);
    memcpy(N_VGetArrayPointer(xv), x0, sizeof(x0));
#ifdef CRANE_USE_KLU
    A = SUNSparseMatrix(NX, NX, (sunindextype)m.sp[2 + NX], CSC_MAT, ctx);
    LS = SUNLinSol_KLU(xv, A, ctx);
#else
    A = SUNDenseMatrix(NX, NX, ctx);
    LS = SUNLinSol_Dense(xv, A, ctx);
#endif
    cv = CVodeCreate(CV_BDF, ctx);
    if (!xv || !A || !LS || !cv) die("%s", "SUNDIALS setup failed");
    check_flag(CVodeInit(cv, rhs, t0, xv), "CVodeInit");
    check_flag(CVodeSStolerances(cv, rtol, atol), "CVodeSStolerances");
    check_flag(CVodeSetUserData(cv, &m), "CVodeSetUserData");
    check_flag(CVodeSetLinearSolver(cv, LS, A), "CVodeSetLinearSolver");
    check_flag(CVodeSetJacFn(cv, jac), "CVodeSetJacFn");
    check_flag(CVodeSetMaxNumSteps(cv, 1000000), "CVodeSetMaxNumSteps");
    if (max_order < 1 || max_order > 5) die("%s", "--max-order must be 1..5");
    check_flag(CVodeSetMaxOrd(cv, max_order), "CVodeSetMaxOrd");
    if (stab_lim) check_flag(CVodeSetStabLimDet(cv, SUNTRUE), "CVodeSetStabLimDet");

    /* output file (written beside, renamed at the end) */
    ncol = all_outputs ? NY : NU;
    cols = (int *)malloc(sizeof(int) * (size_t)(ncol > 0 ? ncol : 1));
    for (i = 0; i < ncol; i++) cols[i] = all_outputs ? i : MODEL_TIRE_OUTPUT[i];
    if (!strcmp(out_path, "-")) out = stdout;
    else {
        snprintf(tmp_path, sizeof tmp_path, "%s.tmp", out_path);
        out = fopen(tmp_path, "w");
        if (!out) die("cannot write output file %s", out_path);
    }
    fprintf(out, "t");
    for (i = 0; i < ncol; i++) fprintf(out, ",%s", MODEL_OUTPUT_INFO[cols[i]].name);
    fprintf(out, "\n");

    /* integrate: stop (and restart) only at road-velocity jumps */
    t = t0;
    yo = N_VClone(xv);
    {
        int e = 0;
        k = 0;
        while (k < nout) {
            double tout = tout_all[k];
            double tev = e < jumps.n ? jumps.t[e] : INFINITY;
            if (tout <= t + tol) {                            /* output at the current point */
                crane_kernel_call(&m.out, N_VGetArrayPointer(xv), m.u, m.p, y);
                fprintf(out, "%.17g", tout);
                for (i = 0; i < ncol; i++) fprintf(out, ",%.17g", y[cols[i]]);
                fprintf(out, "\n");
                k++;
                continue;
            }
            check_flag(CVodeSetStopTime(cv, tev < t_end ? tev : t_end), "CVodeSetStopTime");
            if (tev <= tout + tol) {                           /* to the jump, switch input, restart */
                check_flag(CVode(cv, tev, xv, &t, CV_NORMAL), "CVode");
                t = tev;
                memcpy(m.u, jumps.u + (size_t)e * NU, sizeof(double) * NU);
                e++;
                if (restart) {
                    add_stats(cv, &st);
                    check_flag(CVodeReInit(cv, t, xv), "CVodeReInit");
                    n_reinit++;
                }
            } else {                                           /* to the output time (interpolated) */
                double tr;
                check_flag(CVode(cv, tout, yo, &tr, CV_NORMAL), "CVode");
                crane_kernel_call(&m.out, N_VGetArrayPointer(yo), m.u, m.p, y);
                fprintf(out, "%.17g", tout);
                for (i = 0; i < ncol; i++) fprintf(out, ",%.17g", y[cols[i]]);
                fprintf(out, "\n");
                /* continue from the solver's state: copy it back so the next
                 * stop at the current point outputs the right state */
                memcpy(N_VGetArrayPointer(xv), N_VGetArrayPointer(yo), sizeof(double) * NX);
                t = tout;
                k++;
            }
        }
    }
    if (out != stdout) {
        if (fclose(out) != 0 || rename(tmp_path, out_path) != 0) {
            remove(tmp_path);
            die("cannot write output file %s", out_path);
        }
    }
    if (stats) {
        add_stats(cv, &st);
        fprintf(stderr, "stats: steps=%ld rhs=%ld jac=%ld lin_setups=%ld err_fails=%ld newton_iters=%ld conv_fails=%ld restarts=%ld "
                "outputs=%d linsol=%s\n", st.nst, st.nfe, st.nje, st.nsetups, st.netf, st.nni, st.ncfn, n_reinit, nout,
#ifdef CRANE_USE_KLU
                "klu"
#else
                "dense"
#endif
        );
    }
    N_VDestroy(yo);
    CVodeFree(&cv);
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    N_VDestroy(xv);
    SUNContext_Free(&ctx);
    crane_kernel_free(&m.ode); crane_kernel_free(&m.jac); crane_kernel_free(&m.out);
    free(m.jnz); free(cols); free(road.t); free(road.z); free(jumps.t); free(jumps.u); free(tout_all);
    return 0;
}
