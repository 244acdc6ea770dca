/*
 * main.c: the drumca program's entry point: dispatches subcommands and
 * answers --help and --version; and the helpers every subcommand shares
 * (one-line errors, making output directories).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "cli_mpi.h"
#include "drumca/status.h"
#include "drumca/version.h"
#include "parent_death.h"

/* Under MPI every rank reaches the same errors; rank 0 speaks for all. The
 * line goes through the library's drumca_escape, as every library message
 * does, so an argument or file quoted in it prints as text. */
void cli_error(const char *fmt, ...) {
  if (cli_mpi_rank() != 0)
    return;
  char raw[2048], line[2048];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(raw, sizeof raw, fmt, ap);
  va_end(ap);
  fprintf(stderr, "drumca: error: %s\n", drumca_escape(line, sizeof line, raw));
}

int cli_make_dirs(const char *path) {
  char buf[4096];
  if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf) {
    errno = ENAMETOOLONG;
    return -1;
  }
  for (char *p = buf + 1; *p; p++) {
    if (*p != '/')
      continue;
    *p = '\0';
    if (mkdir(buf, 0777) != 0 && errno != EEXIST)
      return -1;
    *p = '/';
  }
  if (mkdir(buf, 0777) != 0 && errno != EEXIST)
    return -1;
  struct stat st;
  if (stat(buf, &st) != 0)
    return -1;
  if (!S_ISDIR(st.st_mode)) {
    errno = ENOTDIR;
    return -1;
  }
  return 0;
}

bool cli_once(cli_seen *seen, const char *flag) {
  for (int i = 0; i < seen->n; i++)
    if (strcmp(seen->flags[i], flag) == 0) {
      cli_error("%s is given twice; give each option once", flag);
      return false;
    }
  if (seen->n < (int)(sizeof seen->flags / sizeof seen->flags[0]))
    seen->flags[seen->n++] = flag;
  return true;
}

static void usage(FILE *out) {
  fputs("usage: drumca <command> [options]\n"
        "\n"
        "drumca simulates the segregation of a binary granular mixture (smooth\n"
        "A, rough B grains) in a slowly rotating drum, with the 3-D cellular\n"
        "automaton of T. Yanagita, Phys. Rev. Lett. 82, 3488 (1999).\n"
        "\n"
        "commands:\n"
        "  run        run a simulation and write its outputs (drumca run --help)\n"
        "  resume     continue a stopped run from its checkpoint (drumca resume --help)\n"
        "  plot       draw a run's figures as PNG files (drumca plot --help)\n"
        "  bench      measure the engines' speed and memory (drumca bench --help)\n"
        "  criteria   measure the paper's claims on a run (drumca criteria --help)\n"
        "  reproduce  run the paper's scenarios and write a report\n"
        "             (drumca reproduce --help)\n"
        "  sweep      run a grid of parameter sets, then a summary and a phase\n"
        "             diagram (drumca sweep --help)\n"
        "  help       show this help\n"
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
  if (cli_mpi_size() > 1 && strcmp(cmd, "run") != 0 &&
      strcmp(cmd, "resume") != 0 && strcmp(cmd, "sweep") != 0) {
    if (cli_mpi_rank() == 0)
      cli_error("'%s' runs in one process; under mpirun only run, resume and "
                "sweep use the ranks",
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
