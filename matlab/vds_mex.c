/*
 * Shared code of the vds MEX functions (vds_mex.h): errors, arguments, the vehicle struct
 * (written out as a vehicle file's JSON and read back by the library's reader), the state
 * struct and the optimization options.
 */
#include "vds_mex.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "vds/vehicle_file.h"

/* --- errors and arguments --------------------------------------------------------------- */

/* The function's name is not repeated in the message: Octave puts it in front of a MEX
 * function's error, MATLAB shows it as "Error using <name>". */
void vds_mex_fail(vds_status st, const char *fn, const char *fmt, ...)
{
    char msg[VDS_ERRMSG_LEN + 256], id[64];
    (void)fn;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(id, sizeof id, "vds:%s", vds_status_word(st));
    mexErrMsgIdAndTxt(id, "%s", msg);
}

static void fail_usage(const char *fn, const char *usage, const char *what)
{
    char msg[512];
    (void)fn;
    snprintf(msg, sizeof msg, "%s; usage: %s", what, usage);
    mexErrMsgIdAndTxt("vds:usage", "%s", msg);
}

void vds_mex_nargs(const char *fn, const char *usage, int nrhs, int lo, int hi, int nlhs,
                   int lhs_hi)
{
    if (nrhs < lo || nrhs > hi)
        fail_usage(fn, usage, nrhs < lo ? "not enough arguments" : "too many arguments");
    if (nlhs > lhs_hi)
        fail_usage(fn, usage, "too many outputs");
}

char *vds_mex_string(const char *fn, const char *what, const mxArray *a)
{
    if (!a || !mxIsChar(a) || mxGetM(a) > 1)
        vds_mex_fail(VDS_ERR_INVALID, fn, "%s must be a character row vector", what);
    char *s = mxArrayToString(a);
    if (!s)
        vds_mex_fail(VDS_ERR_NOMEM, fn, "%s: out of memory", what);
    return s;
}

static int is_real_double(const mxArray *a)
{
    return a && mxIsDouble(a) && !mxIsComplex(a) && !mxIsSparse(a);
}

double vds_mex_scalar(const char *fn, const char *what, const mxArray *a)
{
    if (!is_real_double(a) || mxGetNumberOfElements(a) != 1)
        vds_mex_fail(VDS_ERR_INVALID, fn, "%s must be a real double scalar", what);
    return mxGetPr(a)[0];
}

void vds_mex_vector(const char *fn, const char *what, const mxArray *a, size_t n, int scalar_ok,
                    double *out)
{
    const size_t m = is_real_double(a) ? mxGetNumberOfElements(a) : 0;
    if (!is_real_double(a) || !(m == n || (scalar_ok && m == 1)))
        vds_mex_fail(VDS_ERR_INVALID, fn, "%s must be a real double vector of %zu values (one per "
                     "driven wheel)%s; it has %zu", what, n, scalar_ok ? " or a scalar" : "", m);
    const double *x = mxGetPr(a);
    for (size_t i = 0; i < n; ++i)
        out[i] = x[m == 1 ? 0 : i];
}

int vds_mex_flag(const char *fn, const char *what, const mxArray *a)
{
    if (a && mxIsLogical(a) && mxGetNumberOfElements(a) == 1)
        return mxIsLogicalScalarTrue(a) ? 1 : 0;
    const double x = vds_mex_scalar(fn, what, a);
    if (x != 0.0 && x != 1.0)
        vds_mex_fail(VDS_ERR_INVALID, fn, "%s must be true or false (1 or 0), not %.10g", what, x);
    return x == 1.0;
}

void vds_mex_known_fields(const char *fn, const char *what, const mxArray *s,
                          const char *const *allowed)
{
    const int nf = mxGetNumberOfFields(s);
    for (int f = 0; f < nf; ++f) {
        const char *name = mxGetFieldNameByNumber(s, f);
        int known = 0;
        for (const char *const *a = allowed; *a && !known; ++a)
            known = strcmp(name, *a) == 0;
        if (!known) {
            char list[512] = "";
            for (const char *const *a = allowed; *a; ++a) {
                strncat(list, *a, sizeof list - strlen(list) - 1);
                if (a[1])
                    strncat(list, ", ", sizeof list - strlen(list) - 1);
            }
            vds_mex_fail(VDS_ERR_CONFIG, fn, "%s: field '%.40s' is unknown; allowed: %s", what,
                         name, list);
        }
    }
}

