/*
 * cmd_plot.c: `drumca plot RUN_DIR`: the figures of a finished run as PNG
 * files (docs/figures.md), through the plot module (drumca/plot.h).
 *
 * Invariant: every user mistake (a bad flag, a missing run directory, a
 * malformed input file) ends in one "drumca: error:" line and exit code 2
 * before any figure is written; an I/O failure ends in one such line and
 * exit code 1. stdout gets one line per figure written or left out, then
 * the count.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "drumca/config.h"
#include "plot/plot.h"

enum { PLOT_PATH_LEN = 4096 };

static void plot_usage(FILE *out) {
  fputs(
      "usage: drumca plot RUN_DIR [--out DIR] [--only NAME,...] [--t1 T] "
      "[--t2 T] [--format F]\n"
      "\n"
      "Draws the figures of the run in RUN_DIR (the output directory of\n"
      "'drumca run') as PNG (or SVG, PDF) files into DIR, one line per\n"
      "file on stdout.\n"
      "A figure whose input is absent is left out with a note.\n"
      "\n"
      "options:\n"
      "  --out DIR        where to write (default RUN_DIR/figures; created)\n"
      "  --only LIST      only these figures, comma-separated: fig1_core,\n"
      "                   fig1_top, fig1_front, fig3_profile, fig4_grad,\n"
      "                   fig4_flux_a, fig4_flux_b, fig5_rho, fig5_spectrum,\n"
      "                   fig5_kstar, spacetime, bands, indices; or the "
      "groups\n"
      "                   fig1, fig4, fig5\n"
      "  --t1 T           first time of fig5_rho and fig5_spectrum: the first\n"
      "                   sample with t >= T (default 2500, else the first)\n"
      "  --t2 T           second time (default: the last sample)\n"
      "  --format F       png (default), or svg or pdf: vector figures for\n"
      "                   papers (PLplot's svgcairo and pdfcairo devices)\n"
      "  --help           show this help\n"
      "\n"
      "exit codes: 0 done, 1 I/O or memory failure, 2 bad usage or input\n",
      out);
}

typedef struct plot_args {
  const char *run_dir;
  const char *out_dir;
  const char *only;
  drumca_plot_opts opts;
} plot_args;

/* Returns -1 to go on, or the exit code to stop with. */
static int parse_args(int argc, char **argv, plot_args *a) {
  memset(a, 0, sizeof *a);
  a->opts.t1 = -1;
  a->opts.t2 = -1;
  cli_seen seen = {0};
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
      plot_usage(stdout);
      return CLI_EXIT_OK;
    }
    if (strncmp(arg, "--", 2) != 0) {
      if (a->run_dir != NULL) {
        cli_error("plot takes one RUN_DIR (got '%s' and '%s')", a->run_dir,
                  arg);
        return CLI_EXIT_USAGE;
      }
      a->run_dir = arg;
      continue;
    }
    const char *eq = strchr(arg, '=');
    char name[16];
    const size_t len = eq ? (size_t)(eq - arg - 2) : strlen(arg + 2);
    if (len >= sizeof name) {
      cli_error("unknown option '%.40s' (see 'drumca plot --help')", arg);
      return CLI_EXIT_USAGE;
    }
    memcpy(name, arg + 2, len);
    name[len] = '\0';
    static const char *const options[] = {"out", "only",   "t1",
                                          "t2",  "format", "help"};
    const size_t n_options = sizeof options / sizeof options[0];
    size_t k = 0;
    while (k + 1 < n_options && strcmp(name, options[k]) != 0)
      k++;
    if (k + 1 == n_options) { /* --help=... is not --help */
      cli_unknown_option("plot", arg, options, n_options);
      return CLI_EXIT_USAGE;
    }
    if (!cli_once(&seen, strcmp(name, "out") == 0      ? "--out"
                         : strcmp(name, "only") == 0   ? "--only"
                         : strcmp(name, "format") == 0 ? "--format"
                         : strcmp(name, "t1") == 0     ? "--t1"
                                                       : "--t2"))
      return CLI_EXIT_USAGE;
    const char *value = eq ? eq + 1 : NULL;
    if (value == NULL) {
      if (i + 1 >= argc) {
        cli_error("option '--%s' needs a value", name);
        return CLI_EXIT_USAGE;
      }
      value = argv[++i];
    }
    if (strcmp(name, "out") == 0) {
      if (*value == '\0') {
        cli_error("--out needs a directory");
        return CLI_EXIT_USAGE;
      }
      a->out_dir = value;
    } else if (strcmp(name, "only") == 0) {
      a->only = value;
    } else if (strcmp(name, "format") == 0) {
      static const char *const names[] = {"png", "svg", "pdf"};
      size_t f = 0;
      while (f < 3 && strcmp(value, names[f]) != 0)
        f++;
      if (f == 3) {
        cli_error("--format: '%s' is not one of: png, svg, pdf", value);
        return CLI_EXIT_USAGE;
      }
      a->opts.format = (drumca_plot_format)f;
    } else {
      const bool t1 = strcmp(name, "t1") == 0;
      long *t = t1 ? &a->opts.t1 : &a->opts.t2;
      const char *flag = t1 ? "--t1" : "--t2";
      drumca_error err;
      if (drumca_parse_integer(flag, value, 0, LONG_MAX, t, &err) !=
          DRUMCA_OK) {
        cli_error("%s (a step)", err.msg);
        return CLI_EXIT_USAGE;
      }
    }
  }
  if (a->run_dir == NULL) {
    cli_error("plot needs a RUN_DIR (see 'drumca plot --help')");
    return CLI_EXIT_USAGE;
  }
  return -1;
}

