/* Regression pins: the documented course results (docs/simulation.md) for seed 1 over 1000 m,
 * per driveline and normalization, and the Monte Carlo interval of 20 runs. The values are what
 * the code printed when they were documented (17 digits); a change of the model, the optimizer,
 * the terrain's generator or the accounting fails here. Tolerance 1e-9 relative: the last digits
 * may move with the compiler's floating-point contraction, no documented digit may. */
#include "test_util.h"

#include "vds/simulate.h"
#include "vds/terrain.h"
#include "vds/vehicle.h"

static vds_vehicle_spec veh;
static vds_terrain_spec nsl;

static int setup(void **state)
{
    (void)state;
    if (vds_vehicle_preset("paper-4x4", &veh) != VDS_OK)
        return -1;
    return vds_terrain_preset("nsl", &nsl);
}

static void pin(double got, double want)
{
    assert_close(got, want, 1e-9 * fabs(want));
}

typedef struct {
    vds_normalization norm;
    double eta[4];       /* open, locked, equal slip, vds */
    double gain[3];      /* over open, over locked, over equal slip [%] */
} course_pin;

static void course_means_per_normalization(void **state)
{
    (void)state;
    static const course_pin pins[] = {
        {VDS_NORM_RATIO_SUM,
         {0.9009656154625022, 0.91615353064364136, 0.91724263093928193, 0.92597265312757526},
         {2.7780526626457469, 1.0717769626489959, 0.95176803757512918}},
        {VDS_NORM_MEAN_SPEED,
         {0.9009656154625022, 0.91615353064364136, 0.91716046137333962, 0.92320740715598171},
         {2.4717659128870917, 0.76994480470808924, 0.65931165126629221}},
        {VDS_NORM_POWER,
         {0.9009656154625022, 0.91615353064364136, 0.91715839903916441, 0.91715839903916441},
         {1.8040744622262794, 0.1069428259945937, 0.0}},
    };
    for (size_t k = 0; k < sizeof pins / sizeof pins[0]; ++k) {
        vds_sim_config c = vds_sim_config_default();
        c.norm = pins[k].norm;
        vds_sim_result r;
        assert_int_equal(vds_simulate(&veh, &nsl, &c, &r), VDS_OK);
        for (int d = 0; d < 4; ++d)
            pin(r.stats[d].eta_mean, pins[k].eta[d]);
        pin(r.over_open.gain_percent, pins[k].gain[0]);
        pin(r.over_locked.gain_percent, pins[k].gain[1]);
        /* at the open differentials' power the VDS's optimum is equal slip (docs/simulation.md) */
        assert_close(r.over_equal_slip.gain_percent, pins[k].gain[2], 1e-9);
        assert_int_equal(r.over_open.steps, 49851);
        assert_int_equal(r.over_locked.steps, 50001);
        if (pins[k].norm == VDS_NORM_POWER) /* the VDS at the locked driveline's power */
            pin(r.stats[VDS_DRIVELINE_VDS_LOCKED_POWER].eta_mean, 0.91713329111976083);
        vds_sim_result_free(&r);
    }
}

static void monte_carlo_interval(void **state)
{
    (void)state;
    vds_sim_config c = vds_sim_config_default(); /* power, seeds 1..20 */
    vds_mc_summary m;
    assert_int_equal(vds_monte_carlo(&veh, &nsl, &c, 20, 2, NULL, &m, NULL, NULL), VDS_OK);
    pin(m.gain_over_open.mean, 1.753204084166373);
    pin(m.gain_over_open.ci95_lo, 1.7199880381023089);
    pin(m.gain_over_open.ci95_hi, 1.786420130230437);
    pin(m.gain_over_locked.mean, 0.10650971139761101);
    pin(m.gain_over_locked.ci95_lo, 0.10505211224335395);
    pin(m.gain_over_locked.ci95_hi, 0.10796731055186806);
    assert_close(m.gain_over_equal_slip.mean, 0.0, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(course_means_per_normalization),
        cmocka_unit_test(monte_carlo_interval),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
