/* SPDX-License-Identifier: MIT */
/* The daemon's entry point; everything else is in suspd*.c so tests can link it. */
#include "shell/suspd.h"

int main(int argc, char **argv)
{
	return suspd_main(argc, argv);
}
