/* SPDX-License-Identifier: MIT */
/* scooter-sim: only main(); everything else is in libsuspd_sim (sim_cli.c). */
#include "sim/sim_cli.h"

int main(int argc, char **argv)
{
	return sim_cli_main(argc, argv);
}
