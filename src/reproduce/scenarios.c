/*
 * scenarios.c: the reproduction's modes and scenarios (reproduce.h): each
 * scenario's parameters, its child `drumca run` command line, the figures
 * its seed 1 draws, its criteria's times and its cost.
 *
 * Invariant: a run's command line holds only what its scenario sets, its
 * seed and its place (repro_run_args), so that its run directory is what
 * `drumca run` writes with drumca's current defaults; the same flags give
 * the same scenarios and command lines on every rank.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "drumca/config.h"
#include "reproduce.h"

/* ---------------------------------------------------------------- modes -- */

/* The sampling intervals keep each space-time diagram near 100 to 400 rows:
 * the PNG of a noisy rho(y, t) grows with its rows, and the report's
 * pictures should stay a few MB in all. Eight seeds in full mode resolve a
 * verdict to an eighth; three in quick mode are the fewest that give a
 * standard error with a meaning at a few minutes' cost. */
const repro_mode REPRO_MODE_FULL = {"full", 200,  10000,  100,  1000, 300,
                                    2000,   1024, 100000, 2500, 250,  8};
const repro_mode REPRO_MODE_QUICK = {"quick", 200, 3000,  20,   1000, 150,
                                     1000,    512, 10000, 1000, 50,   3};
/* For the test suite only (tests/reproduce_test.sh): seconds, not minutes. */
const repro_mode REPRO_MODE_TINY = {"tiny", 64,  300, 10,  200, 60,
                                    200,    512, 400, 100, 10,  2};

/* ------------------------------------------------------------ scenarios -- */

static repro_scenario *add_scenario(repro *R, const char *name, repro_kind kind,
                                    double fab, double fbb, const char *what) {
  repro_scenario *s = &R->sc[R->n++];
  memset(s, 0, sizeof *s);
  snprintf(s->name, sizeof s->name, "%s", name);
  snprintf(s->what, sizeof s->what, "%s", what);
  s->kind = kind;
  s->fab = fab;
  s->fbb = fbb;
  for (int i = 0; i < REPRO_MAX_SEEDS; i++)
    s->run[i].run_code = s->run[i].plot_code = -1;
  return s;
}

void repro_build_scenarios(repro *R) {
  repro_scenario *s;
  s = add_scenario(R, "fig1", SC_FIG1, 0.44, 1.0,
                   "Fig. 1a-c, Fig. 3: the paper's drum");
  s->in_fab_sweep = s->in_fbb_sweep = true;
  s = add_scenario(R, "fig1d", SC_FIG1D, 0.44, 0.7, "Fig. 1d: fbb = 0.7");
  s->in_fbb_sweep = true;
  add_scenario(R, "fig3_slow", SC_SLOW, 0.44, 1.0, "Fig. 3: a slower rotation");
  add_scenario(R, "fig4", SC_FIG4, 0.44, 1.2, "Fig. 4: fbb = 1.2");
  add_scenario(R, "fig5", SC_FIG5, 0.44, 1.0, "Fig. 5: the long drum");
  static const double fabs_[] = {0.1, 0.2, 0.6, 0.8, 1.0, 1.2};
  for (size_t i = 0; i < sizeof fabs_ / sizeof fabs_[0]; i++) {
    char name[32], what[96];
    snprintf(name, sizeof name, "sweep_fab_%.1f", fabs_[i]);
    snprintf(what, sizeof what, "regimes: fab = %g", fabs_[i]);
    s = add_scenario(R, name, SC_SWEEP, fabs_[i], 1.0, what);
    s->in_fab_sweep = true;
  }
  static const double fbbs[] = {0.5, 0.6};
  for (size_t i = 0; i < sizeof fbbs / sizeof fbbs[0]; i++) {
    char name[32], what[96];
    snprintf(name, sizeof name, "sweep_fbb_%.1f", fbbs[i]);
    snprintf(what, sizeof what, "regimes: fbb = %g", fbbs[i]);
    s = add_scenario(R, name, SC_SWEEP, 0.44, fbbs[i], what);
    s->in_fbb_sweep = true;
  }
}