static int exit_code(drumca_status st) {
  return st == DRUMCA_EINVAL || st == DRUMCA_EFORMAT ? CLI_EXIT_USAGE
                                                     : CLI_EXIT_FAILURE;
}

typedef struct report_state {
  int written;
} report_state;

static void on_report(void *ctx, const char *path, const char *note) {
  report_state *rs = ctx;
  if (path != NULL) {
    printf("%s\n", path);
    rs->written++;
  } else {
    printf("skipped %s\n", note);
  }
  fflush(stdout);
}

int cli_plot(int argc, char **argv) {
  plot_args a;
  int code = parse_args(argc, argv, &a);
  if (code >= 0)
    return code;
  bool selected[DRUMCA_FIG_COUNT];
  drumca_error err = {{0}};
  if (a.only != NULL) {
    if (drumca_figure_select(a.only, selected, &err) != DRUMCA_OK) {
      cli_error("%s", err.msg);
      return CLI_EXIT_USAGE;
    }
  } else {
    for (int f = 0; f < DRUMCA_FIG_COUNT; f++)
      selected[f] = true;
  }

  drumca_plot_run *run = NULL;
  const drumca_status ls = drumca_plot_run_load(a.run_dir, &run, &err);
  if (ls != DRUMCA_OK) {
    cli_error("%s", err.msg);
    return exit_code(ls);
  }
  /* Check --t1 / --t2 before writing anything. */
  if (a.opts.t1 >= 0 || a.opts.t2 >= 0) {
    size_t i1, i2;
    const drumca_status st =
        drumca_plot_pick_samples(run, &a.opts, &i1, &i2, &err);
    if (st != DRUMCA_OK) {
      cli_error("%s", err.msg);
      drumca_plot_run_free(run);
      return exit_code(st);
    }
  }

  char out[PLOT_PATH_LEN];
  if (a.out_dir != NULL)
    snprintf(out, sizeof out, "%s", a.out_dir);
  else if (snprintf(out, sizeof out, "%s/figures", a.run_dir) >=
           (int)sizeof out) {
    cli_error("RUN_DIR path too long");
    drumca_plot_run_free(run);
    return CLI_EXIT_USAGE;
  }
  size_t len = strlen(out);
  while (len > 1 && out[len - 1] == '/')
    out[--len] = '\0';
  if (cli_make_dirs(out) != 0) {
    cli_error("cannot create --out '%s': %s", out, strerror(errno));
    drumca_plot_run_free(run);
    return CLI_EXIT_FAILURE;
  }

  report_state rs = {0};
  code = CLI_EXIT_OK;
  for (int f = 0; f < DRUMCA_FIG_COUNT && code == CLI_EXIT_OK; f++) {
    if (!selected[f])
      continue;
    const drumca_status st = drumca_plot_figure(run, (drumca_figure)f, out,
                                                &a.opts, on_report, &rs, &err);
    if (st != DRUMCA_OK) {
      cli_error("%s", err.msg);
      code = exit_code(st);
    }
  }
  drumca_plot_shutdown();
  drumca_plot_run_free(run);
  if (code == CLI_EXIT_OK)
    printf("drumca: %d figure%s in %s/\n", rs.written,
           rs.written == 1 ? "" : "s", out);
  return code;
}
