/*
 * fuzz_args.c: libFuzzer target for the flag parser of `drumca run`
 * (cli_parse_run_args). The input is split at NUL bytes into argv.
 * Invariant: any argument list ends in "go on" or an exit code with one
 * error line, never a crash, a leak or undefined behaviour.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../src/cli/cli.h"
#include "drumca/config.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* run_args.c reports through cli_error (cli_util.c in the program). */
void cli_error(const char *fmt, ...) { (void)fmt; }

enum { MAX_ARGS = 64 };

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  /* --config would read whatever path the fuzzer names (/dev/stdin would
   * block); the INI reader has its own target. */
  if (size > 4096)
    return 0;
  for (size_t i = 0; i + 6 <= size; i++)
    if (memcmp(data + i, "config", 6) == 0)
      return 0;
  char *buf = malloc(size + 1);
  if (buf == NULL)
    return 0;
  memcpy(buf, data, size);
  buf[size] = '\0';
  char *argv[MAX_ARGS + 1];
  int argc = 0;
  argv[argc++] = (char *)"run";
  for (size_t i = 0; i <= size && argc < MAX_ARGS;) {
    argv[argc++] = buf + i;
    i += strlen(buf + i) + 1;
  }
  argv[argc] = NULL;
  drumca_config cfg;
  drumca_config_init(&cfg);
  FILE *devnull = freopen("/dev/null", "w", stdout); /* --help's text */
  (void)devnull;
  (void)cli_parse_run_args(argc, argv, &cfg);
  drumca_config_free(&cfg);
  free(buf);
  return 0;
}
