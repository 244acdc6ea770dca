/*
 * main.c: the drumca program's entry point: dispatches subcommands and
 * answers --help and --version. The helpers the subcommands share live in
 * cli_util.c, so no subcommand calls back into this file.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cli_mpi.h"
#include "drumca/version.h"
#include "parent_death.h"

static void usage(FILE *out) {
  fputs(
      "usage: drumca <command> [options]\n"
      "\n"
      "drumca simulates the segregation of a binary granular mixture (smooth\n"
      "A, rough B grains) in a slowly rotating drum, with the 3-D cellular\n"
      "automaton of T. Yanagita, Phys. Rev. Lett. 82, 3488 (1999).\n"
      "\n"
      "commands:\n"
      "  run        run a simulation and write its outputs (drumca run "
      "--help)\n"
      "  resume     continue a stopped run from its checkpoint (drumca resume "
      "--help)\n"
      "  plot       draw a run's figures as PNG files (drumca plot --help)\n"
      "  bench      measure the engines' speed and memory (drumca bench "
      "--help)\n"
      "  criteria   measure the paper's claims on a run (drumca criteria "
      "--help)\n"
      "  reproduce  run the paper's scenarios and write a report\n"
      "             (drumca reproduce --help)\n"
      "  sweep      run a grid of parameter sets, then a summary and a phase\n"
      "             diagram (drumca sweep --help)\n"
      "  help       show this help; 'drumca help CMD' that of CMD\n"
      "\n"
      "options:\n"
      "  --help     show this help\n"
      "  --version  print the version\n",
      out);
}

static int dispatch(int argc, char **argv);

/* MPI spans the whole program when it runs under a launcher (cli_mpi.h).
 * The parent-death signal comes first, so that a job or rank whose sweep
 * or mpirun is killed ends rather than writing on as an orphan. */
int main(int argc, char **argv) {
  cli_parent_death_arm();
  cli_mpi_start(&argc, &argv);
  const int code = dispatch(argc, argv);
  cli_mpi_stop();
  return code;
}

static int dispatch(int argc, char **argv) {
  if (argc < 2) {
    usage(stderr);
    return CLI_EXIT_USAGE;
  }
  const char *cmd = argv[1];
  if (!cli_mpi_built() && cli_mpi_launched_size() > 1) {
    cli_error("this drumca was built without MPI, so %d copies started by "
              "mpirun would each run the whole drum; rebuild with Open MPI "
              "(scripts/deps.sh installs libopenmpi-dev) or run one process",
              cli_mpi_launched_size());
    return CLI_EXIT_USAGE;
  }
  if (drumca_world_size() > 1 && strcmp(cmd, "run") != 0 &&
      strcmp(cmd, "resume") != 0 && strcmp(cmd, "sweep") != 0 &&
      strcmp(cmd, "reproduce") != 0) {
    if (drumca_world_rank() == 0)
      cli_error("'%s' runs in one process; under mpirun only run, resume, "
                "sweep and reproduce use the ranks",
                cmd);
    return CLI_EXIT_USAGE;
  }
  if (strcmp(cmd, "run") == 0)
    return cli_run(argc - 1, argv + 1);
  if (strcmp(cmd, "resume") == 0)
    return cli_resume(argc - 1, argv + 1);
  if (strcmp(cmd, "plot") == 0)
    return cli_plot(argc - 1, argv + 1);
  if (strcmp(cmd, "bench") == 0)
    return cli_bench(argc - 1, argv + 1);
  if (strcmp(cmd, "criteria") == 0)
    return cli_criteria(argc - 1, argv + 1);
  if (strcmp(cmd, "reproduce") == 0)
    return cli_reproduce(argc - 1, argv + 1);
  if (strcmp(cmd, "sweep") == 0)
    return cli_sweep(argc - 1, argv + 1);
  /* `drumca help CMD` is `drumca CMD --help`. */
  if (strcmp(cmd, "help") == 0 && argc == 3 && strcmp(argv[2], "help") != 0) {
    char help_flag[] = "--help";
    char *help_argv[] = {argv[0], argv[2], help_flag, NULL};
    return dispatch(3, help_argv);
  }
  if (strcmp(cmd, "help") == 0 || strcmp(cmd, "--help") == 0 ||
      strcmp(cmd, "-h") == 0) {
    usage(stdout);
    return CLI_EXIT_OK;
  }
  if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "version") == 0) {
    printf("drumca %s\nmpi: %s\n", DRUMCA_VERSION,
           cli_mpi_built() ? "on" : "off");
    return CLI_EXIT_OK;
  }
  cli_error("unknown %s '%s' (try 'drumca --help')",
            cmd[0] == '-' ? "option" : "command", cmd);
  return CLI_EXIT_USAGE;
}