static const mxArray *field(const mxArray *s, const char *name)
{
    return mxGetField(s, 0, name);
}

/* --- the vehicle struct -------------------------------------------------------------------- */

static const char *const vehicle_fields[] = {
    "name",   "n_wheels",  "mass_kg",  "g_m_s2", "u_fd",     "omega0_rad_s",    "V_a_star_m_s",
    "speed_from_V_a_star", "F_sum_N", "wheel_names", "axle", "side", "r0_m",      "K_x_N",
    "mu_px",  "R_z_N",     "k",        "T_max_N_m", "omega_max_rad_s", "P_max_W", NULL};

/* A bounded text buffer for the vehicle's JSON. */
typedef struct {
    char *buf;
    size_t len, cap;
} json_out;

static void put(json_out *o, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int k = vsnprintf(o->buf + o->len, o->cap - o->len, fmt, ap);
    va_end(ap);
    if (k < 0 || (size_t)k >= o->cap - o->len)
        vds_mex_fail(VDS_ERR_INPUT, "vds", "the vehicle struct does not fit in %zu bytes", o->cap);
    o->len += (size_t)k;
}

/* A finite number for the JSON, "%.17g" (exact for a double). */
static void put_number(json_out *o, const char *fn, const char *what, double x)
{
    if (!isfinite(x))
        vds_mex_fail(VDS_ERR_INPUT, fn, "vehicle struct: %s is %.10g; allowed: a finite number",
                     what, x);
    put(o, "%.17g", x);
}

/* A text for the JSON: printable ASCII without quotes or backslashes (the reader's character
 * sets are narrower still and it checks them). */
static void put_text(json_out *o, const char *fn, const char *what, const char *s)
{
    for (const char *c = s; *c; ++c)
        if (*c < 0x20 || *c > 0x7e || *c == '"' || *c == '\\')
            vds_mex_fail(VDS_ERR_INPUT, fn, "vehicle struct: %s has a character outside "
                         "[A-Za-z0-9 _.,()+-] (docs/vehicle-file.md)", what);
    put(o, "\"%s\"", s);
}

static const mxArray *need(const char *fn, const mxArray *s, const char *name)
{
    const mxArray *f = field(s, name);
    if (!f)
        vds_mex_fail(VDS_ERR_INPUT, fn, "vehicle struct: field '%s' is missing", name);
    return f;
}

static void texts(const char *fn, const mxArray *s, const char *name, size_t n, char **out)
{
    const mxArray *c = need(fn, s, name);
    if (!mxIsCell(c) || mxGetNumberOfElements(c) != n)
        vds_mex_fail(VDS_ERR_INPUT, fn, "vehicle struct: field '%s' must be a cell array of %zu "
                     "texts (one per wheel)", name, n);
    for (size_t i = 0; i < n; ++i)
        out[i] = vds_mex_string(fn, name, mxGetCell(c, (mwIndex)i));
}

static void put_wheel(json_out *o, const char *fn, const mxArray *s, size_t i, char **names,
                      char **sides)
{
    static const char *const law_keys[] = {"R_z_N", "r0_m", "K_x_N", "mu_px", "k"};
    static const char *const motor_keys[] = {"T_max_N_m", "omega_max_rad_s", "P_max_W"};
    const size_t n = mxGetNumberOfElements(field(s, "r0_m"));
    char what[64];
    double v[VDS_MAX_WHEELS];
    put(o, "%s{\"name\":", i ? "," : "");
    put_text(o, fn, "wheel_names", names[i]);
    vds_mex_vector(fn, "vehicle struct: axle", need(fn, s, "axle"), n, 0, v);
    put(o, ",\"axle\":");
    put_number(o, fn, "axle", v[i]);
    put(o, ",\"side\":");
    put_text(o, fn, "side", sides[i]);
    for (int k = 0; k < 5; ++k) {
        snprintf(what, sizeof what, "%s(%zu)", law_keys[k], i + 1);
        vds_mex_vector(fn, law_keys[k], need(fn, s, law_keys[k]), n, 0, v);
        put(o, ",\"%s\":", law_keys[k]);
        put_number(o, fn, what, v[i]);
    }
    int any = 0;
    for (int k = 0; k < 3; ++k) {
        const mxArray *f = field(s, motor_keys[k]);
        if (!f)
            continue;
        vds_mex_vector(fn, motor_keys[k], f, n, 1, v);
        if (isinf(v[i]) && v[i] > 0) /* Inf: no limit */
            continue;
        snprintf(what, sizeof what, "%s(%zu)", motor_keys[k], i + 1);
        put(o, "%s\"%s\":", any++ ? "," : ",\"motor\":{", motor_keys[k]);
        put_number(o, fn, what, v[i]);
    }
    put(o, "%s}", any ? "}" : "");
}

