/*
 * waves.c: an example node plug-in (gp-nodes(7)).  It adds two node kinds
 * no definition in the node set can write:
 *
 *   (wave P)      an oscillator of period P steps, reading the time sensor:
 *                 a sine made of two parabolas, 1 a quarter period in,
 *                 -1 at three quarters (0 when |P| < 1e-6)
 *   (softsign X)  X / (1 + |X|), a squashing function into (-1, 1)
 *
 * Both use only arithmetic IEEE 754 rounds exactly (no libm sin, whose
 * last bits differ between machines), so scores are the same everywhere.
 * Build it as share/plugins/README says, and name the result in a config:
 * `plugins waves.so`.
 */
#include <math.h>
#include <stddef.h>

#include "gp/node-plugin.h"

static double wave(const double *args, const double *sensors)
{
	double period = args[0], time = sensors[0];
	if (!(fabs(period) >= 1e-6))
		return 0;
	double u = time / period;
	double x = 2 * (u - floor(u)) - 1; /* the phase, in [-1, 1) */
	return -4 * x * (1 - fabs(x));
}

static double softsign(const double *args, const double *sensors)
{
	(void)sensors;
	return args[0] / (1 + fabs(args[0]));
}

static const char *const wave_reads[] = {"time", NULL};

static const struct gp_node_kind kinds[] = {
	{"wave", 1, wave_reads, wave},
	{"softsign", 1, NULL, softsign},
};

static const struct gp_node_plugin plugin = {GP_NODE_ABI, 2, kinds};

const struct gp_node_plugin *gp_node_plugin(void)
{
	return &plugin;
}
