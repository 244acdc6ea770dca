/*
 * cmd_reproduce.c: `drumca reproduce [--quick] [--out DIR] [--threads N]`:
 * runs the scenarios of the paper's Figs. 1a-d, 3, 4, 5 and its regime
 * sweeps, each as a child `drumca run` into DIR/<scenario>/ followed by a
 * child `drumca plot`, measures the criteria of docs/criteria.md on each,
 * and writes DIR/report.md and DIR/report.html: claim by claim the paper's
 * sentence, the figures, the measured values and a verdict.
 *
 * Invariant: every run is made by this same program's `run` subcommand
 * (through /proc/self/exe), with only the scenario's own parameters on its
 * command line, so each run directory is exactly what `drumca run` writes
 * with drumca's current defaults; the criteria are computed by the same
 * library calls `drumca criteria` uses. The report always has one verdict
 * line per claim, "not measured" when a run failed.
 */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "parent_death.h"
#include "drumca/config.h"
#include "drumca/criteria.h"

/* The output directory's path is kept shorter than the paths built from it,
 * so that every "DIR/<scenario>/<file>" fits. */
enum {
  REPRO_OUT = 3072,
  REPRO_PATH = 4096,
  REPRO_ARGS = 48,
  REPRO_ARGBUF = 2048
};

static void reproduce_usage(FILE *out) {
  fputs("usage: drumca reproduce [--quick] [--out DIR] [--threads N] "
        "[--force]\n"
        "\n"
        "Runs the scenarios of the paper's figures (Fig. 1a-d, 3, 4, 5) and\n"
        "its regime sweeps with drumca's current defaults, draws their\n"
        "figures, measures the criteria of docs/criteria.md and writes\n"
        "DIR/report.md and DIR/report.html, one verdict per claim.\n"
        "\n"
        "options:\n"
        "  --quick       reduced sizes and times (a few minutes on 2 cores)\n"
        "                instead of the paper's (ny = 200 for 10^4 steps,\n"
        "                Fig. 5 at ny = 1024 for 10^5 steps)\n"
        "  --out DIR     where to write (default drumca-reproduce; created)\n"
        "  --threads N   threads of the sector mode of the long drums\n"
        "                (default 2)\n"
        "  --force       write into a non-empty DIR\n"
        "  --report-only run nothing: measure the runs already in DIR (made\n"
        "                by the same mode) and write the report again\n"
        "  --help        show this help\n"
        "\n"
        "exit codes: 0 done (every run ran; the verdicts are in the report),\n"
        "1 a run, a plot or the report failed, 2 bad usage\n",
        out);
}

/* ---------------------------------------------------------------- modes -- */

/* The sizes and times of one mode. */
typedef struct repro_mode {
  const char *name;
  int ny;       /* Figs. 1, 3, 4 and the sweeps */
  long steps;   /* their length */
  long sample;  /* their sampling interval (a divisor of 100) */
  long t_early; /* Fig. 1b */
  long r_slow;  /* the slower rotation of the S-shape claim */
  long steps_slow;
  int ny5; /* Fig. 5 */
  long steps5, t1_5, sample5;
} repro_mode;

/* The sampling intervals keep each space-time diagram near 100 to 400 rows:
 * the PNG of a noisy rho(y, t) grows with its rows, and the report's
 * pictures should stay a few MB in all. */
static const repro_mode MODE_FULL = {"full", 200,  10000,  100,  1000, 300,
                                     2000,   1024, 100000, 2500, 250};
static const repro_mode MODE_QUICK = {"quick", 200, 3000,  20,   1000, 150,
                                      1000,    512, 10000, 1000, 50};
/* For the test suite only (tests/reproduce_test.sh): seconds, not minutes. */
static const repro_mode MODE_TINY = {"tiny", 64,  300, 10,  200, 60,
                                     200,    512, 400, 100, 10};

/* ------------------------------------------------------------ scenarios -- */

typedef enum repro_kind {
  SC_FIG1,  /* the paper's drum: Fig. 1a-c, Fig. 3 at r = 30 */
  SC_FIG1D, /* fbb = 0.7: Fig. 1d */
  SC_SLOW,  /* a slower rotation: Fig. 3's straightening */
  SC_FIG4,  /* fbb = 1.2: Fig. 4 */
  SC_FIG5,  /* the long drum: Fig. 5 */
  SC_SWEEP  /* one point of a regime sweep */
} repro_kind;

typedef struct repro_scenario {
  char name[32];
  char what[96];
  repro_kind kind;
  double fab, fbb;
  bool in_fab_sweep, in_fbb_sweep;
  /* results */
  int run_code, plot_code; /* exit codes; -1: not run */
  double seconds;
  bool measured;
  drumca_criteria crit;
} repro_scenario;

#define MAX_SCENARIOS 20

typedef struct repro {
  const repro_mode *mode;
  char out[REPRO_OUT];
  int threads;
  bool report_only; /* measure the runs already in out, run nothing */
  repro_scenario sc[MAX_SCENARIOS];
  int n;
} repro;

static repro_scenario *add_scenario(repro *R, const char *name, repro_kind kind,
                                    double fab, double fbb, const char *what) {
  repro_scenario *s = &R->sc[R->n++];
  memset(s, 0, sizeof *s);
  snprintf(s->name, sizeof s->name, "%s", name);
  snprintf(s->what, sizeof s->what, "%s", what);
  s->kind = kind;
  s->fab = fab;
  s->fbb = fbb;
  s->run_code = s->plot_code = -1;
  return s;
}