/* The vehicle struct as a vehicle file (JSON). */
static void struct_json(const char *fn, const mxArray *s, json_out *o)
{
    vds_mex_known_fields(fn, "vehicle struct", s, vehicle_fields);
    const mxArray *r0 = need(fn, s, "r0_m");
    const size_t n = is_real_double(r0) ? mxGetNumberOfElements(r0) : 0;
    if (n < 2 || n > VDS_MAX_WHEELS)
        vds_mex_fail(VDS_ERR_INPUT, fn, "vehicle struct: r0_m must be a real vector of 2 to %d "
                     "values (one per driven wheel); it has %zu", VDS_MAX_WHEELS, n);
    char *names[VDS_MAX_WHEELS], *sides[VDS_MAX_WHEELS];
    texts(fn, s, "wheel_names", n, names);
    texts(fn, s, "side", n, sides);
    put(o, "{\"name\":");
    put_text(o, fn, "name", field(s, "name") ? vds_mex_string(fn, "name", field(s, "name"))
                                              : "unnamed");
    static const char *const top[] = {"mass_kg", "g_m_s2", "u_fd"};
    for (int k = 0; k < 3; ++k) {
        put(o, ",\"%s\":", top[k]);
        put_number(o, fn, top[k], vds_mex_scalar(fn, top[k], need(fn, s, top[k])));
    }
    const int by_V = vds_mex_flag(fn, "speed_from_V_a_star", need(fn, s, "speed_from_V_a_star"));
    const char *speed = by_V ? "V_a_star_m_s" : "omega0_rad_s";
    put(o, ",\"%s\":", by_V ? "V_a_star_m_s" : "omega_0_rad_s");
    put_number(o, fn, speed, vds_mex_scalar(fn, speed, need(fn, s, speed)));
    put(o, ",\"resistance\":{\"F_sum_N\":");
    put_number(o, fn, "F_sum_N", vds_mex_scalar(fn, "F_sum_N", need(fn, s, "F_sum_N")));
    put(o, "},\"wheels\":[");
    for (size_t i = 0; i < n; ++i)
        put_wheel(o, fn, s, i, names, sides);
    put(o, "]}");
}

void vds_mex_vehicle_arg(const char *fn, const mxArray *a, vds_vehicle_spec *spec)
{
    if (a && mxIsChar(a)) {
        const char *name = vds_mex_string(fn, "vehicle", a);
        if (vds_vehicle_preset(name, spec) != VDS_OK)
            vds_mex_fail(VDS_ERR_UNKNOWN_NAME, fn, "unknown vehicle preset '%.80s'; allowed: %s",
                         name, vds_vehicle_preset_names());
        return;
    }
    if (!a || !mxIsStruct(a) || mxGetNumberOfElements(a) != 1)
        vds_mex_fail(VDS_ERR_INVALID, fn, "vehicle must be a preset name or a 1x1 vehicle "
                     "struct (vds_vehicle_mex, vds_preset, vds_load_vehicle)");
    json_out o = {mxMalloc(1 << 16), 0, 1 << 16};
    struct_json(fn, a, &o);
    char err[VDS_ERRMSG_LEN] = "";
    const vds_status st = vds_vehicle_parse_buffer(o.buf, o.len, "vehicle struct", spec, err);
    mxFree(o.buf);
    if (st != VDS_OK) /* the reader counts wheels from 0, as in a file */
        vds_mex_fail(st, fn, "%s%s", err[0] ? err : vds_status_message(st),
                     strstr(err, "wheels[") ? " (wheels[i] is element i+1 of the struct's "
                                              "per-wheel rows)" : "");
}

