/* One-dimensional root finding as steppers (roots.h). */
#include "vds/roots.h"

#include <math.h>

vds_root_opts vds_root_opts_default(void)
{
    vds_root_opts o;
    o.tol_x_abs = 0.0;
    o.tol_x_rel = 1e-15;
    o.tol_f = 0.0;
    o.max_iter = 200;
    o.max_slow_steps = 8;
    return o;
}

void vds_root_set(vds_root *r, vds_root_method method, double a, double fa, double b, double fb,
                  const vds_root_opts *opts)
{
    r->method = method;
    r->opts = opts ? *opts : vds_root_opts_default();
    if (a > b) { /* keep a < b */
        const double t = a, ft = fa;
        a = b;
        fa = fb;
        b = t;
        fb = ft;
    }
    r->a = a;
    r->b = b;
    r->fa = fa;
    r->fb = fb;
    r->x = 0.5 * (a + b);
    r->fx = HUGE_VAL;
    r->dfx = 0.0;
    r->step = r->step_old = fabs(b - a);
    r->side = 0;
    r->fallbacks = 0;
    r->slow = 0;
    r->iter = 0;
    r->have_x = 0;
}

static double tol_x(const vds_root *r, double x)
{
    return r->opts.tol_x_abs + r->opts.tol_x_rel * fabs(x);
}

/* The safeguarded Newton step from the last point, or NAN where VDS_ROOT_NEWTON bisects. */
static double newton_step(const vds_root *r)
{
    if (!r->have_x || !(r->dfx != 0.0) || !isfinite(r->dfx))
        return NAN;
    const double xn = r->x - r->fx / r->dfx;
    /* not when the step leaves the bracket or does not halve the step before last (MONOTONE:
     * not beyond opts.max_slow_steps such steps in a row: on a concave or convex stretch they
     * still approach the root) */
    if (!(xn > r->a && xn < r->b))
        return NAN;
    if (2.0 * fabs(xn - r->x) > r->step_old &&
        (r->method != VDS_ROOT_NEWTON_MONOTONE || r->slow >= r->opts.max_slow_steps))
        return NAN;
    return xn;
}

/* The Illinois point of the bracket (regula falsi on the weighted ends), or its middle on every
 * fourth count and where the weights cannot give one. */
static double illinois_point(const vds_root *r, int count)
{
    const double mid = 0.5 * (r->a + r->b);
    if (!isfinite(r->fa) || !isfinite(r->fb) || count % 4 == 3 || r->fb == r->fa)
        return mid;
    const double xs = (r->a * r->fb - r->b * r->fa) / (r->fb - r->fa);
    return xs > r->a && xs < r->b ? xs : mid;
}

void vds_root_take(vds_root *r, double x, double f, double df)
{
    if (r->method == VDS_ROOT_NEWTON_ILLINOIS && r->have_x && !(x == newton_step(r)))
        ++r->fallbacks;
    ++r->iter;
    if (r->have_x) {
        r->step_old = r->step;
        r->step = fabs(x - r->x);
        r->slow = 2.0 * r->step > r->step_old ? r->slow + 1 : 0;
    }
    r->x = x;
    r->fx = f;
    r->dfx = df;
    r->have_x = 1;
    if (f == 0.0)
        return;
    /* the point replaces the end with a value of its sign (negative against non-negative) */
    const int neg = f < 0.0;
    if (neg == (r->fa < 0.0) && x >= r->a && x <= r->b) {
        r->a = x;
        r->fa = f;
        if (r->method != VDS_ROOT_NEWTON && r->method != VDS_ROOT_NEWTON_MONOTONE &&
            r->method != VDS_ROOT_BISECTION && r->side == -1 &&
            isfinite(r->fb))
            r->fb *= 0.5; /* the same end twice: halve the other's weight (Illinois) */
        r->side = -1;
    } else if (x >= r->a && x <= r->b) {
        r->b = x;
        r->fb = f;
        if (r->method != VDS_ROOT_NEWTON && r->method != VDS_ROOT_NEWTON_MONOTONE &&
            r->method != VDS_ROOT_BISECTION && r->side == 1 &&
            isfinite(r->fa))
            r->fa *= 0.5;
        r->side = 1;
    }
}

vds_root_outcome vds_root_test(const vds_root *r)
{
    if (!r->have_x)
        return VDS_ROOT_CONTINUE;
    if (r->fx == 0.0 || fabs(r->fx) <= r->opts.tol_f)
        return VDS_ROOT_CONVERGED;
    const double tol = tol_x(r, r->x);
    if (r->b - r->a <= tol)
        return VDS_ROOT_CONVERGED;
    const double mid = 0.5 * (r->a + r->b);
    if (!(mid > r->a && mid < r->b))
        return VDS_ROOT_CONVERGED; /* no double left between the ends: as close as it gets */
    if ((r->method == VDS_ROOT_NEWTON || r->method == VDS_ROOT_NEWTON_ILLINOIS ||
         r->method == VDS_ROOT_NEWTON_MONOTONE) &&
        r->dfx != 0.0 && isfinite(r->dfx) && fabs(r->fx / r->dfx) <= tol)
        return VDS_ROOT_CONVERGED; /* the next Newton step is below the tolerance (or one ulp) */
    if (r->iter >= r->opts.max_iter)
        return VDS_ROOT_CAP;
    return VDS_ROOT_CONTINUE;
}

double vds_root_next(const vds_root *r)
{
    const double mid = 0.5 * (r->a + r->b);
    switch (r->method) {
    case VDS_ROOT_NEWTON:
    case VDS_ROOT_NEWTON_MONOTONE: {
        const double xn = newton_step(r);
        return isnan(xn) ? mid : xn; /* bisect where the Newton step is not safe */
    }
    case VDS_ROOT_ILLINOIS: return illinois_point(r, r->iter);
    case VDS_ROOT_NEWTON_ILLINOIS: {
        const double xn = newton_step(r);
        return isnan(xn) ? illinois_point(r, r->fallbacks) : xn;
    }
    case VDS_ROOT_BISECTION: break;
    }
    return mid;
}

double vds_root_x(const vds_root *r) { return r->have_x ? r->x : 0.5 * (r->a + r->b); }