static void build_scenarios(repro *R) {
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

static repro_scenario *find(repro *R, repro_kind kind) {
  for (int i = 0; i < R->n; i++)
    if (R->sc[i].kind == kind)
      return &R->sc[i];
  return NULL;
}

/* --------------------------------------------------------- child argv -- */

typedef struct argv_buf {
  char buf[REPRO_ARGBUF];
  size_t used;
  char *argv[REPRO_ARGS + 1];
  int argc;
} argv_buf;

static void arg(argv_buf *a, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void arg(argv_buf *a, const char *fmt, ...) {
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
static int sectors_for(int ny) { return ny / 128 >= 4 ? ny / 128 : 0; }

/* The `drumca run` arguments of a scenario: only what the scenario sets. */
static void run_args(const repro *R, const repro_scenario *s, argv_buf *a) {
  const repro_mode *m = R->mode;
  arg(a, "drumca");
  arg(a, "run");
  const int ny = s->kind == SC_FIG5 ? m->ny5 : m->ny;
  /* The paper's drum and frictions (Fig. 1 caption), then the scenario's
   * own changes. */
  arg(a, "--nx=10");
  arg(a, "--ny=%d", ny);
  arg(a, "--nz=40");
  arg(a, "--faa=0.4");
  arg(a, "--fab=%g", s->fab);
  arg(a, "--fbb=%g", s->fbb);
  arg(a, "--lambda=0.5");
  switch (s->kind) {
  case SC_FIG1:
    arg(a, "--r=30");
    arg(a, "--steps=%ld", m->steps);
    arg(a, "--sample-every=%ld", m->sample);
    arg(a, "--snapshot-at=%d,%ld,%ld", DRUMCA_CRIT_RADIAL_T, m->t_early,
        m->steps);
    break;
  case SC_FIG1D:
    arg(a, "--r=30");
    arg(a, "--steps=%ld", m->steps);
    arg(a, "--sample-every=%ld", m->sample);
    arg(a, "--snapshot-at=%ld", m->steps);
    break;
  case SC_SLOW:
    arg(a, "--r=%ld", m->r_slow);
    arg(a, "--steps=%ld", m->steps_slow);
    break;
  case SC_FIG4:
    /* The paper averages Fig. 4 over t = 9000..10000: the last tenth. */
    arg(a, "--r=30");
    arg(a, "--steps=%ld", m->steps);
    arg(a, "--sample-every=%ld", m->sample);
    arg(a, "--average-from=%ld", m->steps - m->steps / 10);
    break;
  case SC_FIG5:
    arg(a, "--r=30");
    arg(a, "--steps=%ld", m->steps5);
    arg(a, "--sample-every=%ld", m->sample5);
    break;
  case SC_SWEEP:
    arg(a, "--r=30");
    arg(a, "--steps=%ld", m->steps);
    arg(a, "--sample-every=%ld", m->sample);
    break;
  }
  const int k = sectors_for(ny);
  if (k > 0) {
    arg(a, "--sectors=%d", k);
    arg(a, "--threads=%d", R->threads);
  }
  arg(a, "--out=%s/%s", R->out, s->name);
  arg(a, "--force");
}

/* The figures each scenario draws: those the report shows, to keep the PNG
 * total small. */
static const char *plot_only(const repro_scenario *s) {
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

/* Runs this program with argv (argv[0] is only a label), stdout and stderr
 * appended to log_path, stdin from /dev/null. Returns the child's exit code,
 * 128 + the signal that ended it, or -1 when it could not be started. */
static int run_child(const char *log_path, char *const argv[]) {
  FILE *log = fopen(log_path, "a");
  if (log != NULL) {
    fputs("$", log);
    for (int i = 0; argv[i] != NULL; i++)
      fprintf(log, " %s", argv[i]);
    fputc('\n', log);
    fclose(log);
  }
  fflush(stdout);
  fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0)
    return -1;
  if (pid == 0) {
    const int fd = open(log_path, O_WRONLY | O_CREAT | O_APPEND, 0666);
    const int in = open("/dev/null", O_RDONLY);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    if (in >= 0) {
      dup2(in, 0);
      close(in);
    }
    /* OpenMP's default spin-waiting makes the sector mode many times slower
     * on a machine whose cores are busy; passive waiting costs nothing
     * when they are not. A user's own setting wins. */
    setenv("OMP_WAIT_POLICY", "passive", 0);
    /* The scenario's run ends with this process, even on a kill -9
     * (parent_death.h). */
    char parent[32];
    snprintf(parent, sizeof parent, "%ld", (long)getppid());
    setenv(CLI_PARENT_PID_ENV, parent, 1);
    execv("/proc/self/exe", argv);
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR)
      return -1;
  if (WIFEXITED(status))
    return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

static bool dir_empty(const char *path) {
  DIR *d = opendir(path);
  if (d == NULL)
    return true;
  bool empty = true;
  for (struct dirent *e; (e = readdir(d)) != NULL;)
    if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
      empty = false;
  closedir(d);
  return empty;
}

static drumca_criteria_opts crit_opts(const repro *R, const repro_scenario *s) {
  drumca_criteria_opts o = {R->mode->t_early, R->mode->steps, 2500};
  if (s->kind == SC_FIG5) {
    o.t1 = R->mode->t1_5;
    o.t_late = R->mode->steps5;
  }
  return o;
}

/* Runs, plots and measures one scenario; prints its progress line. */
static void do_scenario(repro *R, int i) {
  repro_scenario *s = &R->sc[i];
  char log[REPRO_PATH], dir[REPRO_PATH];
  snprintf(log, sizeof log, "%s/logs/%s.log", R->out, s->name);
  snprintf(dir, sizeof dir, "%s/%s", R->out, s->name);
  printf("reproduce: [%2d/%d] %-14s %s ...", i + 1, R->n, s->name, s->what);
  fflush(stdout);
  const double t0 = cli_now();
  if (R->report_only) {
    char path[REPRO_PATH + 16];
    snprintf(path, sizeof path, "%s/run.json", dir);
    s->run_code = access(path, R_OK) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAILURE;
  } else {
    remove(log);
    argv_buf a = {.used = 0, .argc = 0};
    run_args(R, s, &a);
    s->run_code = run_child(log, a.argv);
  }
  /* 3 is an overflow: the run stopped but kept its outputs. */
  if (s->run_code == CLI_EXIT_OK || s->run_code == CLI_EXIT_OVERFLOW) {
    const char *only = plot_only(s);
    s->plot_code = CLI_EXIT_OK;
    if (only != NULL && !R->report_only) {
      argv_buf p = {.used = 0, .argc = 0};
      arg(&p, "drumca");
      arg(&p, "plot");
      arg(&p, "%s", dir);
      arg(&p, "--only=%s", only);
      if (s->kind == SC_FIG5)
        arg(&p, "--t1=%ld", R->mode->t1_5);
      s->plot_code = run_child(log, p.argv);
    }
    drumca_error err = {{0}};
    const drumca_criteria_opts o = crit_opts(R, s);
    s->measured = drumca_criteria_load(dir, &o, &s->crit, &err) == DRUMCA_OK;
    if (!s->measured) {
      FILE *f = fopen(log, "a");
      if (f != NULL) {
        fprintf(f, "criteria: %s\n", err.msg);
        fclose(f);
      }
    } else {
      char name[REPRO_PATH];
      snprintf(name, sizeof name, "%s/criteria/%s.json", R->out, s->name);
      char *text = cli_criteria_json(s->name, &s->crit);
      FILE *f = text != NULL ? fopen(name, "w") : NULL;
      if (f != NULL) {
        fputs(text, f);
        fputc('\n', f);
        fclose(f);
      }
      free(text);
    }
  }
  s->seconds = cli_now() - t0;
  if (s->run_code == CLI_EXIT_OK && s->plot_code == CLI_EXIT_OK)
    printf(" done in %.1f s\n", s->seconds);
  else
    printf(" %s (run exit %d, plot exit %d; see logs/%s.log) after %.1f s\n",
           s->run_code == CLI_EXIT_OVERFLOW ? "overflowed" : "FAILED",
           s->run_code, s->plot_code, s->name, s->seconds);
  fflush(stdout);
}

/* --------------------------------------------------------------- report -- */

/* The report goes to two files at once: Markdown and HTML. */
typedef struct report {
  FILE *md, *html;
  const char *out;
} report;

static void html_text(FILE *f, const char *s) {
  for (; *s; s++) {
    if (*s == '<')
      fputs("&lt;", f);
    else if (*s == '>')
      fputs("&gt;", f);
    else if (*s == '&')
      fputs("&amp;", f);
    else
      fputc(*s, f);
  }
}

static void rep_heading(report *r, int level, const char *text) {
  fprintf(r->md, "\n%.*s %s\n\n", level, "######", text);
  fprintf(r->html, "<h%d>", level);
  html_text(r->html, text);
  fprintf(r->html, "</h%d>\n", level);
}

static void rep_para(report *r, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void rep_para(report *r, const char *fmt, ...) {
  char buf[2048];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  fprintf(r->md, "%s\n\n", buf);
  fputs("<p>", r->html);
  html_text(r->html, buf);
  fputs("</p>\n", r->html);
}

static void rep_quote(report *r, const char *text) {
  fprintf(r->md, "> %s\n\n", text);
  fputs("<blockquote>", r->html);
  html_text(r->html, text);
  fputs("</blockquote>\n", r->html);
}

/* Images in one row; a missing file is named, not linked. */
static void rep_images(report *r, const char *const *paths, int n) {
  fputs("<div class=\"figs\">\n", r->html);
  for (int i = 0; i < n; i++) {
    char full[REPRO_PATH];
    snprintf(full, sizeof full, "%s/%s", r->out, paths[i]);
    if (access(full, R_OK) == 0) {
      fprintf(r->md, "![%s](%s)\n", paths[i], paths[i]);
      fprintf(r->html, "<a href=\"%s\"><img src=\"%s\" alt=\"%s\"></a>\n",
              paths[i], paths[i], paths[i]);
    } else {
      fprintf(r->md, "(figure missing: %s)\n", paths[i]);
      fprintf(r->html, "<p>(figure missing: %s)</p>\n", paths[i]);
    }
  }
  fputs("\n", r->md);
  fputs("</div>\n", r->html);
}

static void rep_table_start(report *r, const char *const *head, int n) {
  fputs("<table>\n<tr>", r->html);
  fputs("|", r->md);
  for (int i = 0; i < n; i++) {
    fprintf(r->md, " %s |", head[i]);
    fputs("<th>", r->html);
    html_text(r->html, head[i]);
    fputs("</th>", r->html);
  }
  fputs("\n|", r->md);
  for (int i = 0; i < n; i++)
    fputs("---|", r->md);
  fputs("\n", r->md);
  fputs("</tr>\n", r->html);
}

/* One row of n cells, given as a '|'-separated format. */
static void rep_row(report *r, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void rep_row(report *r, const char *fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  fprintf(r->md, "| %s |\n", buf);
  fputs("<tr><td>", r->html);
  for (const char *p = buf; *p; p++) {
    if (*p == '|') {
      fputs("</td><td>", r->html);
      continue;
    }
    char c[2] = {*p, '\0'};
    html_text(r->html, c);
  }
  fputs("</td></tr>\n", r->html);
}

static void rep_table_end(report *r) {
  fputs("\n", r->md);
  fputs("</table>\n", r->html);
}

static void rep_verdict(report *r, int claim, drumca_verdict v,
                        const char *why) {
  fprintf(r->md, "**Verdict (claim %d): %s.** %s\n\n", claim,
          drumca_verdict_name(v), why);
  fprintf(r->html, "<p class=\"verdict %s\"><b>Verdict (claim %d): %s.</b> ",
          v == DRUMCA_VERDICT_REPRODUCED ? "ok"
          : v == DRUMCA_VERDICT_PARTLY   ? "partly"
                                         : "no",
          claim, drumca_verdict_name(v));
  html_text(r->html, why);
  fputs("</p>\n", r->html);
}

static const char *yn(bool b) { return b ? "yes" : "no"; }

/* A scenario's criteria, or NULL when it did not run or was not measured. */
static const drumca_criteria *crit_of(const repro_scenario *s) {
  return s != NULL && s->measured ? &s->crit : NULL;
}

/* run.json of a scenario, parsed (NULL when absent or not JSON; the caller
 * deletes it). */
static cJSON *read_runjson(const repro *R, const repro_scenario *s) {
  char path[REPRO_PATH + 64];
  snprintf(path, sizeof path, "%s/%s/run.json", R->out, s->name);
  FILE *f = fopen(path, "rb");
  if (f == NULL)
    return NULL;
  char text[16384];
  const size_t n = fread(text, 1, sizeof text - 1, f);
  fclose(f);
  text[n] = '\0';
  return cJSON_Parse(text);
}

/* The run's own wall time from its run.json (NaN when unknown). */
static double run_seconds(const repro *R, const repro_scenario *s) {
  cJSON *root = read_runjson(R, s);
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(root, "wall_seconds");
  const double t = cJSON_IsNumber(v) ? v->valuedouble : NAN;
  cJSON_Delete(root);
  return t;
}

/* The reading the runs used, from run.json of the first scenario. */
static void rep_reading(report *r, const repro *R) {
  const char *path = "run.json";
  cJSON *root = read_runjson(R, &R->sc[0]);
  const cJSON *p = cJSON_GetObjectItemCaseSensitive(root, "parameters");
  if (!cJSON_IsObject(p)) {
    rep_para(r, "The reading used could not be read from %s/%s.", R->sc[0].name,
             path);
    cJSON_Delete(root);
    return;
  }
  char buf[1024] = "";
  size_t used = 0;
  static const char *const keys[] = {
      "h0",         "fill",          "end-wall",  "x-wall", "floor",
      "slide-unit", "friction-side", "self-term", "seed",   "engine"};
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(p, keys[i]);
    char val[64];
    if (cJSON_IsNumber(v))
      snprintf(val, sizeof val, "%g", v->valuedouble);
    else if (cJSON_IsString(v))
      snprintf(val, sizeof val, "%s", v->valuestring);
    else
      continue;
    used += (size_t)snprintf(buf + used, sizeof buf - used, "%s%s = %s",
                             used ? ", " : "", keys[i], val);
    if (used >= sizeof buf)
      break;
  }
  rep_para(r,
           "Every run uses drumca's defaults for what its scenario does not "
           "set; for these runs (from %s/run.json): %s.",
           R->sc[0].name, buf);
  cJSON_Delete(root);
}

static void claim1(report *r, repro *R) {
  const repro_scenario *s = find(R, SC_FIG1);
  const drumca_criteria *c = crit_of(s);
  rep_heading(r, 2,
              "Claim 1: radial segregation within about 100 steps "
              "(Fig. 1a)");
  rep_quote(r, "Starting with a homogeneous mixture, we first observe a "
               "sandwichlike structure as shown in Fig. 1(a). [...] This "
               "radial segregation is achieved in 100 time steps in the "
               "simulation.");
  const char *img[] = {"fig1/figures/fig1_core_100.png"};
  rep_images(r, img, 1);
  if (c == NULL) {
    rep_verdict(r, 1, DRUMCA_VERDICT_NOT_MEASURED, "The fig1 run failed.");
    return;
  }
  const char *head[] = {"quantity", "measured", "criterion"};
  rep_table_start(r, head, 3);
  rep_row(r, "radial_index at t = %ld|%.3f|>= %.2f", c->c1_t,
          c->c1_radial_index, DRUMCA_CRIT_RADIAL_MIN);
  char phi[512] = "";
  size_t u = 0;
  for (int x = 0; x < c->nx && u < sizeof phi; x++)
    u += (size_t)snprintf(phi + u, sizeof phi - u, "%s%.2f", x ? " " : "",
                          c->slab_phi[x]);
  rep_row(r, "B fraction phi(x) per x slab, t = %ld|%s|", c->c1_snapshot, phi);
  rep_row(r, "B-richest middle slab x = %d|%.3f|", c->sandwich.x_mid,
          c->sandwich.phi_mid);
  rep_row(r,
          "mean of occupied outer slabs, high side / low side|%.3f / "
          "%.3f|(NaN: no occupied slab)",
          c->sandwich.phi_high, c->sandwich.phi_low);
  rep_row(r,
          "sandwich margin (middle minus each side)|%.3f|>= %.2f on both "
          "sides",
          c->sandwich.margin, DRUMCA_CRIT_SANDWICH_MIN);
  rep_row(r, "sandwich at the last snapshot t = %ld|margin %.3f (%s)|",
          c->last_snapshot, c->sandwich_last.margin,
          yn(c->sandwich_last.holds));
  rep_table_end(r);
  char why[256];
  snprintf(why, sizeof why, "Radial index %s the threshold; the sandwich %s.",
           c->c1_radial_index >= DRUMCA_CRIT_RADIAL_MIN ? "meets" : "misses",
           c->sandwich.holds ? "holds on both sides"
           : isnan(c->sandwich.margin)
               ? "cannot hold: an outer side has no occupied slab"
               : "does not hold");
  rep_verdict(r, 1, c->c1, why);
}

static void claim2(report *r, repro *R) {
  const repro_scenario *s = find(R, SC_FIG1);
  const drumca_criteria *c = crit_of(s);
  rep_heading(r, 2,
              "Claim 2: axial bands by about 1000 steps, coarser by "
              "10^4 (Fig. 1b, c)");
  rep_quote(r, "(b) t = 1000, the A and B particles are axially segregated. "
               "(c) t = 10000, after long time evolution, the above narrow "
               "band merged and coarsened bands appeared.");
  char a[96], b[96];
  snprintf(a, sizeof a, "fig1/figures/fig1_core_%ld.png", R->mode->t_early);
  snprintf(b, sizeof b, "fig1/figures/fig1_core_%ld.png", R->mode->steps);
  const char *img[] = {a, b, "fig1/figures/spacetime.png",
                       "fig1/figures/bands.png"};
  rep_images(r, img, 4);
  if (c == NULL) {
    rep_verdict(r, 2, DRUMCA_VERDICT_NOT_MEASURED, "The fig1 run failed.");
    return;
  }
  const char *head[] = {"t",
                        "axial_index",
                        "clean fraction",
                        "n_bands",
                        "complete (clean >= 0.5)",
                        "undulations (>= 0.02)"};
  rep_table_start(r, head, 6);
  const drumca_banding *bb[2] = {&c->early, &c->late};
  for (int i = 0; i < 2; i++)
    rep_row(r, "%ld|%.4f|%.3f|%d|%s|%s", bb[i]->t, bb[i]->axial_index,
            bb[i]->clean_fraction, bb[i]->n_bands, yn(bb[i]->complete),
            yn(bb[i]->undulations));
  rep_table_end(r);
  rep_verdict(r, 2, c->c2,
              "Reproduced needs undulations at the first time, complete "
              "banding at the second and fewer bands; partly: undulations "
              "without complete, coarsening banding.");
}

static void claim3(report *r, repro *R) {
  const drumca_criteria *c1 = crit_of(find(R, SC_FIG1));
  const drumca_criteria *cd = crit_of(find(R, SC_FIG1D));
  rep_heading(r, 2,
              "Claim 3: with fbb = 0.7 the undulations do not reach "
              "the front wall (Fig. 1d)");
  rep_quote(r, "We have observed undulations of the radial core. If the "
               "f_BB is smaller, these undulations do not reach the front "
               "wall x = 0. [...] These undulations in the core develop "
               "into bands that reach the front x = 0 wall [Fig. 1(c)].");
  char a[96], b[96], d[96];
  snprintf(a, sizeof a, "fig1/figures/fig1_front_%ld.png", R->mode->steps);
  snprintf(b, sizeof b, "fig1d/figures/fig1_front_%ld.png", R->mode->steps);
  snprintf(d, sizeof d, "fig1d/figures/fig1_core_%ld.png", R->mode->steps);
  const char *img[] = {a, b, d};
  rep_images(r, img, 3);
  if (c1 == NULL || cd == NULL) {
    rep_verdict(r, 3, DRUMCA_VERDICT_NOT_MEASURED,
                "The fig1 or fig1d run failed.");
    return;
  }
  const char *head[] = {"run", "band fraction, face x = 0",
                        "band fraction, face x = nx-1", "axial_index (end)",
                        "criterion"};
  rep_table_start(r, head, 5);
  rep_row(r, "fbb = 1.0 (fig1), t = %ld|%.3f|%.3f|%.4f|front >= %.2f",
          c1->last_snapshot, c1->front_band_fraction,
          c1->low_face_band_fraction, c1->axial_end, DRUMCA_CRIT_FRONT_REACH);
  rep_row(r,
          "fbb = 0.7 (fig1d), t = %ld|%.3f|%.3f|%.4f|front < %.2f and axial "
          ">= %.2f",
          cd->last_snapshot, cd->front_band_fraction,
          cd->low_face_band_fraction, cd->axial_end,
          DRUMCA_CRIT_FRONT_NOREACH, DRUMCA_CRIT_UNDULATION_MIN);
  rep_table_end(r);
  /* Which face is the paper's "front wall x = 0" is open (docs/model.md):
   * the same criterion on the other face, beside the verdict. */
  rep_para(r,
           "On the face x = nx-1 (the paper's x = 0 if its downhill is -x) "
           "the same criterion gives: %s.",
           drumca_verdict_name(drumca_crit_front_verdict(
               c1->low_face_band_fraction, cd->low_face_band_fraction,
               cd->axial_end)));
  rep_verdict(r, 3,
              drumca_crit_front_verdict(c1->front_band_fraction,
                                        cd->front_band_fraction, cd->axial_end),
              "Reproduced when all three conditions hold, partly when two "
              "do. A face that is still a mixture exceeds a B fraction of "
              "0.5 in roughly 40% of the slices by chance, so the front "
              "counts mean what the claim says only once the core has "
              "formed (claim 1).");
}

static void claim4(report *r, repro *R) {
  const repro_scenario *ss = find(R, SC_SLOW);
  const drumca_criteria *c1 = crit_of(find(R, SC_FIG1));
  const drumca_criteria *cs = crit_of(ss);
  rep_heading(r, 2,
              "Claim 4: the S-shaped profile, upper plateau wider; "
              "slower rotation straightens it (Fig. 3)");
  rep_quote(r, "The S-shaped profile is clearly shown, but the plateau of "
               "the higher part (y ~ 1) is wider than that of the lower part "
               "(y ~ 10). [...] For smaller rotational speeds, the profile "
               "of the slope is a straight line.");
  const char *img[] = {"fig1/figures/fig3_profile.png",
                       "fig3_slow/figures/fig3_profile.png"};
  rep_images(r, img, 2);
  if (c1 == NULL || cs == NULL || !c1->c4_measured || !cs->c4_measured) {
    rep_verdict(r, 4, DRUMCA_VERDICT_NOT_MEASURED,
                "The fig1 or fig3_slow profile is missing.");
    return;
  }
  const char *head[] = {"run",
                        "steepest step at x",
                        "bend (steepest / ends)",
                        "S-shape",
                        "slope centroid - middle (cells)",
                        "upper plateau wider",
                        "straightness"};
  rep_table_start(r, head, 7);
  const drumca_criteria *cc[2] = {c1, cs};
  for (int i = 0; i < 2; i++) {
    const drumca_profile_shape *p = &cc[i]->shape;
    rep_row(r, "r = %ld|%.1f|%.2f|%s|%+.3f|%s|%.3f", cc[i]->r,
            p->steepest + 0.5, p->bend, yn(p->s_shape), p->slope_offset,
            yn(p->upper_wider), p->straightness);
  }
  rep_table_end(r);
  char why[512];
  snprintf(why, sizeof why,
           "Reproduced when the r = 30 profile is S-shaped (its steepest "
           "step inside, at least %.0fx the mean of the end steps), its "
           "upper plateau wider (the steps' centroid at least %.2f cells "
           "past the middle) and the slower run's bend at least %.0f%% "
           "smaller; partly when one or two hold. Bend %.2f at r = %ld "
           "against %.2f at r = %ld (%+.1f%%).",
           DRUMCA_CRIT_BEND_MIN, DRUMCA_CRIT_OFFSET_MIN,
           100 * DRUMCA_CRIT_STRAIGHTEN_MIN, cs->shape.bend, cs->r,
           c1->shape.bend, c1->r, 100 * (cs->shape.bend / c1->shape.bend - 1));
  rep_verdict(r, 4, drumca_crit_shape_verdict(&c1->shape, &cs->shape), why);
}

static void claim5(report *r, repro *R) {
  const drumca_criteria *c = crit_of(find(R, SC_FIG4));
  rep_heading(r, 2,
              "Claim 5: asymmetric gradient; the B flux follows it, "
              "the A flux does not (Fig. 4)");
  rep_quote(r, "Figure 4(a) clearly shows that the y component of the "
               "gradient of the higher part (y < N_y/2) is not symmetric with "
               "that of the lower part (y > N_y/2). [...] The flux of the B "
               "particle is almost proportional to the gradient of the "
               "surface profile; however, the flux of the A particle does "
               "not follow the gradient [Fig. 4(b)].");
  rep_para(r, "The paper's y is drumca's x (across the drum); its higher "
              "part y < N_y/2 is drumca's high side x < nx/2.");
  const char *img[] = {
      "fig4/figures/fig4_grad.png", "fig4/figures/fig4_flux_a.png",
      "fig4/figures/fig4_flux_b.png", "fig4/figures/fig3_profile.png"};
  rep_images(r, img, 4);
  if (c == NULL || !c->c5_measured) {
    rep_verdict(r, 5, DRUMCA_VERDICT_NOT_MEASURED,
                "The fig4 run or its averaged maps are missing.");
    return;
  }
  const char *head[] = {"quantity", "measured", "criterion"};
  rep_table_start(r, head, 3);
  rep_row(r, "mean -dh/dx, high side / low side|%.3f / %.3f|",
          c->fig4.grad_high, c->fig4.grad_low);
  rep_row(r, "asymmetry (high / low)|%.3f|differs from 1 by >= %.0f%%",
          c->fig4.asymmetry, 100 * DRUMCA_CRIT_ASYMMETRY_MIN);
  rep_row(r, "corr(flux_B axial, -dh/dy)|%.3f|>= %.1f", c->fig4.corr_b,
          DRUMCA_CRIT_CORR_B_MIN);
  rep_row(r, "corr(flux_A axial, -dh/dy)|%.3f|corr_B - corr_A >= %.1f",
          c->fig4.corr_a, DRUMCA_CRIT_CORR_GAP_MIN);
  rep_row(r, "occupied columns used|%ld|mean height >= 1", c->fig4.n_columns);
  rep_table_end(r);
  rep_verdict(r, 5, c->c5,
              "Reproduced when both the asymmetry and the flux alignment "
              "hold, partly when one does.");
}

static void claim6(report *r, repro *R) {
  const drumca_criteria *c = crit_of(find(R, SC_FIG5));
  rep_heading(r, 2, "Claim 6: coarsening, k*(t) decreases (Fig. 5)");
  rep_quote(r, "After calculating the power spectrum of rho(x), we can "
               "determine the characteristic wave number which takes a "
               "maxima of the power spectrum. The characteristic wave number "
               "decreased with time, indicating the coarsening process of "
               "the band pattern.");
  const char *img[] = {
      "fig5/figures/fig5_rho.png", "fig5/figures/fig5_spectrum.png",
      "fig5/figures/fig5_kstar.png", "fig5/figures/spacetime.png"};
  rep_images(r, img, 4);
  if (c == NULL) {
    rep_verdict(r, 6, DRUMCA_VERDICT_NOT_MEASURED, "The fig5 run failed.");
    return;
  }
  const drumca_coarsening *k = &c->coarsening;
  const char *head[] = {"samples", "mean k*", "wavelength 2 pi / k* (cells)"};
  rep_table_start(r, head, 3);
  rep_row(r, "t = %ld..%ld (nearest t1 = %ld)|%.4f|%.1f", k->t_early_lo,
          k->t_early_hi, k->t1, k->k_early, k->wl_early);
  rep_row(r, "t = %ld..%ld (the last)|%.4f|%.1f", k->t_late_lo, k->t_late_hi,
          k->k_late, k->wl_late);
  rep_table_end(r);
  char why[384];
  snprintf(why, sizeof why,
           "k* fell by %.0f%% (reproduced: >= %.0f%%; partly: any fall). For "
           "context: the axial index at the end is %.4f (C2's undulation "
           "threshold %.2f): the pattern whose k* is measured is %s.",
           100 * k->fall, 100 * DRUMCA_CRIT_COARSEN_MIN, c->axial_end,
           DRUMCA_CRIT_UNDULATION_MIN,
           c->axial_end >= DRUMCA_CRIT_UNDULATION_MIN
               ? "undulations in C2's sense (not necessarily complete bands)"
               : "a modulation below C2's undulation threshold, not bands");
  rep_verdict(r, 6, c->c6, why);
}

static void claim7(report *r, repro *R) {
  rep_heading(r, 2, "Claim 7: regimes in fab and fbb");
  rep_quote(r, "Furthermore, the axial segregation slows down and the "
               "wavelength of the undulation increases with decreasing f_BB "
               "while 0.5 < f_BB < 0.7. When f_AB increases to f_BB = 1.0, "
               "the axial segregation is also weakened and, if f_AB > f_BB, "
               "no radial and axial segregations are observed. While 0.2 < "
               "f_AB < 0.8, f_AA = 0.4, and f_BB = 1.0, complete axial "
               "segregation is observed.");
  drumca_regime_point fab[MAX_SCENARIOS], fbb[MAX_SCENARIOS];
  size_t nfab = 0, nfbb = 0;
  const char *head[] = {"run",         "fab",
                        "fbb",         "radial_index",
                        "axial_index", "clean fraction",
                        "n_bands",     "wavelength (cells)"};
  rep_para(r,
           "All at the end of the run (t = %ld); the wavelength is 2 pi "
           "over the mean k* of the last 5 samples.",
           R->mode->steps);
  rep_table_start(r, head, 8);
  for (int i = 0; i < R->n; i++) {
    const repro_scenario *s = &R->sc[i];
    if (!s->in_fab_sweep && !s->in_fbb_sweep)
      continue;
    const drumca_criteria *c = crit_of(s);
    if (c == NULL) {
      rep_row(r, "%s|%g|%g|failed||||", s->name, s->fab, s->fbb);
      continue;
    }
    const drumca_regime_point p = drumca_criteria_regime_point(c);
    if (s->in_fab_sweep)
      fab[nfab++] = p;
    if (s->in_fbb_sweep)
      fbb[nfbb++] = p;
    rep_row(r, "%s|%g|%g|%.3f|%.4f|%.3f|%d|%.1f", s->name, s->fab, s->fbb,
            c->radial_end, c->axial_end, c->clean_end, c->n_bands_end,
            p.wavelength);
  }
  rep_table_end(r);
  const drumca_regimes g = drumca_crit_regimes(fab, nfab, fbb, nfbb);
  const char *h2[] = {"part", "measured", "criterion", "verdict"};
  rep_table_start(r, h2, 4);
  rep_row(r,
          "no segregation when fab > fbb|%d of %d runs|radial < %.2f and "
          "axial < %.2f|%s",
          g.n_none_ok, g.n_none, DRUMCA_CRIT_NONE_RADIAL_MAX,
          DRUMCA_CRIT_NONE_AXIAL_MAX, drumca_verdict_name(g.none));
  rep_row(r,
          "complete banding for 0.2 < fab < 0.8|%d of %d runs|clean "
          "fraction >= %.1f|%s",
          g.n_complete_ok, g.n_complete, DRUMCA_CRIT_COMPLETE_MIN,
          drumca_verdict_name(g.complete));
  rep_row(r,
          "slower as fbb falls in 0.5..0.7 (%d runs)|every run with "
          "undulations %s; monotone %s, ends %s|axial_index >= %.2f at "
          "every fbb, rising with fbb|%s (with the next row)",
          g.n_fbb, yn(g.fbb_banded), yn(g.slower_monotone),
          yn(g.slower_ends), DRUMCA_CRIT_UNDULATION_MIN,
          drumca_verdict_name(g.fbb_trend));
  rep_row(r,
          "longer wavelength as fbb falls|monotone %s, ends %s|wavelength "
          "falls as fbb rises|%s",
          yn(g.longer_monotone), yn(g.longer_ends),
          drumca_verdict_name(g.fbb_trend));
  rep_table_end(r);
  rep_verdict(r, 7, g.overall,
              "Reproduced when every part is; partly when some part is "
              "reproduced or partly. The fbb trend is read only where every "
              "run has undulations: below that, the axial index is a random "
              "mixture's and there is no wavelength to compare.");
}

static void rep_runs(report *r, const repro *R) {
  rep_heading(r, 2, "The runs");
  const char *head[] = {"scenario", "what", "command line",
                        "exit (run, "
                        "plot)",
                        "run seconds"};
  rep_table_start(r, head, 5);
  for (int i = 0; i < R->n; i++) {
    const repro_scenario *s = &R->sc[i];
    argv_buf a = {.used = 0, .argc = 0};
    run_args(R, s, &a);
    char line[1024] = "";
    size_t u = 0;
    for (int k = 1; k < a.argc && u < sizeof line; k++)
      u += (size_t)snprintf(line + u, sizeof line - u, "%s%s", k > 1 ? " " : "",
                            a.argv[k]);
    rep_row(r, "%s|%s|drumca %s|%d, %d|%.1f", s->name, s->what, line,
            s->run_code, s->plot_code, run_seconds(R, s));
  }
  rep_table_end(r);
  rep_para(r, "Each run's log (its command lines and output) is in "
              "logs/<scenario>.log, its measured criteria in "
              "criteria/<scenario>.json (the output of drumca criteria "
              "--json).");
}

static int write_report(repro *R, double seconds) {
  char md_path[REPRO_PATH], html_path[REPRO_PATH], tmp_md[REPRO_PATH],
      tmp_html[REPRO_PATH];
  snprintf(md_path, sizeof md_path, "%s/report.md", R->out);
  snprintf(html_path, sizeof html_path, "%s/report.html", R->out);
  snprintf(tmp_md, sizeof tmp_md, "%s/report.md.tmp", R->out);
  snprintf(tmp_html, sizeof tmp_html, "%s/report.html.tmp", R->out);
  report r = {fopen(tmp_md, "w"), fopen(tmp_html, "w"), R->out};
  if (r.md == NULL || r.html == NULL) {
    cli_error("cannot write the report in '%s': %s", R->out, strerror(errno));
    if (r.md != NULL)
      fclose(r.md);
    if (r.html != NULL)
      fclose(r.html);
    return CLI_EXIT_FAILURE;
  }
  fputs("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">\n"
        "<title>drumca: reproduction of Yanagita, PRL 82, 3488 (1999)</title>\n"
        "<style>body{font-family:sans-serif;max-width:1200px;margin:auto;"
        "padding:1em}img{max-width:48%;margin:2px;border:1px solid #ccc}"
        "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid "
        "#bbb;padding:2px 6px;font-size:90%}blockquote{font-style:italic;"
        "border-left:3px solid #999;margin-left:0;padding-left:1em}"
        ".verdict{padding:4px}.ok{background:#dfd}.partly{background:#ffd}"
        ".no{background:#fdd}</style></head><body>\n",
        r.html);
  fprintf(r.md, "# drumca: reproduction of Yanagita, PRL 82, 3488 (1999)\n");
  fputs("<h1>drumca: reproduction of Yanagita, PRL 82, 3488 (1999)</h1>\n",
        r.html);
  rep_para(&r,
           "Written by drumca reproduce in %s mode%s in %.0f s. Each claim of "
           "the paper (docs/model.md, \"The paper's claims\") is measured "
           "by the criteria of docs/criteria.md, whose thresholds decide the "
           "verdict. drumca's x runs across the drum (downhill towards +x), "
           "y along the axis; the paper swaps the two names from its Fig. 3 "
           "on.",
           R->mode->name,
           R->report_only ? " (--report-only: the runs measured again)" : "",
           seconds);
  rep_reading(&r, R);

  /* The summary first, from the same calls the claim sections make. */
  const drumca_criteria *c1 = crit_of(find(R, SC_FIG1));
  const drumca_criteria *cd = crit_of(find(R, SC_FIG1D));
  const drumca_criteria *cs = crit_of(find(R, SC_SLOW));
  const drumca_criteria *c4 = crit_of(find(R, SC_FIG4));
  const drumca_criteria *c5 = crit_of(find(R, SC_FIG5));
  drumca_regime_point fab[MAX_SCENARIOS], fbb[MAX_SCENARIOS];
  size_t nfab = 0, nfbb = 0;
  for (int i = 0; i < R->n; i++) {
    const drumca_criteria *c = crit_of(&R->sc[i]);
    if (c == NULL)
      continue;
    if (R->sc[i].in_fab_sweep)
      fab[nfab++] = drumca_criteria_regime_point(c);
    if (R->sc[i].in_fbb_sweep)
      fbb[nfbb++] = drumca_criteria_regime_point(c);
  }
  const drumca_verdict v[7] = {
      c1 ? c1->c1 : DRUMCA_VERDICT_NOT_MEASURED,
      c1 ? c1->c2 : DRUMCA_VERDICT_NOT_MEASURED,
      c1 && cd
          ? drumca_crit_front_verdict(c1->front_band_fraction,
                                      cd->front_band_fraction, cd->axial_end)
          : DRUMCA_VERDICT_NOT_MEASURED,
      c1 && cs && c1->c4_measured && cs->c4_measured
          ? drumca_crit_shape_verdict(&c1->shape, &cs->shape)
          : DRUMCA_VERDICT_NOT_MEASURED,
      c4 ? c4->c5 : DRUMCA_VERDICT_NOT_MEASURED,
      c5 ? c5->c6 : DRUMCA_VERDICT_NOT_MEASURED,
      drumca_crit_regimes(fab, nfab, fbb, nfbb).overall};
  static const char *const names[7] = {
      "radial segregation by t = 100 (Fig. 1a)",
      "axial bands by 1000, coarser by 10^4 (Fig. 1b, c)",
      "fbb = 0.7: undulations do not reach the front wall (Fig. 1d)",
      "S-shaped profile, upper plateau wider; straightens (Fig. 3)",
      "asymmetric gradient, B flux follows it, A does not (Fig. 4)",
      "coarsening: k* decreases (Fig. 5)",
      "regimes in fab and fbb"};
  rep_heading(&r, 2, "Summary");
  const char *head[] = {"claim", "", "verdict"};
  rep_table_start(&r, head, 3);
  for (int i = 0; i < 7; i++)
    rep_row(&r, "%d|%s|%s", i + 1, names[i], drumca_verdict_name(v[i]));
  rep_table_end(&r);

  claim1(&r, R);
  claim2(&r, R);
  claim3(&r, R);
  claim4(&r, R);
  claim5(&r, R);
  claim6(&r, R);
  claim7(&r, R);
  rep_runs(&r, R);
  fputs("</body></html>\n", r.html);
  const bool bad_md = ferror(r.md) != 0, bad_html = ferror(r.html) != 0;
  const int e1 = fclose(r.md), e2 = fclose(r.html);
  if (bad_md || bad_html || e1 != 0 || e2 != 0 ||
      rename(tmp_md, md_path) != 0 || rename(tmp_html, html_path) != 0) {
    cli_error("cannot write the report in '%s': %s", R->out, strerror(errno));
    return CLI_EXIT_FAILURE;
  }
  return CLI_EXIT_OK;
}

/* ----------------------------------------------------------------- main -- */

static int reproduce(repro *R, int argc, char **argv);

int cli_reproduce(int argc, char **argv) {
  repro *R = calloc(1, sizeof *R);
  if (R == NULL) {
    cli_error("out of memory");
    return CLI_EXIT_FAILURE;
  }
  const int code = reproduce(R, argc, argv);
  free(R);
  return code;
}

static int reproduce(repro *R, int argc, char **argv) {
  R->mode = &MODE_FULL;
  R->threads = 2;
  snprintf(R->out, sizeof R->out, "drumca-reproduce");
  bool force = false;
  cli_seen seen = {0};
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    const bool known = strcmp(a, "--quick") == 0 || strcmp(a, "--tiny") == 0 ||
                       strcmp(a, "--report-only") == 0 ||
                       strcmp(a, "--force") == 0 || strcmp(a, "--out") == 0 ||
                       strcmp(a, "--threads") == 0;
    if (known && !cli_once(&seen, a))
      return CLI_EXIT_USAGE;
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      reproduce_usage(stdout);
      return CLI_EXIT_OK;
    } else if (strcmp(a, "--quick") == 0) {
      R->mode = &MODE_QUICK;
    } else if (strcmp(a, "--tiny") == 0) { /* undocumented: the test suite */
      R->mode = &MODE_TINY;
    } else if (strcmp(a, "--report-only") == 0) {
      R->report_only = true;
    } else if (strcmp(a, "--force") == 0) {
      force = true;
    } else if (strcmp(a, "--out") == 0 || strcmp(a, "--threads") == 0) {
      if (i + 1 >= argc || argv[i + 1][0] == '\0') {
        cli_error("option '%s' needs a value", a);
        return CLI_EXIT_USAGE;
      }
      const char *v = argv[++i];
      if (strcmp(a, "--out") == 0) {
        if (snprintf(R->out, sizeof R->out, "%s", v) >= (int)sizeof R->out) {
          cli_error("--out path too long");
          return CLI_EXIT_USAGE;
        }
      } else {
        long t = 0;
        drumca_error err;
        if (drumca_parse_integer("--threads", v, 1, 1024, &t, &err) !=
            DRUMCA_OK) {
          cli_error("%s", err.msg);
          return CLI_EXIT_USAGE;
        }
        R->threads = (int)t;
      }
    } else {
      cli_error("unknown %s '%s' (see 'drumca reproduce --help')",
                strncmp(a, "--", 2) == 0 ? "option" : "argument", a);
      return CLI_EXIT_USAGE;
    }
  }
  size_t len = strlen(R->out);
  while (len > 1 && R->out[len - 1] == '/')
    R->out[--len] = '\0';
  struct stat st;
  if (stat(R->out, &st) == 0 && !S_ISDIR(st.st_mode)) {
    cli_error("--out '%s' exists and is not a directory", R->out);
    return CLI_EXIT_USAGE;
  }
  if (!force && !R->report_only && !dir_empty(R->out)) {
    cli_error("--out '%s' is not empty; choose another directory or add "
              "--force to write into it",
              R->out);
    return CLI_EXIT_USAGE;
  }
  char sub[REPRO_PATH];
  snprintf(sub, sizeof sub, "%s/logs", R->out);
  const int e1 = cli_make_dirs(sub);
  snprintf(sub, sizeof sub, "%s/criteria", R->out);
  if (e1 != 0 || cli_make_dirs(sub) != 0) {
    cli_error("cannot create --out '%s': %s", R->out, strerror(errno));
    return CLI_EXIT_FAILURE;
  }
  build_scenarios(R);
  printf("reproduce: %d scenarios in %s mode into %s/\n", R->n, R->mode->name,
         R->out);
  const double t0 = cli_now();
  bool all_ran = true;
  for (int i = 0; i < R->n; i++) {
    do_scenario(R, i);
    all_ran &= (R->sc[i].run_code == CLI_EXIT_OK ||
                R->sc[i].run_code == CLI_EXIT_OVERFLOW) &&
               R->sc[i].plot_code == CLI_EXIT_OK && R->sc[i].measured;
  }
  const int code = write_report(R, cli_now() - t0);
  if (code != CLI_EXIT_OK)
    return code;
  printf("reproduce: report in %s/report.md and %s/report.html (%.0f s)\n",
         R->out, R->out, cli_now() - t0);
  if (!all_ran) {
    cli_error("some scenarios failed (see %s/logs/)", R->out);
    return CLI_EXIT_FAILURE;
  }
  return CLI_EXIT_OK;
}