mxArray *vds_mex_row(const double *x, size_t n)
{
    mxArray *a = mxCreateDoubleMatrix(1, (mwSize)n, mxREAL);
    double *p = mxGetPr(a);
    for (size_t i = 0; i < n; ++i)
        p[i] = x[i];
    return a;
}

static mxArray *cell_row(const char *const *texts_, size_t n)
{
    mxArray *c = mxCreateCellMatrix(1, (mwSize)n);
    for (size_t i = 0; i < n; ++i)
        mxSetCell(c, (mwIndex)i, mxCreateString(texts_[i]));
    return c;
}

mxArray *vds_mex_vehicle_struct(const vds_vehicle_spec *spec)
{
    const size_t n = spec->model.n;
    mxArray *s = mxCreateStructMatrix(1, 1, 0, NULL);
    for (const char *const *f = vehicle_fields; *f; ++f)
        mxAddField(s, *f);
    const char *names[VDS_MAX_WHEELS], *sides[VDS_MAX_WHEELS];
    double axle[VDS_MAX_WHEELS], q[8][VDS_MAX_WHEELS];
    for (size_t i = 0; i < n; ++i) {
        const vds_wheel *w = &spec->model.wheel[i];
        const vds_wheel_info *in = &spec->info[i];
        names[i] = in->name;
        sides[i] = vds_side_name(in->side);
        axle[i] = in->axle;
        const double v[8] = {w->r0_m, w->K_x_N, w->traction.mu_px, w->traction.R_z_N,
                             w->traction.k, in->T_max_N_m, in->omega_max_rad_s, in->P_max_W};
        for (int k = 0; k < 8; ++k)
            q[k][i] = v[k];
    }
    mxSetField(s, 0, "name", mxCreateString(spec->name));
    mxSetField(s, 0, "n_wheels", mxCreateDoubleScalar((double)n));
    mxSetField(s, 0, "mass_kg", mxCreateDoubleScalar(spec->mass_kg));
    mxSetField(s, 0, "g_m_s2", mxCreateDoubleScalar(spec->g_m_s2));
    mxSetField(s, 0, "u_fd", mxCreateDoubleScalar(spec->model.u_fd));
    mxSetField(s, 0, "omega0_rad_s", mxCreateDoubleScalar(spec->model.omega0_rad_s));
    mxSetField(s, 0, "V_a_star_m_s", mxCreateDoubleScalar(spec->V_a_star_m_s));
    mxSetField(s, 0, "speed_from_V_a_star", mxCreateLogicalScalar(spec->speed_from_V_a_star != 0));
    mxSetField(s, 0, "F_sum_N", mxCreateDoubleScalar(spec->model.F_sum_N));
    mxSetField(s, 0, "wheel_names", cell_row(names, n));
    mxSetField(s, 0, "axle", vds_mex_row(axle, n));
    mxSetField(s, 0, "side", cell_row(sides, n));
    static const char *const keys[8] = {"r0_m",      "K_x_N",           "mu_px",  "R_z_N",
                                        "k",         "T_max_N_m",       "omega_max_rad_s",
                                        "P_max_W"};
    for (int k = 0; k < 8; ++k)
        mxSetField(s, 0, keys[k], vds_mex_row(q[k], n));
    return s;
}

/* --- the state struct ----------------------------------------------------------------------- */

