/*
 * scenarios.c: the reproduction's modes and scenarios (reproduce.h): each
 * scenario's parameters, its child `drumca run` command line, the figures
 * its seed 1 draws, its criteria's times and its cost.
 *
 * Invariant: a run's command line holds only what its scenario sets, its
 * seed and its place (repro_run_args), so that its run directory is what
 * `drumca run` writes with drumca's current defaults (version 1's
 * scenarios: with the preset printed); the same flags give
 * the same scenarios and command lines on every rank.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "drumca/config.h"
#include "drumca/params.h"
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
  s->reading = -1;
  s->role = MX_NONE;
  for (int i = 0; i < REPRO_MAX_SEEDS; i++)
    s->run[i].run_code = s->run[i].plot_code = -1;
  return s;
}

/* ------------------------------------------------------------- matrix -- */

/* The readings of V2.1: r and whether B lines every wall. */
static const struct {
  const char *name;
  long r;
  bool b_walls;
} READINGS[RD_COUNT] = {
    {"P", 30, false}, {"T", 100, false}, {"W", 30, true}, {"TW", 100, true}};

const char *repro_reading_name(int reading) {
  return reading >= 0 && reading < RD_COUNT ? READINGS[reading].name : "-";
}
long repro_reading_r(int reading) {
  return reading >= 0 && reading < RD_COUNT ? READINGS[reading].r : 0;
}
bool repro_reading_b_walls(int reading) {
  return reading >= 0 && reading < RD_COUNT && READINGS[reading].b_walls;
}

int repro_default_reading(void) {
  const drumca_params p = drumca_params_default();
  const bool b_walls = p.x_wall == DRUMCA_WALL_B && p.floor == DRUMCA_WALL_B;
  for (int k = 0; k < RD_COUNT; k++)
    if (READINGS[k].r == p.r && READINGS[k].b_walls == b_walls)
      return k;
  return RD_P;
}

/* The matrix's sizes and times in one mode (docs/criteria.md, V2.1 for the
 * full mode, "--quick" and "--tiny" below it for the others). */
typedef struct mx_sizes {
  int ny;
  long steps, sample_fig1, sample, average_from;
  long snaps[3];
  bool every_scenario; /* V2.1's whole table, else quick's five */
  int ny5;             /* m_fig5; 0: cut */
  long steps5, sample5;
  long rs_steps, rs_average_from; /* the r-series */
  long rs_r[5];
  int n_rs;
  int ny_paper; /* the paper's Fig. 5 drum; 0: cut */
  long steps_paper, sample_paper;
} mx_sizes;

static const mx_sizes MX_FULL = {
    200,  10000,  50,  100,  9000, {100, 1000, 10000},      true,
    512,  20000,  100, 2000, 1000, {30, 60, 100, 200, 300}, 5,
    1024, 100000, 250};
static const mx_sizes MX_QUICK = {
    200,       1500, 50, 50, 1350, {100, 1000, 1500}, false, 0, 0, 0, 500, 250,
    {30, 300}, 2,    0,  0,  0};
static const mx_sizes MX_TINY = {64,        300, 10, 10, 250, {100, 200, 300},
                                 false,     0,   0,  0,  100, 50,
                                 {30, 300}, 2,   0,  0,  0};

static const mx_sizes *mx_sizes_of(const repro *R) {
  return R->mode == &REPRO_MODE_FULL    ? &MX_FULL
         : R->mode == &REPRO_MODE_QUICK ? &MX_QUICK
                                        : &MX_TINY;
}

/* A matrix scenario of `reading` with the mode's drum, length and
 * sampling; the caller sets what its role changes. */
static repro_scenario *add_mx(repro *R, int reading, repro_role role,
                              const char *tail, double faa, double fab,
                              double fbb, const char *what) {
  const mx_sizes *z = mx_sizes_of(R);
  char name[32];
  snprintf(name, sizeof name, "%s_%s", repro_reading_name(reading), tail);
  repro_scenario *s = add_scenario(R, name, SC_MATRIX, fab, fbb, what);
  s->reading = reading;
  s->role = role;
  s->mx.faa = faa;
  s->mx.r = repro_reading_r(reading);
  s->mx.b_walls = repro_reading_b_walls(reading);
  s->mx.ny = z->ny;
  s->mx.steps = z->steps;
  s->mx.sample = z->sample;
  return s;
}

