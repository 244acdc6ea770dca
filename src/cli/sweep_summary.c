/*
 * sweep_summary.c: what `drumca sweep` writes once its jobs are done:
 * OUT/summary.csv (one row per job: its varied values, status and the last
 * sample of its timeseries.csv), OUT/summary_mean.csv (the mean over the
 * seeds of each parameter set) and the phase diagram OUT/phase.png (mean
 * radial and axial index over the fab x fbb grid; one figure per value of
 * any other varied parameter, since averaging over, say, two readings of
 * the paper would mix unlike things).
 *
 * Invariant: everything written is a function of the job directories'
 * run.json status and timeseries.csv alone, in the spec's job order, so an
 * unchanged sweep rewrites the same bytes; each file appears whole, through
 * a temporary file and a rename.
 */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "io/atomic_file.h"
#include "io/text_file.h"
#include "plot/plot.h"
#include "sweep.h"

cJSON *sweep_read_json(const char *path) {
  cJSON *j = NULL;
  drumca_error ignored;
  return drumca_read_json_file(path, &j, &ignored) == DRUMCA_OK ? j : NULL;
}

/* ------------------------------------------------------------ results -- */

typedef struct job_result {
  char status[24]; /* run.json's status, or "not-run" */
  double t, radial, axial, n_bands, k_star, surface_b; /* NaN: no sample */
} job_result;

static void read_result(const sweep_spec *s, const sweep_job *j,
                        job_result *r) {
  char path[DRUMCA_PATH_MAX + SWEEP_NAME_MAX + 32];
  r->t = r->radial = r->axial = r->n_bands = r->k_star = r->surface_b = NAN;
  snprintf(r->status, sizeof r->status, "not-run");
  snprintf(path, sizeof path, "%s/%s/run.json", s->out, j->name);
  cJSON *info = sweep_read_json(path);
  const cJSON *status = cJSON_GetObjectItemCaseSensitive(info, "status");
  if (cJSON_IsString(status)) {
    /* A word for a CSV field, whatever the file says. */
    size_t k = 0;
    for (const char *c = status->valuestring; *c && k + 1 < sizeof r->status;
         c++)
      if ((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || *c == '-')
        r->status[k++] = *c;
    r->status[k] = '\0';
  }
  cJSON_Delete(info);
  snprintf(path, sizeof path, "%s/%s/timeseries.csv", s->out, j->name);
  drumca_table t;
  drumca_error err;
  memset(&t, 0, sizeof t);
  if (drumca_table_read_csv(path, &t, &err) == DRUMCA_OK && t.nrows > 0) {
    const size_t last = t.nrows - 1;
    static const char *const cols[6] = {"t",           "radial_index",
                                        "axial_index", "n_bands",
                                        "k_star",      "surface_b_fraction"};
    double *out[6] = {&r->t,       &r->radial, &r->axial,
                      &r->n_bands, &r->k_star, &r->surface_b};
    for (int c = 0; c < 6; c++) {
      const double *col = drumca_table_column(&t, cols[c]);
      if (col != NULL)
        *out[c] = col[last];
    }
  }
  drumca_table_free(&t);
}

static bool completed(const job_result *r) {
  return strcmp(r->status, "completed") == 0 && isfinite(r->radial);
}

/* -------------------------------------------------------------- files -- */

static void put_num(FILE *f, double v, bool integer) {
  if (!isfinite(v))
    fputs("nan", f);
  else if (integer)
    fprintf(f, "%.0f", v);
  else
    fprintf(f, "%.6g", v);
}

/* Replaces OUT/name with the len bytes of text, through OUT/name.tmp
 * (atomic_file.h: a failed write, fsync or rename is reported and leaves
 * the old OUT/name). */
static int write_whole(const sweep_spec *s, const char *name, const char *text,
                       size_t len) {
  char path[DRUMCA_PATH_MAX + 64];
  snprintf(path, sizeof path, "%s/%s", s->out, name);
  drumca_error err;
  drumca_atomic_file af;
  drumca_status st = drumca_atomic_open(&af, path, "wb", &err);
  if (st == DRUMCA_OK && fwrite(text, 1, len, af.f) != len) {
    st = drumca_fail(&err, DRUMCA_EIO, "cannot write %s: %s", af.tmp,
                     strerror(errno));
    drumca_atomic_abort(&af);
  } else if (st == DRUMCA_OK) {
    st = drumca_atomic_commit(&af, &err);
  }
  if (st != DRUMCA_OK) {
    cli_error("%s", err.msg);
    return CLI_EXIT_FAILURE;
  }
  return -1;
}

/* The columns that say which job (or group) a row is: the run, the grid
 * values (but the seed's when skip_seed), and the seed when it is not on
 * the grid but varies by row (for the job rows). */
static void put_keys_header(FILE *f, const sweep_spec *s, bool skip_seed) {
  if (s->nruns > 0)
    fputs(",run", f);
  for (size_t a = 0; a < s->naxes; a++)
    if (!(skip_seed && (long)a == s->axis_seed))
      fprintf(f, ",%s", s->axes[a].key);
  if (!skip_seed && s->axis_seed < 0)
    fputs(",seed", f);
}

static void put_keys(FILE *f, const sweep_spec *s, const sweep_job *j,
                     bool skip_seed) {
  if (s->nruns > 0)
    fprintf(f, ",%s", s->runs[j->run].name);
  for (size_t a = 0; a < s->naxes; a++)
    if (!(skip_seed && (long)a == s->axis_seed))
      fprintf(f, ",%s", s->axes[a].values[j->pick[a]]);
  if (!skip_seed && s->axis_seed < 0)
    fprintf(f, ",%llu", (unsigned long long)j->seed);
}

static int write_jobs_csv(const sweep_spec *s, const job_result *res) {
  char *text = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&text, &len);
  if (f == NULL) {
    cli_error("out of memory writing the summary");
    return CLI_EXIT_FAILURE;
  }
  fputs("job", f);
  put_keys_header(f, s, false);
  fputs(",status,t,radial_index,axial_index,n_bands,k_star,"
        "surface_b_fraction\n",
        f);
  for (size_t i = 0; i < s->njobs; i++) {
    const job_result *r = &res[i];
    fputs(s->job[i].name, f);
    put_keys(f, s, &s->job[i], false);
    fprintf(f, ",%s,", r->status);
    put_num(f, r->t, true);
    fputc(',', f);
    put_num(f, r->radial, false);
    fputc(',', f);
    put_num(f, r->axial, false);
    fputc(',', f);
    put_num(f, r->n_bands, true);
    fputc(',', f);
    put_num(f, r->k_star, false);
    fputc(',', f);
    put_num(f, r->surface_b, false);
    fputc('\n', f);
  }
  fclose(f);
  const int code = write_whole(s, "summary.csv", text, len);
  free(text);
  return code;
}

