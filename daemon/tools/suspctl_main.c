/* SPDX-License-Identifier: MIT */
/*
 * suspctl_main.c: main() of suspctl; everything else is in suspctl.c so the tests link it.
 */
#include <stdio.h>

#include "tools/suspctl.h"

int main(int argc, char **argv)
{
	return suspctl_main(argc, argv, stdout, stderr);
}
