/*
 * cmd_run.c: `drumca run`: settings (run_args.c), then the library's run
 * (drumca/run.h) driven by drive.c.
 *
 * Invariant: every user mistake, a lattice too large for this machine
 * included, ends in one "drumca: error:" line and exit code 2 before any
 * file is written (drumca_run_open checks everything first).
 */
#define _POSIX_C_SOURCE 200809L
#include <stdbool.h>
#include <unistd.h>

#include "cli.h"
#include "drive.h"
#include "drumca/config.h"
#include "drumca/run.h"
#include "drumca/world.h"

int cli_run(int argc, char **argv) {
  drumca_config cfg;
  drumca_config_init(&cfg);
  int code = cli_parse_run_args(argc, argv, &cfg);
  if (code >= 0) {
    drumca_config_free(&cfg);
    return code;
  }
  drumca_run *run = NULL;
  drumca_error err = {{0}};
  const drumca_status st = drumca_run_open(&cfg, &run, &err);
  const bool progress = cfg.progress == DRUMCA_PROGRESS_ON ||
                        (cfg.progress == DRUMCA_PROGRESS_AUTO && isatty(2));
  const bool quiet = cfg.quiet;
  const unsigned thermo = cfg.thermo;
  drumca_config_free(&cfg);
  if (st != DRUMCA_OK) {
    if (drumca_world_rank() == 0)
      cli_error("%s", err.msg);
    return cli_exit_code(st);
  }
  return cli_drive(run, progress, quiet, thermo);
}