/* ------------------------------------------------------------- groups -- */

typedef struct keyed {
  const char *key;
  size_t index; /* a job's, or (for the groups) a group's first job */
  size_t group;
} keyed;

static int compare_keyed(const void *a, const void *b) {
  const keyed *x = a, *y = b;
  const int c = strcmp(x->key, y->key);
  return c != 0 ? c : (x->index > y->index) - (x->index < y->index);
}

static int compare_index(const void *a, const void *b) {
  const keyed *x = a, *y = b;
  return (x->index > y->index) - (x->index < y->index);
}

/* Numbers the distinct j->group (figure: j->figure) strings in the order
 * they first appear: id[i] for job i, first[g] the first job of group g.
 * Returns the number of groups, 0 when out of memory. */
static size_t group_jobs(const sweep_spec *s, bool figure, size_t *id,
                         size_t *first) {
  const size_t n = s->njobs;
  keyed *k = malloc(n * sizeof *k);
  keyed *g = malloc(n * sizeof *g);
  if (k == NULL || g == NULL) {
    free(k);
    free(g);
    return 0;
  }
  for (size_t i = 0; i < n; i++) {
    k[i].key = figure ? s->job[i].figure : s->job[i].group;
    k[i].index = i;
  }
  /* Sorted by key and then index, each key's jobs are one run that starts
   * at its first job; the runs sorted by that job are the groups. */
  qsort(k, n, sizeof *k, compare_keyed);
  size_t groups = 0;
  for (size_t i = 0; i < n; i++) {
    if (i == 0 || strcmp(k[i].key, k[i - 1].key) != 0) {
      g[groups].key = k[i].key;
      g[groups].index = k[i].index;
      g[groups].group = groups;
      groups++;
    }
    k[i].group = groups - 1;
  }
  qsort(g, groups, sizeof *g, compare_index);
  size_t *rank = malloc(groups * sizeof *rank);
  const bool ok = rank != NULL;
  if (ok) {
    for (size_t r = 0; r < groups; r++) {
      rank[g[r].group] = r;
      first[r] = g[r].index;
    }
    for (size_t i = 0; i < n; i++)
      id[k[i].index] = rank[k[i].group];
  }
  free(rank);
  free(k);
  free(g);
  return ok ? groups : 0;
}

typedef struct mean_row {
  size_t jobs, done;
  double radial, axial, bands, kstar, surface;
  double radial_min, radial_max, axial_min, axial_max;
} mean_row;

