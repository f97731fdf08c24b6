/* Small helpers of the time-domain vehicle (drive_impl.h). */
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "drive_impl.h"

long drive_period_steps(double period_s, double dt_s)
{
    const double x = period_s / dt_s; /* the rule of docs/dynamics.md, "Rates" */
    if (!(x >= 1.0))
        return 1;
    return x > 1e12 ? 1000000000000L : lround(x);
}

double drive_pi_update(drive_pi *pi, double ff, double e, double dt_s)
{
    const double u = ff + pi->kp * e + pi->integral;
    /* integrate only while the output is inside its limits or the error drives it back */
    if ((u < pi->hi || e < 0.0) && (u > pi->lo || e > 0.0))
        pi->integral += pi->ki * e * dt_s;
    pi->integral = fmax(pi->lo - ff, fmin(pi->hi - ff, pi->integral));
    const double v = ff + pi->kp * e + pi->integral;
    return fmax(pi->lo, fmin(pi->hi, v));
}

void drive_vds_fallback(const vds_vehicle *nominal, double omega0_rad_s,
                        vds_controller_output *out)
{
    for (size_t i = 0; i < nominal->n; ++i) {
        out->u[i] = nominal->u_fd;
        out->omega_rad_s[i] = omega0_rad_s / nominal->u_fd; /* Eq. (23) at u_i = u_fd */
    }
}

size_t drive_extras_put(const drive_named_value *x, size_t n, vds_drive_extra *out, size_t cap)
{
    size_t k = 0;
    for (; k < n && k < cap; ++k) {
        snprintf(out[k].name, sizeof out[k].name, "%s", x[k].name);
        out[k].value = x[k].value;
    }
    return k;
}

int drive_delay_init(drive_delay *d, size_t len, double initial)
{
    d->len = len < 1 ? 1 : len;
    d->pos = 0;
    d->buf = malloc(d->len * sizeof(double));
    if (!d->buf)
        return -1;
    for (size_t k = 0; k < d->len; ++k)
        d->buf[k] = initial;
    return 0;
}

double drive_delay_put(drive_delay *d, double x)
{
    const double old = d->buf[d->pos];
    d->buf[d->pos] = x;
    d->pos = (d->pos + 1) % d->len;
    return old;
}

void drive_delay_free(drive_delay *d)
{
    free(d->buf);
    d->buf = NULL;
}

unsigned long drive_rng_seed(unsigned long seed, unsigned long stream)
{
    uint64_t x = (uint64_t)seed * 0x100000001B3ULL ^ (uint64_t)stream;
    x += 0x9E3779B97F4A7C15ULL;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
    x ^= x >> 31;
    return (unsigned long)(x >> 32);
}