const repro_scenario *repro_find(const repro *R, repro_kind kind) {
  for (int i = 0; i < R->n; i++)
    if (R->sc[i].kind == kind)
      return &R->sc[i];
  return NULL;
}

/* --------------------------------------------------------- child argv -- */

void repro_arg(repro_argv *a, const char *fmt, ...) {
  if (a->argc >= REPRO_ARGS || a->used >= sizeof a->buf)
    return;
  va_list ap;
  va_start(ap, fmt);
  const int n = vsnprintf(a->buf + a->used, sizeof a->buf - a->used, fmt, ap);
  va_end(ap);
  if (n < 0 || (size_t)n >= sizeof a->buf - a->used)
    return;
  a->argv[a->argc++] = a->buf + a->used;
  a->argv[a->argc] = NULL;
  a->used += (size_t)n + 1;
}

/* The sector count of a drum of ny slices: ny / 128 slabs when that gives at
 * least 4 (two slabs of each colour to share out), else serial updating. */
int repro_sectors_for(int ny) { return ny / 128 >= 4 ? ny / 128 : 0; }

int repro_run_sectors(const repro *R, int ny) {
  return R->engine == DRUMCA_ENGINE_EVENT ? 0 : repro_sectors_for(ny);
}

int repro_ny_of(const repro *R, const repro_scenario *s) {
  return s->kind == SC_FIG5 ? R->mode->ny5 : R->mode->ny;
}

void repro_run_dir(const repro *R, const repro_scenario *s, int seed, char *buf,
                   size_t size) {
  snprintf(buf, size, "%s/%s/s%d", R->out, s->name, seed);
}

void repro_run_log(const repro *R, const repro_scenario *s, int seed, char *buf,
                   size_t size) {
  snprintf(buf, size, "%s/logs/%s_s%d.log", R->out, s->name, seed);
}

/* The `drumca run` arguments of a scenario's seed: only what the scenario
 * sets, and the seed. */
void repro_run_args(const repro *R, const repro_scenario *s, int seed,
                    repro_argv *a) {
  const repro_mode *m = R->mode;
  repro_arg(a, "drumca");
  repro_arg(a, "run");
  const int ny = repro_ny_of(R, s);
  /* The paper's drum and frictions (Fig. 1 caption), then the scenario's
   * own changes. */
  repro_arg(a, "--nx=10");
  repro_arg(a, "--ny=%d", ny);
  repro_arg(a, "--nz=40");
  repro_arg(a, "--faa=0.4");
  repro_arg(a, "--fab=%g", s->fab);
  repro_arg(a, "--fbb=%g", s->fbb);
  repro_arg(a, "--lambda=0.5");
  switch (s->kind) {
  case SC_FIG1:
    repro_arg(a, "--r=30");
    repro_arg(a, "--steps=%ld", m->steps);
    repro_arg(a, "--sample-every=%ld", m->sample);
    repro_arg(a, "--snapshot-at=%d,%ld,%ld", DRUMCA_CRIT_RADIAL_T, m->t_early,
              m->steps);
    break;
  case SC_FIG1D:
    repro_arg(a, "--r=30");
    repro_arg(a, "--steps=%ld", m->steps);
    repro_arg(a, "--sample-every=%ld", m->sample);
    repro_arg(a, "--snapshot-at=%ld", m->steps);
    break;
  case SC_SLOW:
    repro_arg(a, "--r=%ld", m->r_slow);
    repro_arg(a, "--steps=%ld", m->steps_slow);
    break;
  case SC_FIG4:
    /* The paper averages Fig. 4 over t = 9000..10000: the last tenth. */
    repro_arg(a, "--r=30");
    repro_arg(a, "--steps=%ld", m->steps);
    repro_arg(a, "--sample-every=%ld", m->sample);
    repro_arg(a, "--average-from=%ld", m->steps - m->steps / 10);
    break;
  case SC_FIG5:
    repro_arg(a, "--r=30");
    repro_arg(a, "--steps=%ld", m->steps5);
    repro_arg(a, "--sample-every=%ld", m->sample5);
    break;
  case SC_SWEEP:
    repro_arg(a, "--r=30");
    repro_arg(a, "--steps=%ld", m->steps);
    repro_arg(a, "--sample-every=%ld", m->sample);
    break;
  }
  const int k = repro_run_sectors(R, ny);
  if (k > 0) {
    repro_arg(a, "--sectors=%d", k);
    repro_arg(a, "--threads=%d", R->threads);
  }
  /* The default engine is not named: the runs' logs stay as they were. */
  if (R->engine != DRUMCA_ENGINE_FAST)
    repro_arg(a, "--engine=%s", drumca_engine_name(R->engine));
  repro_arg(a, "--seed=%d", seed);
  char dir[REPRO_PATH];
  repro_run_dir(R, s, seed, dir, sizeof dir);
  repro_arg(a, "--out=%s", dir);
  repro_arg(a, "--force");
}