mxArray *vds_mex_state_struct(const vds_state *st, int full)
{
    static const char *const base[] = {"status", "n_wheels", "r_a0_m", "r_a0_star_m", "V_a_m_s",
                                       "V_a_star_m_s", "u", "m_H", "omega_rad_s", "V_t_m_s"};
    static const char *const more[] = {"s_da", "V_x_m_s", "eta_vmp", "eta_vmp_eq30", "s_dv",
                                       "residual_N", "s", "F_x_N", "torque_N_m", "power_W"};
    const size_t n = st->n;
    mxArray *s = mxCreateStructMatrix(1, 1, 0, NULL);
    for (int k = 0; k < 10; ++k)
        mxAddField(s, base[k]);
    for (int k = 0; full && k < 10; ++k)
        mxAddField(s, more[k]);
    mxSetField(s, 0, "status", mxCreateString(vds_status_word(st->status)));
    mxSetField(s, 0, "n_wheels", mxCreateDoubleScalar((double)n));
    mxSetField(s, 0, "r_a0_m", mxCreateDoubleScalar(st->r_a0_m));
    mxSetField(s, 0, "r_a0_star_m", mxCreateDoubleScalar(st->r_a0_star_m));
    mxSetField(s, 0, "V_a_m_s", mxCreateDoubleScalar(st->V_a_m_s));
    mxSetField(s, 0, "V_a_star_m_s", mxCreateDoubleScalar(st->V_a_star_m_s));
    mxSetField(s, 0, "u", vds_mex_row(st->u, n));
    mxSetField(s, 0, "m_H", vds_mex_row(st->m_H, n));
    mxSetField(s, 0, "omega_rad_s", vds_mex_row(st->omega_rad_s, n));
    mxSetField(s, 0, "V_t_m_s", vds_mex_row(st->V_t_m_s, n));
    if (!full)
        return s;
    mxSetField(s, 0, "s_da", mxCreateDoubleScalar(st->s_da));
    mxSetField(s, 0, "V_x_m_s", mxCreateDoubleScalar(st->V_x_m_s));
    mxSetField(s, 0, "eta_vmp", mxCreateDoubleScalar(st->eta_vmp));
    mxSetField(s, 0, "eta_vmp_eq30", mxCreateDoubleScalar(st->eta_vmp_eq30));
    mxSetField(s, 0, "s_dv", mxCreateDoubleScalar(st->s_dv));
    mxSetField(s, 0, "residual_N", mxCreateDoubleScalar(st->residual_N));
    mxSetField(s, 0, "s", vds_mex_row(st->s, n));
    mxSetField(s, 0, "F_x_N", vds_mex_row(st->F_x_N, n));
    mxSetField(s, 0, "torque_N_m", vds_mex_row(st->torque_N_m, n));
    mxSetField(s, 0, "power_W", vds_mex_row(st->power_W, n));
    return s;
}

/* --- optimization options ------------------------------------------------------------------ */

static const char *const option_fields[] = {"norm", "target", "u_min", "u_max", "no_skid", NULL};

static void range(const char *fn, const char *what, double x, double lo, double hi)
{
    if (!(isfinite(x) && x >= lo && x <= hi))
        vds_mex_fail(VDS_ERR_CONFIG, fn, "options.%s: value %.10g is out of range; allowed: "
                     "%.10g <= value <= %.10g", what, x, lo, hi);
}

static void bounds(const char *fn, const mxArray *opts, size_t n, vds_opt_problem *p)
{
    static const char *const names[2] = {"u_min", "u_max"};
    for (int b = 0; b < 2; ++b) {
        const mxArray *f = opts ? field(opts, names[b]) : NULL;
        if (!f || mxIsEmpty(f))
            continue;
        double *dst = b == 0 ? p->u_min : p->u_max;
        vds_mex_vector(fn, names[b], f, n, 1, dst);
        for (size_t i = 0; i < n; ++i)
            range(fn, names[b], dst[i], b == 0 ? 0.0 : 1e-6, 1e6);
    }
    for (size_t i = 0; i < n; ++i)
        if (!(p->u_max[i] > p->u_min[i]))
            vds_mex_fail(VDS_ERR_CONFIG, fn, "options.u_max(%zu) = %.10g must be above "
                         "options.u_min(%zu) = %.10g", i + 1, p->u_max[i], i + 1, p->u_min[i]);
}