static void add_to_row(mean_row *m, const job_result *r) {
  m->jobs++;
  if (!completed(r))
    return;
  if (m->done == 0) {
    m->radial_min = m->radial_max = r->radial;
    m->axial_min = m->axial_max = r->axial;
  }
  m->done++;
  m->radial += r->radial;
  m->axial += r->axial;
  m->bands += r->n_bands;
  m->kstar += r->k_star;
  m->surface += r->surface_b;
  m->radial_min = fmin(m->radial_min, r->radial);
  m->radial_max = fmax(m->radial_max, r->radial);
  m->axial_min = fmin(m->axial_min, r->axial);
  m->axial_max = fmax(m->axial_max, r->axial);
}

static void finish_row(mean_row *m) {
  const double n = (double)m->done;
  if (m->done == 0) {
    m->radial = m->axial = m->bands = m->kstar = m->surface = NAN;
    m->radial_min = m->radial_max = m->axial_min = m->axial_max = NAN;
    return;
  }
  m->radial /= n;
  m->axial /= n;
  m->bands /= n;
  m->kstar /= n;
  m->surface /= n;
}

static int write_means(const sweep_spec *s, const job_result *res) {
  size_t *id = malloc(s->njobs * sizeof *id);
  size_t *first = malloc(s->njobs * sizeof *first);
  mean_row *rows = calloc(s->njobs, sizeof *rows);
  size_t groups = 0;
  if (id != NULL && first != NULL && rows != NULL)
    groups = group_jobs(s, false, id, first);
  char *text = NULL;
  size_t len = 0;
  FILE *f = groups > 0 ? open_memstream(&text, &len) : NULL;
  if (f == NULL) {
    free(id);
    free(first);
    free(rows);
    cli_error("out of memory writing the summary");
    return CLI_EXIT_FAILURE;
  }
  for (size_t i = 0; i < s->njobs; i++)
    add_to_row(&rows[id[i]], &res[i]);
  fputs("group", f);
  put_keys_header(f, s, true);
  fputs(",jobs,completed,radial_index,radial_index_min,radial_index_max,"
        "axial_index,axial_index_min,axial_index_max,n_bands,k_star,"
        "surface_b_fraction\n",
        f);
  int width = 5;
  for (size_t g = 0; g < groups; g++) {
    const int w = (int)strlen(s->job[first[g]].group);
    width = w > width ? w : width;
  }
  printf("sweep: the mean over seeds (%s/summary_mean.csv):\n"
         "  %-*s  done  radial   axial  bands\n",
         s->out, width, "group");
  for (size_t g = 0; g < groups; g++) {
    mean_row *m = &rows[g];
    finish_row(m);
    const sweep_job *j = &s->job[first[g]];
    fputs(j->group, f);
    put_keys(f, s, j, true);
    fprintf(f, ",%zu,%zu", m->jobs, m->done);
    const double v[9] = {m->radial, m->radial_min, m->radial_max,
                         m->axial,  m->axial_min,  m->axial_max,
                         m->bands,  m->kstar,      m->surface};
    for (int c = 0; c < 9; c++) {
      fputc(',', f);
      put_num(f, v[c], false);
    }
    fputc('\n', f);
    printf("  %-*s %2zu/%-2zu %7.3f %7.4f %6.1f\n", width, j->group, m->done,
           m->jobs, m->radial, m->axial, m->bands);
  }
  fclose(f);
  const int code = write_whole(s, "summary_mean.csv", text, len);
  free(text);
  free(id);
  free(first);
  free(rows);
  return code;
}

/* -------------------------------------------------------------- phase -- */

