/*
 * main.c: the drumca program's entry point: dispatches subcommands and
 * answers --help and --version. The helpers the subcommands share live in
 * cli_util.c, so no subcommand calls back into this file.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cli_mpi.h"
#include "drumca/version.h"
#include "io/suggest.h"
#include "parent_death.h"

/* The subcommands, in the help's order: the one list that dispatches, the
 * help's list of commands, "did you mean" and the completion scripts. */
typedef struct command {
  const char *name;
  int (*fn)(int argc, char **argv); /* NULL: answered here */
  const char *help;                 /* its lines in the help */
  bool mpi;                         /* runs its work over MPI ranks */
} command;

static const command commands[] = {
    {"run", cli_run,
     "run a simulation and write its outputs (drumca run --help)", true},
    {"resume", cli_resume,
     "continue a stopped run from its checkpoint (drumca resume --help)", true},
    {"plot", cli_plot, "draw a run's figures as PNG files (drumca plot --help)",
     false},
    {"bench", cli_bench,
     "measure the engines' speed and memory (drumca bench --help)", false},
    {"criteria", cli_criteria,
     "measure the paper's claims on a run (drumca criteria --help)", false},
    {"reproduce", cli_reproduce,
     "run the paper's scenarios and write a report\n"
     "             (drumca reproduce --help)",
     true},
    {"init", cli_init,
     "write an initial state for --init: a sinusoid, bands or a\n"
     "             core (drumca init --help)",
     false},
    {"sweep", cli_sweep,
     "run a grid of parameter sets, then a summary and a phase\n"
     "             diagram (drumca sweep --help)",
     true},
    {"completion", NULL,
     "print a bash or zsh completion script (drumca completion bash|zsh)",
     false},
    {"help", NULL, "show this help; 'drumca help CMD' that of CMD", false},
};

#define N_COMMANDS (sizeof commands / sizeof commands[0])

static void usage(FILE *out) {
  fputs(
      "usage: drumca <command> [options]\n"
      "\n"
      "drumca simulates the segregation of a binary granular mixture (smooth\n"
      "A, rough B grains) in a slowly rotating drum, with the 3-D cellular\n"
      "automaton of T. Yanagita, Phys. Rev. Lett. 82, 3488 (1999).\n"
      "\n"
      "commands:\n",
      out);
  for (size_t i = 0; i < N_COMMANDS; i++)
    fprintf(out, "  %-10s %s\n", commands[i].name, commands[i].help);
  fputs("\n"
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
  const command *c = NULL;
  for (size_t i = 0; i < N_COMMANDS && c == NULL; i++)
    if (strcmp(cmd, commands[i].name) == 0)
      c = &commands[i];
  if (drumca_world_size() > 1 && (c == NULL || !c->mpi)) {
    if (drumca_world_rank() == 0)
      cli_error("'%s' runs in one process; under mpirun only run, resume, "
                "sweep and reproduce use the ranks",
                cmd);
    return CLI_EXIT_USAGE;
  }
  if (c != NULL && c->fn != NULL)
    return c->fn(argc - 1, argv + 1);
  /* The completion scripts offer this table's commands. */
  if (strcmp(cmd, "completion") == 0) {
    const char *names[N_COMMANDS], *helps[N_COMMANDS];
    for (size_t i = 0; i < N_COMMANDS; i++) {
      names[i] = commands[i].name;
      helps[i] = commands[i].help;
    }
    return cli_completion(argc - 1, argv + 1, names, helps, N_COMMANDS);
  }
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
  if (cmd[0] == '-') {
    cli_error("unknown option '%s' (try 'drumca --help')", cmd);
    return CLI_EXIT_USAGE;
  }
  const char *names[N_COMMANDS + 1];
  for (size_t i = 0; i < N_COMMANDS; i++)
    names[i] = commands[i].name;
  names[N_COMMANDS] = "version";
  const char *near = drumca_suggest(cmd, names, N_COMMANDS + 1);
  if (near != NULL)
    cli_error("unknown command '%s' (did you mean '%s'?)", cmd, near);
  else
    cli_error("unknown command '%s' (try 'drumca --help')", cmd);
  return CLI_EXIT_USAGE;
}
