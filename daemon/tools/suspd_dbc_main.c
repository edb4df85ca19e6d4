/* SPDX-License-Identifier: MIT */
/*
 * suspd_dbc_main.c: main() of suspd-dbc; everything else is in dbc_tool*.c so the tests
 * link it.
 */
#include <stdio.h>

#include "tools/dbc_tool.h"

int main(int argc, char **argv)
{
	return dbc_tool_main(argc, argv, stdin, stdout, stderr);
}