static int compare_double(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The distinct values of v[0..n-1], sorted, into v; returns their count. */
static int distinct(double *v, size_t n) {
  qsort(v, n, sizeof *v, compare_double);
  size_t k = 0;
  for (size_t i = 0; i < n; i++)
    if (k == 0 || v[i] != v[k - 1])
      v[k++] = v[i];
  return (int)k;
}

static int index_of(const double *v, int n, double x) {
  for (int i = 0; i < n; i++)
    if (v[i] == x)
      return i;
  return -1;
}

/* One phase diagram: the jobs of figure group g. */
static int draw_one(const sweep_spec *s, const job_result *res,
                    const size_t *id, size_t g, const char *figure) {
  const size_t n = s->njobs;
  double *fab = malloc(n * sizeof *fab), *fbb = malloc(n * sizeof *fbb);
  double *cells = malloc(3 * n * sizeof *cells);
  size_t *count = calloc(n, sizeof *count);
  int code = -1;
  if (fab == NULL || fbb == NULL || cells == NULL || count == NULL) {
    cli_error("out of memory drawing the phase diagram");
    code = CLI_EXIT_FAILURE;
  }
  size_t m = 0, first = n;
  for (size_t i = 0; code < 0 && i < n; i++)
    if (id[i] == g) {
      first = first < i ? first : i;
      fab[m] = s->job[i].fab;
      fbb[m++] = s->job[i].fbb;
    }
  const int nfab = code < 0 ? distinct(fab, m) : 0;
  const int nfbb = code < 0 ? distinct(fbb, m) : 0;
  double *radial = cells, *axial = cells + n;
  for (size_t c = 0; code < 0 && c < (size_t)nfab * (size_t)nfbb; c++)
    radial[c] = axial[c] = 0.0;
  for (size_t i = 0; code < 0 && i < n; i++)
    if (id[i] == g && completed(&res[i])) {
      const int a = index_of(fab, nfab, s->job[i].fab);
      const int b = index_of(fbb, nfbb, s->job[i].fbb);
      const size_t c = (size_t)a * (size_t)nfbb + (size_t)b;
      radial[c] += res[i].radial;
      axial[c] += res[i].axial;
      count[c]++;
    }
  for (size_t c = 0; code < 0 && c < (size_t)nfab * (size_t)nfbb; c++) {
    radial[c] = count[c] > 0 ? radial[c] / (double)count[c] : NAN;
    axial[c] = count[c] > 0 ? axial[c] / (double)count[c] : NAN;
  }
  if (code < 0) {
    drumca_config cfg;
    drumca_error err;
    sweep_job_config(s, &s->job[first], &cfg, &err); /* validated */
    const drumca_params *p = &cfg.model;
    char title[160], sub[400], name[SWEEP_NAME_MAX + 16];
    snprintf(title, sizeof title, "Segregation over f#dAB#u × f#dBB#u%s%s",
             figure[0] != '\0' ? ": " : "", figure);
    snprintf(sub, sizeof sub,
             "%d×%d×%d, h#d0#u = %d, f#dAA#u = %g, r = %ld, λ = %g, %s "
             "friction side; at step %ld, each cell the mean over %s",
             p->nx, p->ny, p->nz, drumca_params_h0(p), p->faa, p->r, p->lambda,
             drumca_friction_side_name(p->friction_side), cfg.steps,
             s->axis_seed >= 0 ? "its seeds" : "its runs");
    snprintf(name, sizeof name, "phase%s%s.png", figure[0] != '\0' ? "_" : "",
             figure);
    const drumca_phase_map map = {nfab,  nfbb,   fab,   fbb, radial,
                                  axial, p->faa, title, sub};
    drumca_config_free(&cfg);
    if (drumca_plot_phase(&map, s->out, name, &err) != DRUMCA_OK) {
      cli_error("%s", err.msg);
      code = CLI_EXIT_FAILURE;
    } else {
      printf("sweep: wrote %s/%s\n", s->out, name);
    }
  }
  free(fab);
  free(fbb);
  free(cells);
  free(count);
  return code;
}

static int write_phase(const sweep_spec *s, const job_result *res) {
  if (s->axis_fab < 0 || s->axis_fbb < 0 || s->axes[s->axis_fab].n < 2 ||
      s->axes[s->axis_fbb].n < 2) {
    printf("sweep: no phase diagram: fab and fbb are not both [grid] keys "
           "with two values or more\n");
    return -1;
  }
  size_t *id = malloc(s->njobs * sizeof *id);
  size_t *first = malloc(s->njobs * sizeof *first);
  const size_t groups =
      id != NULL && first != NULL ? group_jobs(s, true, id, first) : 0;
  int code = groups > 0 ? -1 : CLI_EXIT_FAILURE;
  if (groups == 0)
    cli_error("out of memory drawing the phase diagram");
  if (groups > 1)
    printf("sweep: one phase diagram for each of the %zu sets of the other "
           "varied parameters\n",
           groups);
  for (size_t g = 0; code < 0 && g < groups; g++)
    code = draw_one(s, res, id, g, s->job[first[g]].figure);
  drumca_plot_shutdown();
  free(id);
  free(first);
  return code;
}

int sweep_write_summary(const sweep_spec *s) {
  job_result *res = calloc(s->njobs, sizeof *res);
  if (res == NULL) {
    cli_error("out of memory reading the jobs' results");
    return CLI_EXIT_FAILURE;
  }
  for (size_t i = 0; i < s->njobs; i++)
    read_result(s, &s->job[i], &res[i]);
  int code = write_jobs_csv(s, res);
  if (code < 0)
    code = write_means(s, res);
  if (code < 0)
    code = write_phase(s, res);
  free(res);
  fflush(stdout);
  return code;
}