/* Snapshots at the mode's three times and the maps averaged from its
 * averaging start: what m_fig1 and the controls keep. */
static void mx_full_outputs(const mx_sizes *z, repro_scenario *s) {
  s->mx.sample = z->sample_fig1;
  memcpy(s->mx.snaps, z->snaps, sizeof s->mx.snaps);
  s->mx.nsnaps = 3;
  s->mx.average_from = z->average_from;
}

static void add_reading(repro *R, int reading) {
  const mx_sizes *z = mx_sizes_of(R);
  const bool all = z->every_scenario;
  char tail[24], what[96];
  repro_scenario *s =
      add_mx(R, reading, MX_FIG1, "fig1", 0.4, 0.44, 1.0, "the paper's drum");
  mx_full_outputs(z, s);
  s = add_mx(R, reading, MX_FIG1D, "fig1d", 0.4, 0.44, 0.7, "fbb = 0.7");
  s->mx.snaps[0] = z->snaps[0];
  s->mx.snaps[1] = z->steps;
  s->mx.nsnaps = 2;
  if (all) {
    s = add_mx(R, reading, MX_FIG4, "fig4", 0.4, 0.44, 1.2, "fbb = 1.2");
    s->mx.snaps[0] = z->steps;
    s->mx.nsnaps = 1;
    s->mx.average_from = z->average_from;
  }
  static const double fabs_[] = {0.1, 0.2, 0.6, 0.8, 1.0, 1.2};
  for (size_t i = 0; i < sizeof fabs_ / sizeof fabs_[0]; i++) {
    if (!all && fabs_[i] != 1.2)
      continue;
    snprintf(tail, sizeof tail, "fab_%.1f", fabs_[i]);
    snprintf(what, sizeof what, "regimes: fab = %g", fabs_[i]);
    add_mx(R, reading, MX_FAB, tail, 0.4, fabs_[i], 1.0, what);
  }
  static const double fbbs[] = {0.5, 0.6};
  for (size_t i = 0; all && i < sizeof fbbs / sizeof fbbs[0]; i++) {
    snprintf(tail, sizeof tail, "fbb_%.1f", fbbs[i]);
    snprintf(what, sizeof what, "regimes: fbb = %g", fbbs[i]);
    add_mx(R, reading, MX_FBB, tail, 0.4, 0.44, fbbs[i], what);
  }
  static const double sames[] = {0.4, 0.7, 1.0};
  for (size_t i = 0; i < sizeof sames / sizeof sames[0]; i++) {
    if (!all && sames[i] == 0.7)
      continue;
    snprintf(tail, sizeof tail, "same_%.1f", sames[i]);
    snprintf(what, sizeof what, "control: identical grains, f = %g", sames[i]);
    s = add_mx(R, reading, MX_SAME, tail, sames[i], sames[i], sames[i], what);
    mx_full_outputs(z, s);
  }
  if (z->ny5 > 0) {
    s = add_mx(R, reading, MX_FIG5, "fig5", 0.4, 0.44, 1.0,
               "a long drum (claim 6's matrix cell)");
    s->mx.ny = z->ny5;
    s->mx.steps = z->steps5;
    s->mx.sample = z->sample5;
  }
}

/* Claim 4's r-series of one wall reading (RD_P: B end walls, RD_W: B at
 * every wall). */
static void add_rseries(repro *R, int walls) {
  const mx_sizes *z = mx_sizes_of(R);
  const char *wall_name = walls == RD_W ? "walls" : "ends";
  for (int i = 0; i <= z->n_rs; i++) {
    const bool relax = i == z->n_rs;
    char name[32], what[96];
    if (relax) {
      snprintf(name, sizeof name, "%s_relax", wall_name);
      snprintf(what, sizeof what, "r-series (%s): relax unit",
               walls == RD_W ? "B at every wall" : "B end walls");
    } else {
      snprintf(name, sizeof name, "%s_r%ld", wall_name, z->rs_r[i]);
      snprintf(what, sizeof what, "r-series (%s): r = %ld",
               walls == RD_W ? "B at every wall" : "B end walls", z->rs_r[i]);
    }
    repro_scenario *s = add_scenario(R, name, SC_MATRIX, 0.44, 1.0, what);
    s->reading = walls;
    s->role = MX_RSERIES;
    s->mx.faa = 0.4;
    s->mx.r = relax ? 0 : z->rs_r[i];
    s->mx.event = relax;
    s->mx.b_walls = repro_reading_b_walls(walls);
    s->mx.ny = z->ny;
    s->mx.steps = z->rs_steps;
    s->mx.sample = 100 < z->rs_steps ? 100 : z->sample;
    s->mx.average_from = z->rs_average_from;
  }
}

