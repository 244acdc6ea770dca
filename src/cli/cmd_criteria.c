/*
 * cmd_criteria.c: `drumca criteria RUN_DIR [--json]`: every single-run
 * criterion of docs/criteria.md measured on a finished run, as a readable
 * table or as one JSON object (criteria.h does the measuring).
 *
 * Invariant: a bad flag or a directory that is not a run ends in one
 * "drumca: error:" line and exit code 2, an unreadable file in exit code 1;
 * nothing is printed on stdout unless every file was read.
 */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "drumca/config.h"
#include "analysis/criteria.h"
#include "analysis/criteria_json.h"
#include "analysis/criteria_v2.h"

static void criteria_usage(FILE *out) {
  fputs("usage: drumca criteria RUN_DIR [--json] [--t-early T] [--t-late T] "
        "[--t1 T]\n"
        "\n"
        "Measures the criteria of the paper's claims (docs/criteria.md) on\n"
        "the run in RUN_DIR and prints them, as a table or as JSON.\n"
        "\n"
        "options:\n"
        "  --json        one JSON object instead of the table (with criteria\n"
        "                version 2's single-run values, \"version2\")\n"
        "  --t-early T   C2's first time: the sample nearest T (default 1000)\n"
        "  --t-late T    C2's second time (default 10000, or the run's end)\n"
        "  --t1 T        C6's early time, and the start of its wavelength\n"
        "                fit (default 2500)\n"
        "  --help        show this help\n"
        "\n"
        "exit codes: 0 done, 1 I/O or memory failure, 2 bad usage or input\n",
        out);
}

static const char *yes(bool b) { return b ? "yes" : "no"; }

static void print_table(const char *dir, const drumca_criteria *c) {
  printf("run %s: %d x %d x %d, faa %g fab %g fbb %g, r %ld, %s, %zu samples "
         "to t = %ld\n",
         dir, c->nx, c->ny, c->nz, c->faa, c->fab, c->fbb, c->r, c->status,
         c->n_samples, c->t_end);
  printf("C1 radial    radial_index(t=%ld) = %.4f (>= %.2f)\n", c->c1_t,
         c->c1_radial_index, DRUMCA_CRIT_RADIAL_MIN);
  if (c->c1_snapshot >= 0) {
    printf("             phi(x) at t=%ld:", c->c1_snapshot);
    for (int x = 0; x < c->nx; x++)
      printf(" %.3f", c->slab_phi[x]);
    printf("\n             sandwich: middle x=%d %.3f, high %.3f, low %.3f, "
           "margin %.3f (>= %.2f): %s\n",
           c->sandwich.x_mid, c->sandwich.phi_mid, c->sandwich.phi_high,
           c->sandwich.phi_low, c->sandwich.margin, DRUMCA_CRIT_SANDWICH_MIN,
           yes(c->sandwich.holds));
    if (c->last_snapshot != c->c1_snapshot)
      printf("             sandwich at the last snapshot t=%ld: margin %.3f: "
             "%s\n",
             c->last_snapshot, c->sandwich_last.margin,
             yes(c->sandwich_last.holds));
  } else {
    printf("             no snapshot: sandwich not measured\n");
  }
  printf("             verdict: %s\n", drumca_verdict_name(c->c1));
  const drumca_banding *b[2] = {&c->early, &c->late};
  for (int i = 0; i < 2; i++)
    printf("C2 axial     t=%ld: axial_index %.4f, clean %.3f, n_bands %d; "
           "complete %s, undulations %s\n",
           b[i]->t, b[i]->axial_index, b[i]->clean_fraction, b[i]->n_bands,
           yes(b[i]->complete), yes(b[i]->undulations));
  printf("             verdict: %s\n", drumca_verdict_name(c->c2));
  printf("C3 front     front_band_fraction(t=%ld) = %.4f (x = 0), %.4f "
         "(x = nx-1)\n",
         c->last_snapshot, c->front_band_fraction, c->low_face_band_fraction);
  if (c->c4_measured)
    printf("C4 profile   steepest step at x=%.1f, bend %.3f, S-shape %s; slope "
           "centroid %+.3f cells from the middle, upper plateau wider %s; "
           "straightness %.4f\n",
           c->shape.steepest + 0.5, c->shape.bend, yes(c->shape.s_shape),
           c->shape.slope_offset, yes(c->shape.upper_wider),
           c->shape.straightness);
  else
    printf(
        "C4 profile   not measured (no profile_h.csv, or no sample in it)\n");
  if (c->c5_measured)
    printf("C5 fig4      -dh/dx high %.4f, low %.4f, asymmetry %.3f; corr_B "
           "%.3f, corr_A %.3f (%ld columns)\n"
           "             verdict: %s\n",
           c->fig4.grad_high, c->fig4.grad_low, c->fig4.asymmetry,
           c->fig4.corr_b, c->fig4.corr_a, c->fig4.n_columns,
           drumca_verdict_name(c->c5));
  else
    printf("C5 fig4      not measured (no averaged maps)\n");
  const drumca_coarsening *k = &c->coarsening;
  printf("C6 coarsen   k* t=%ld..%ld %.4f (wavelength %.1f), t=%ld..%ld %.4f "
         "(%.1f); fall %.3f\n"
         "             verdict: %s\n",
         k->t_early_lo, k->t_early_hi, k->k_early, k->wl_early, k->t_late_lo,
         k->t_late_hi, k->k_late, k->wl_late, k->fall,
         drumca_verdict_name(c->c6));
  const drumca_growth_fit *g = &c->growth;
  if (g->n > 0)
    printf("             wavelength 2 pi/<k>, t=%.0f..%.0f (%zu samples): "
           "log L = %.2f + %.3f ln t (R^2 %.4f, AIC %.1f); power L = %.3f "
           "t^%.4f (R^2 %.4f, AIC %.1f); better: %s\n",
           g->t_lo, g->t_hi, g->n, g->log_a, g->log_b, g->log_r2, g->log_aic,
           g->pow_c, g->pow_alpha, g->pow_r2, g->pow_aic, drumca_fit_better(g));
  else
    printf("             wavelength fit: not measurable (%zu samples from "
           "t1 = %ld on, fewer than %d, or no rho_y.npy)\n",
           c->growth_n, k->t1, DRUMCA_FIT_MIN_POINTS);
  printf("end          radial_index %.4f, axial_index %.4f, clean %.3f, "
         "n_bands %d\n",
         c->radial_end, c->axial_end, c->clean_end, c->n_bands_end);
}