/* The figures each scenario draws: those the report shows, to keep the PNG
 * total small. */
const char *repro_plot_only(const repro_scenario *s) {
  switch (s->kind) {
  case SC_FIG1:
    return "fig1_core,fig1_front,fig3_profile,spacetime,bands";
  case SC_FIG1D:
    return "fig1_core,fig1_front";
  case SC_SLOW:
    return "fig3_profile";
  case SC_FIG4:
    return "fig4,fig3_profile";
  case SC_FIG5:
    return "fig5,spacetime";
  case SC_SWEEP:
  default:
    /* The sweeps are judged by their table; pictures of ten near-mixtures
     * would cost a few MB and show little. */
    return NULL;
  }
}

drumca_criteria_opts repro_crit_opts(const repro *R, const repro_scenario *s) {
  drumca_criteria_opts o = {R->mode->t_early, R->mode->steps, 2500};
  if (s->kind == SC_FIG5) {
    o.t1 = R->mode->t1_5;
    o.t_late = R->mode->steps5;
  }
  return o;
}

void repro_crit_file(const repro *R, const repro_scenario *s, int seed,
                     char *buf, size_t size) {
  snprintf(buf, size, "%s/criteria/%s_s%d.json", R->out, s->name, seed);
}

/* The work of a run, to start the longest first: slices x steps. */
double repro_job_cost(const repro *R, const repro_job *j) {
  const repro_scenario *s = &R->sc[j->sc];
  const repro_mode *m = R->mode;
  const long steps = s->kind == SC_FIG5   ? m->steps5
                     : s->kind == SC_SLOW ? m->steps_slow
                                          : m->steps;
  return (double)repro_ny_of(R, s) * (double)steps;
}

bool repro_run_config(const repro *R, const repro_scenario *s, int seed,
                      drumca_config *cfg) {
  repro_argv a = {.used = 0, .argc = 0};
  repro_run_args(R, s, seed, &a);
  drumca_error err;
  /* argv[0] and [1] are "drumca run"; each word after is "--name=value",
   * or "--name" for a switch, as cli_next_flag splits them. */
  for (int i = 2; i < a.argc; i++) {
    const char *word = a.argv[i] + 2;
    const char *eq = strchr(word, '=');
    char name[64];
    const size_t len = eq != NULL ? (size_t)(eq - word) : strlen(word);
    if (len >= sizeof name)
      return false;
    memcpy(name, word, len);
    name[len] = '\0';
    if (drumca_config_set(cfg, name, eq != NULL ? eq + 1 : "on", &err) !=
        DRUMCA_OK)
      return false;
  }
  return drumca_config_validate(cfg, &err) == DRUMCA_OK;
}