static void build_matrix(repro *R) {
  for (int k = 0; k < RD_COUNT; k++)
    add_reading(R, k);
  add_rseries(R, RD_P);
  add_rseries(R, RD_W);
  const mx_sizes *z = mx_sizes_of(R);
  if (z->ny_paper > 0) {
    const int d = repro_default_reading();
    repro_scenario *s =
        add_scenario(R, "paper_fig5", SC_MATRIX, 0.44, 1.0,
                     "Fig. 5: the paper's long drum, in the default reading");
    s->reading = d;
    s->role = MX_PAPER5;
    s->mx.faa = 0.4;
    s->mx.r = repro_reading_r(d);
    s->mx.b_walls = repro_reading_b_walls(d);
    /* r = 100 costs the fast engine about twice r = 30 (the time-unit
     * study); the event engine, the same law, runs it about 1.1x faster
     * (docs/criteria.md, V2.1). */
    s->mx.event = s->mx.r != 30;
    s->mx.ny = z->ny_paper;
    s->mx.steps = z->steps_paper;
    s->mx.sample = z->sample_paper;
  }
}

const repro_scenario *repro_find_mx(const repro *R, int reading,
                                    repro_role role, double f) {
  for (int i = 0; i < R->n; i++) {
    const repro_scenario *s = &R->sc[i];
    if (s->role != role || s->reading != reading)
      continue;
    const double v = role == MX_FAB       ? s->fab
                     : role == MX_FBB     ? s->fbb
                     : role == MX_SAME    ? s->mx.faa
                     : role == MX_RSERIES ? (double)s->mx.r
                                          : f;
    if (fabs(v - f) < 1e-9)
      return s;
  }
  return NULL;
}