void vds_mex_problem(const char *fn, const vds_vehicle_spec *spec, const mxArray *opts,
                     const char *default_norm, int per_step_power, vds_opt_problem *p)
{
    if (opts && mxIsEmpty(opts))
        opts = NULL;
    if (opts && (!mxIsStruct(opts) || mxGetNumberOfElements(opts) != 1))
        vds_mex_fail(VDS_ERR_CONFIG, fn, "options must be a 1x1 struct with the fields norm, "
                     "target, u_min, u_max, no_skid");
    if (opts)
        vds_mex_known_fields(fn, "options", opts, option_fields);
    const mxArray *nf = opts ? field(opts, "norm") : NULL;
    const char *name = nf ? vds_mex_string(fn, "options.norm", nf) : default_norm;
    vds_normalization norm;
    if (vds_normalization_parse(name, &norm) != 0)
        vds_mex_fail(VDS_ERR_UNKNOWN_NAME, fn, "options.norm: unknown normalization '%.60s'; "
                     "allowed: ratio-sum, mean-speed, power, none", name);
    vds_opt_problem_for_vehicle(spec, norm, p);
    const mxArray *ns = opts ? field(opts, "no_skid") : NULL;
    p->no_skid = ns ? vds_mex_flag(fn, "options.no_skid", ns) : 1;
    if (!p->no_skid && spec->model.n > 8)
        vds_mex_fail(VDS_ERR_CONFIG, fn, "options.no_skid = false supports at most 8 wheels (the "
                     "vehicle has %zu)", spec->model.n);
    bounds(fn, opts, spec->model.n, p);
    const mxArray *tf = opts ? field(opts, "target") : NULL;
    if (tf && !mxIsEmpty(tf)) {
        const double t = vds_mex_scalar(fn, "options.target", tf);
        if (norm == VDS_NORM_NONE)
            vds_mex_fail(VDS_ERR_CONFIG, fn, "options.target has no meaning with norm 'none'; "
                         "allowed with ratio-sum, mean-speed, power");
        range(fn, "target", t, 1e-6, 1e12);
        if (norm == VDS_NORM_RATIO_SUM)
            p->ratio_sum = t;
        else if (norm == VDS_NORM_MEAN_SPEED)
            p->inv_ratio_sum = t;
        else
            p->power_W = t;
    } else if (norm == VDS_NORM_POWER && per_step_power) {
        p->power_W = 0.0; /* a budget per step: the input's power_W, else the open differentials' */
    }
}

/* --- the controller state -------------------------------------------------------------------- */

static const char state_magic[8] = {'V', 'D', 'S', 'C', 'T', 'L', '0', '1'};
enum { STATE_HEADER = 24 }; /* magic, uint64 size, uint64 checksum */

static uint64_t fnv1a(const unsigned char *p, size_t n)
{
    uint64_t h = 14695981039346656037ULL;
    for (size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 1099511628211ULL;
    }
    return h;
}

mxArray *vds_mex_controller_pack(const vds_controller *c)
{
    const uint64_t size = sizeof *c, check = fnv1a((const unsigned char *)c, sizeof *c);
    mxArray *a = mxCreateNumericMatrix((mwSize)(STATE_HEADER + sizeof *c), 1, mxUINT8_CLASS, mxREAL);
    unsigned char *p = (unsigned char *)mxGetData(a);
    memcpy(p, state_magic, 8);
    memcpy(p + 8, &size, 8);
    memcpy(p + 16, &check, 8);
    memcpy(p + STATE_HEADER, c, sizeof *c);
    return a;
}

void vds_mex_controller_unpack(const char *fn, const mxArray *a, vds_controller *c)
{
    if (!a || !mxIsUint8(a) || mxIsComplex(a) ||
        mxGetNumberOfElements(a) != STATE_HEADER + sizeof *c)
        vds_mex_fail(VDS_ERR_INVALID, fn, "state must be the uint8 array that "
                     "vds_controller_init_mex or vds_controller_step_mex returned (%zu bytes)",
                     (size_t)(STATE_HEADER + sizeof *c));
    const unsigned char *p = (const unsigned char *)mxGetData(a);
    uint64_t size, check;
    memcpy(&size, p + 8, 8);
    memcpy(&check, p + 16, 8);
    if (memcmp(p, state_magic, 8) != 0 || size != sizeof *c)
        vds_mex_fail(VDS_ERR_INVALID, fn, "state is not a vds controller state of this build");
    memcpy(c, p + STATE_HEADER, sizeof *c);
    if (fnv1a((const unsigned char *)c, sizeof *c) != check)
        vds_mex_fail(VDS_ERR_INVALID, fn, "state was changed outside vds_controller_step_mex "
                     "(its checksum does not match)");
}
