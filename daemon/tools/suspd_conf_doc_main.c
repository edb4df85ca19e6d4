/* SPDX-License-Identifier: MIT */
/*
 * suspd-conf-doc: writes the configuration's key reference from the schema tables to stdout:
 * --man the whole suspd.conf(5), --md the reference section of docs/configuration.md. A build
 * tool of the source tree (not installed); tests/unit/check_conf_doc.c keeps the committed
 * files equal to its output.
 */
#include <stdio.h>
#include <string.h>

#include "shell/conf_doc.h"

int main(int argc, char **argv)
{
	if (argc == 2 && strcmp(argv[1], "--man") == 0)
		return conf_doc_write(stdout, CONF_DOC_MAN) == 0 && fflush(stdout) == 0 ? 0 : 1;
	if (argc == 2 && strcmp(argv[1], "--md") == 0)
		return conf_doc_write(stdout, CONF_DOC_MD) == 0 && fflush(stdout) == 0 ? 0 : 1;
	fputs("usage: suspd-conf-doc --man|--md\n",
	      argc == 2 && !strcmp(argv[1], "-h") ? stdout : stderr);
	return 2;
}