void repro_build_scenarios(repro *R) {
  if (R->matrix) {
    build_matrix(R);
    return;
  }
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

drumca_engine repro_scenario_engine(const repro *R, const repro_scenario *s) {
  return s->kind == SC_MATRIX && s->mx.event ? DRUMCA_ENGINE_EVENT : R->engine;
}

int repro_run_sectors(const repro *R, const repro_scenario *s) {
  return repro_scenario_engine(R, s) == DRUMCA_ENGINE_EVENT
             ? 0
             : repro_sectors_for(repro_ny_of(R, s));
}

int repro_ny_of(const repro *R, const repro_scenario *s) {
  if (s->kind == SC_MATRIX)
    return s->mx.ny;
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
  /* Criteria version 1 judges the printed reading, whatever the default:
   * its runs (and a DIR made before the default changed) stay P's. First,
   * as repro_run_config reads the words in order and a preset sets r. */
  if (s->kind != SC_MATRIX)
    repro_arg(a, "--preset=printed");
  const int ny = repro_ny_of(R, s);
  /* The paper's drum and frictions (Fig. 1 caption), then the scenario's
   * own changes. */
  repro_arg(a, "--nx=10");
  repro_arg(a, "--ny=%d", ny);
  repro_arg(a, "--nz=40");
  repro_arg(a, "--faa=%g", s->kind == SC_MATRIX ? s->mx.faa : 0.4);
  repro_arg(a, "--fab=%g", s->fab);
  repro_arg(a, "--fbb=%g", s->fbb);
  repro_arg(a, "--lambda=0.5");
  switch (s->kind) {
  case SC_MATRIX: {
    /* Every setting of the reading is named, not left to drumca's
     * defaults: the matrix keeps its runs when the defaults follow the
     * score (V2.9). */
    const repro_mx_run *x = &s->mx;
    const char *w = x->b_walls ? "B" : "empty";
    repro_arg(a, "--end-wall=B");
    repro_arg(a, "--x-wall=%s", w);
    repro_arg(a, "--floor=%s", w);
    if (x->r > 0) {
      repro_arg(a, "--slide-unit=sweep");
      repro_arg(a, "--r=%ld", x->r);
    } else {
      repro_arg(a, "--slide-unit=relax");
    }
    repro_arg(a, "--steps=%ld", x->steps);
    repro_arg(a, "--sample-every=%ld", x->sample);
    if (x->nsnaps == 1)
      repro_arg(a, "--snapshot-at=%ld", x->snaps[0]);
    else if (x->nsnaps == 2)
      repro_arg(a, "--snapshot-at=%ld,%ld", x->snaps[0], x->snaps[1]);
    else if (x->nsnaps == 3)
      repro_arg(a, "--snapshot-at=%ld,%ld,%ld", x->snaps[0], x->snaps[1],
                x->snaps[2]);
    if (x->average_from > 0)
      repro_arg(a, "--average-from=%ld", x->average_from);
    /* A tenth of the run at a time: a reproduce cut off loses little. */
    repro_arg(a, "--checkpoint-every=%ld",
              x->steps / 10 > 0 ? x->steps / 10 : 1);
    break;
  }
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
  const drumca_engine engine = repro_scenario_engine(R, s);
  const int k = engine == DRUMCA_ENGINE_EVENT ? 0 : repro_sectors_for(ny);
  if (k > 0) {
    repro_arg(a, "--sectors=%d", k);
    repro_arg(a, "--threads=%d", R->threads);
  }
  /* The default engine is not named: the runs' logs stay as they were. */
  if (engine != DRUMCA_ENGINE_FAST)
    repro_arg(a, "--engine=%s", drumca_engine_name(engine));
  repro_arg(a, "--seed=%d", seed);
  char dir[REPRO_PATH];
  repro_run_dir(R, s, seed, dir, sizeof dir);
  repro_arg(a, "--out=%s", dir);
  repro_arg(a, "--force");
}

/* The figures each scenario draws: those the report shows, to keep the PNG
 * total small. */
const char *repro_plot_only(const repro_scenario *s) {
  switch (s->role) {
  case MX_FIG1:
    return "fig1_core,fig1_front,fig3_profile,spacetime,bands";
  case MX_FIG1D:
    return "fig1_core,fig1_front";
  case MX_FIG4:
    return "fig4,fig3_profile";
  case MX_FIG5:
  case MX_PAPER5:
    return "fig5,spacetime";
  case MX_NONE:
    break;
  default:
    /* The sweeps, the controls and the r-series are judged by their
     * tables. */
    return NULL;
  }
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

long repro_plot_t1(const repro *R, const repro_scenario *s) {
  if (s->role == MX_FIG5 || s->role == MX_PAPER5)
    return 2500;
  return s->kind == SC_FIG5 ? R->mode->t1_5 : 0;
}

drumca_criteria_opts repro_crit_opts(const repro *R, const repro_scenario *s) {
  if (s->kind == SC_MATRIX) {
    /* Version 1's single-run times read in the matrix's own: claim 2's
     * early time is the second snapshot (1000 in full mode), its late one
     * the end; a run shorter than that (the r-series) takes its middle. */
    const mx_sizes *z = mx_sizes_of(R);
    const long t_early =
        z->snaps[1] < s->mx.steps ? z->snaps[1] : s->mx.steps / 2;
    drumca_criteria_opts o = {t_early, s->mx.steps, 2500};
    if (s->role != MX_FIG5 && s->role != MX_PAPER5 &&
        R->mode != &REPRO_MODE_FULL)
      o.t1 = z->snaps[1];
    return o;
  }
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
  if (s->role == MX_PAPER5)
    /* Last: its reading is the default, which the matrix's score may
     * change (V2.9); the matrix ends first. */
    return -1.0;
  if (s->kind == SC_MATRIX) {
    /* The time-unit study: at r = 30, 100, 300 the same drum took 10, 19
     * and 71 s; the event engine in the relax unit about 2.3 times r =
     * 30. */
    const double per_r = s->mx.r > 0 ? 0.5 + (double)s->mx.r / 60.0 : 2.3;
    return (double)s->mx.ny * (double)s->mx.steps * per_r;
  }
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