int cli_criteria(int argc, char **argv) {
  const char *dir = NULL;
  bool json = false;
  drumca_criteria_opts opts = {-1, -1, -1};
  cli_seen seen = {0};
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      criteria_usage(stdout);
      return CLI_EXIT_OK;
    }
    if (strcmp(a, "--json") == 0) {
      if (!cli_once(&seen, "--json"))
        return CLI_EXIT_USAGE;
      json = true;
      continue;
    }
    long *target = strcmp(a, "--t-early") == 0  ? &opts.t_early
                   : strcmp(a, "--t-late") == 0 ? &opts.t_late
                   : strcmp(a, "--t1") == 0     ? &opts.t1
                                                : NULL;
    if (target != NULL) {
      if (!cli_once(&seen, a))
        return CLI_EXIT_USAGE;
      if (i + 1 >= argc) {
        cli_error("option '%s' needs a value (a step)", a);
        return CLI_EXIT_USAGE;
      }
      drumca_error err;
      if (drumca_parse_integer(a, argv[i + 1], 0, LONG_MAX, target, &err) !=
          DRUMCA_OK) {
        cli_error("%s (a step)", err.msg);
        return CLI_EXIT_USAGE;
      }
      i++;
      continue;
    }
    if (strncmp(a, "--", 2) == 0) {
      static const char *const options[] = {"json", "t-early", "t-late", "t1",
                                            "help"};
      cli_unknown_option("criteria", a, options,
                         sizeof options / sizeof options[0]);
      return CLI_EXIT_USAGE;
    }
    if (dir != NULL) {
      cli_error("criteria takes one RUN_DIR (got '%s' and '%s')", dir, a);
      return CLI_EXIT_USAGE;
    }
    dir = a;
  }
  if (dir == NULL) {
    cli_error("criteria needs a RUN_DIR (see 'drumca criteria --help')");
    return CLI_EXIT_USAGE;
  }
  drumca_criteria c;
  drumca_error err = {{0}};
  const drumca_status st = drumca_criteria_load(dir, &opts, &c, &err);
  if (st != DRUMCA_OK) {
    cli_error("%s", err.msg);
    return st == DRUMCA_EINVAL || st == DRUMCA_EFORMAT ? CLI_EXIT_USAGE
                                                       : CLI_EXIT_FAILURE;
  }
  if (json) {
    drumca_v2 v2;
    const drumca_status st2 = drumca_v2_load(dir, &v2, &err);
    if (st2 != DRUMCA_OK) {
      cli_error("%s", err.msg);
      return st2 == DRUMCA_EINVAL || st2 == DRUMCA_EFORMAT ? CLI_EXIT_USAGE
                                                           : CLI_EXIT_FAILURE;
    }
    char *text = drumca_criteria_json_v2(dir, &c, &v2);
    drumca_v2_free(&v2);
    if (text == NULL) {
      cli_error("out of memory formatting JSON");
      return CLI_EXIT_FAILURE;
    }
    puts(text);
    free(text);
  } else {
    print_table(dir, &c);
  }
  return CLI_EXIT_OK;
}
