/*
 * run_args.c: the flags of `drumca run`: --help, --config FILE, and every
 * setting of config.h as --name value or --name=value.
 *
 * Invariant: parsing touches no file but the --config file it reads, so it
 * can be called (and fuzzed) without running anything; a flag overrides the
 * config file, whatever their order; every mistake ends in one "drumca:
 * error:" line and CLI_EXIT_USAGE.
 */
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "drumca/config.h"

/* ------------------------------------------------------------ arguments -- */

void cli_run_usage(FILE *out) {
  fputs("usage: drumca run [--config FILE] [options]\n"
        "\n"
        "Runs the automaton from a homogeneous mixture and writes run.json,\n"
        "timeseries.csv, rho_y.npy, profile_h.csv and snapshots into --out.\n"
        "Every option can also be a 'name = value' line of the --config file;\n"
        "a flag overrides the file. With no options: a short demonstration\n"
        "with the paper's parameters.\n"
        "\n"
        "options:\n"
        "  --config FILE        read settings from an INI file\n",
        out);
  const drumca_setting_info *s;
  for (size_t i = 0; (s = drumca_config_setting(i)) != NULL; i++) {
    char left[64];
    snprintf(left, sizeof left, "--%s%s%s", s->name, s->arg ? " " : "",
             s->arg ? s->arg : "");
    fprintf(out, "  %-20s %s\n", left, s->help);
  }
  fputs("  --help               show this help\n"
        "\n"
        "With --checkpoint-every N the whole state is saved every N steps (and\n"
        "at the end) in OUT/checkpoint.bin, the one before kept as\n"
        "OUT/checkpoint.prev.bin; SIGINT, SIGTERM or SIGUSR1 ends the current\n"
        "step, writes a checkpoint and stops (a second one stops at once);\n"
        "'drumca resume OUT' continues, giving the bytes of an uninterrupted\n"
        "run.\n"
        "\n"
        "Under mpirun (an MPI build) the ranks share the --sectors K slabs\n"
        "(K >= ranks) and give the bytes of the one-process run with the same\n"
        "K; stop such a run with SIGUSR1 to mpirun (docs/mpi.md).\n"
        "\n"
        "exit codes: 0 done, 1 I/O or memory failure, 2 bad usage or input,\n"
        "3 the rotation overflowed nz (raise --nz or lower --fill),\n"
        "4 stopped by a signal with a checkpoint written (resume it),\n"
        "128+N killed by a second signal N before the checkpoint\n",
        out);
}

/* Splits "--name=value" or "--name value"; returns the index of the next
 * argument, or -1 after printing an error. */
int cli_next_flag(int argc, char **argv, int i, char *name, size_t size,
                     const char **value) {
  const char *arg = argv[i];
  if (strncmp(arg, "--", 2) != 0 || arg[2] == '\0') {
    cli_error("unexpected argument '%s' (options start with --; see "
              "'drumca run --help')",
              arg);
    return -1;
  }
  const char *eq = strchr(arg + 2, '=');
  const size_t len = eq ? (size_t)(eq - (arg + 2)) : strlen(arg + 2);
  if (len >= size) {
    cli_error("unknown option '%.40s...'", arg);
    return -1;
  }
  memcpy(name, arg + 2, len);
  name[len] = '\0';
  if (eq != NULL) {
    *value = eq + 1;
    return i + 1;
  }
  if (drumca_config_is_switch(name)) {
    *value = "on";
    return i + 1;
  }
  if (strcmp(name, "help") == 0) {
    *value = NULL;
    return i + 1;
  }
  if (i + 1 >= argc) {
    cli_error("option '--%s' needs a value", name);
    return -1;
  }
  *value = argv[i + 1];
  return i + 2;
}

/* Fills cfg from argv. Returns -1 to go on, or the exit code to stop with. */
int cli_parse_run_args(int argc, char **argv, struct drumca_config *cfg) {
  char name[64];
  const char *value = NULL;
  /* First pass: --help and --config, so that flags override the file. */
  for (int i = 1; i < argc;) {
    const int next = cli_next_flag(argc, argv, i, name, sizeof name, &value);
    if (next < 0)
      return CLI_EXIT_USAGE;
    if (strcmp(name, "help") == 0) {
      cli_run_usage(stdout);
      return CLI_EXIT_OK;
    }
    if (strcmp(name, "config") == 0) {
      drumca_error err;
      if (drumca_config_load_ini(cfg, value, &err) != DRUMCA_OK) {
        cli_error("%s", err.msg);
        return CLI_EXIT_USAGE;
      }
    }
    i = next;
  }
  /* Second pass: a --preset sets a whole reading, so it goes before the
   * single flags that may adjust it, wherever it stands. */
  for (int i = 1; i < argc;) {
    const int next = cli_next_flag(argc, argv, i, name, sizeof name, &value);
    if (next < 0)
      return CLI_EXIT_USAGE;
    drumca_error err;
    if (strcmp(name, "preset") == 0 &&
        drumca_config_set(cfg, name, value, &err) != DRUMCA_OK) {
      cli_error("--%s", err.msg);
      return CLI_EXIT_USAGE;
    }
    i = next;
  }
  bool h0_flag = false, fill_flag = false;
  for (int i = 1; i < argc;) {
    const int next = cli_next_flag(argc, argv, i, name, sizeof name, &value);
    if (next < 0)
      return CLI_EXIT_USAGE;
    if (strcmp(name, "config") != 0 && strcmp(name, "preset") != 0) {
      drumca_error err;
      if (drumca_config_set(cfg, name, value, &err) != DRUMCA_OK) {
        if (strncmp(err.msg, "unknown setting", 15) == 0)
          cli_error("unknown option '--%s' (see 'drumca run --help')", name);
        else
          cli_error("--%s", err.msg);
        return CLI_EXIT_USAGE;
      }
      h0_flag |= strcmp(name, "h0") == 0;
      fill_flag |= strcmp(name, "fill") == 0;
    }
    i = next;
  }
  if (h0_flag && fill_flag) {
    cli_error("give --h0 or --fill, not both");
    return CLI_EXIT_USAGE;
  }
  drumca_error err;
  if (drumca_config_validate(cfg, &err) != DRUMCA_OK) {
    cli_error("%s", err.msg);
    return CLI_EXIT_USAGE;
  }
  return -1;
}

