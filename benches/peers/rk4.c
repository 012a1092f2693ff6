/* Classical RK4 over the CasADi-generated closed-loop right-hand side `rhs(t, y) -> dy`
 * (written by casadi_c.py, which also compiles this file against it). Hand-written, as a
 * user would write it around CasADi's C code; the same step formula and time grid as
 * toolkit/src/integrate/rk4.rs (t_k = k h, y += h/6 (k1 + 2 (k2 + k3) + k4)).
 *
 *   rk4 Y0_FILE HORIZON DT
 *
 * Y0_FILE: the initial ODE state, whitespace-separated. Prints one JSON object: the wall time
 * of the loop alone (clock_gettime, CLOCK_MONOTONIC), the final state, the RHS evaluations. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "rhs.h"

/* Work arrays of the generated function, sized by rhs_work. */
struct work {
    const casadi_real **arg;
    casadi_real **res;
    casadi_int *iw;
    casadi_real *w;
};

static void fail(const char *why, const char *what) {
    fprintf(stderr, "rk4: %s: %s\n", why, what);
    exit(2);
}

static void eval(struct work *wk, double t, const double *y, double *dy) {
    wk->arg[0] = &t;
    wk->arg[1] = y;
    wk->res[0] = dy;
    if (rhs(wk->arg, wk->res, wk->iw, wk->w, 0) != 0) {
        fprintf(stderr, "rk4: rhs failed at t = %g\n", t);
        exit(1);
    }
}

static void stage(int n, double *tmp, const double *y, double a, const double *k) {
    for (int i = 0; i < n; i++) tmp[i] = y[i] + a * k[i];
}

static double seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(int argc, char **argv) {
    if (argc != 4) fail("usage", "rk4 Y0_FILE HORIZON DT");
    const int n = (int)rhs_sparsity_in(1)[0];
    double horizon = strtod(argv[2], NULL), dt = strtod(argv[3], NULL);
    if (!(horizon > 0) || !(dt > 0)) fail("HORIZON and DT must be positive", argv[2]);
    /* the step count of rk4.rs: ceil(horizon / dt − 1e-9), at least 1 */
    long steps = (long)ceil(horizon / dt - 1e-9);
    if (steps < 1) steps = 1;
    const double h = horizon / steps;

    double *buf = calloc(6 * (size_t)n, sizeof(double));
    double *y = buf, *k1 = buf + n, *k2 = buf + 2 * n, *k3 = buf + 3 * n, *k4 = buf + 4 * n,
           *tmp = buf + 5 * n;
    FILE *f = fopen(argv[1], "r");
    if (!f) fail("cannot open", argv[1]);
    for (int i = 0; i < n; i++)
        if (fscanf(f, "%lf", &y[i]) != 1) fail("too few numbers for the state in", argv[1]);
    fclose(f);

    casadi_int sz_arg, sz_res, sz_iw, sz_w;
    rhs_work(&sz_arg, &sz_res, &sz_iw, &sz_w);
    struct work wk = {
        malloc(sizeof(casadi_real *) * (size_t)sz_arg),
        malloc(sizeof(casadi_real *) * (size_t)sz_res),
        malloc(sizeof(casadi_int) * (size_t)(sz_iw > 0 ? sz_iw : 1)),
        malloc(sizeof(casadi_real) * (size_t)(sz_w > 0 ? sz_w : 1)),
    };

    const double start = seconds();
    for (long k = 0; k < steps; k++) {
        const double t = h * (double)k;
        eval(&wk, t, y, k1);
        stage(n, tmp, y, 0.5 * h, k1);
        eval(&wk, t + 0.5 * h, tmp, k2);
        stage(n, tmp, y, 0.5 * h, k2);
        eval(&wk, t + 0.5 * h, tmp, k3);
        stage(n, tmp, y, h, k3);
        eval(&wk, t + h, tmp, k4);
        for (int i = 0; i < n; i++) y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
    const double elapsed = seconds() - start;

    printf("{\"median_s\": %.9g, \"rhs_evaluations\": %ld, \"final_state\": [", elapsed, 4 * steps);
    for (int i = 0; i < n; i++) printf("%s%.17g", i ? ", " : "", y[i]);
    printf("]}\n");
    free(buf);
    free(wk.arg);
    free(wk.res);
    free(wk.iw);
    free(wk.w);
    return 0;
}
