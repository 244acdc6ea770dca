/*
 * timeseries.c: the CSV outputs of a run, timeseries.csv and profile_h.csv
 * (see timeseries.h).
 *
 * Invariant: every number is printed so that it reads back exactly and so
 * that identical runs give identical bytes: doubles with %.17g, any NaN as
 * "nan" (printf's sign of a NaN is not meaningful and would otherwise
 * differ between runs that agree), integers as integers. timeseries.csv is
 * flushed after each row so a killed run keeps every row it wrote;
 * profile_h.csv appears at its path only complete (PATH.tmp, fsync,
 * rename: atomic_file.h).
 */
#define _POSIX_C_SOURCE 200809L

#include "drumca/timeseries.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "atomic_file.h"
#include "out_file.h"

const char drumca_timeseries_header[] =
    "t,accepted,surface_b_fraction,radial_index,axial_index,k_star,n_bands,"
    "mean_h_high,mean_h_low,h_max";

/* Room for %.17g of any double ("-1.2345678901234567e-308"). */
enum { NUM_LEN = 32 };

static const char *fmt_double(char buf[NUM_LEN], double v) {
  if (isnan(v))
    return "nan";
  snprintf(buf, NUM_LEN, "%.17g", v);
  return buf;
}

drumca_status drumca_timeseries_open(drumca_timeseries *ts, const char *path,
                                     drumca_error *err) {
  if (ts == NULL || path == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "timeseries: no path given");
  ts->f = NULL;
  const size_t n = strlen(path);
  if (n >= sizeof ts->path)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "timeseries: path longer than %zu bytes: %.200s...",
                       sizeof ts->path - 1, path);
  memcpy(ts->path, path, n + 1);
  FILE *f;
  /* Not through a link (out_file.h): the stream is written in place. */
  const drumca_status st = drumca_out_open(path, DRUMCA_OUT_TRUNC, &f, err);
  if (st != DRUMCA_OK)
    return st;
  if (fprintf(f, "%s\n", drumca_timeseries_header) < 0 || fflush(f) != 0) {
    const int e = errno;
    fclose(f);
    return drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", path,
                       strerror(e));
  }
  ts->f = f;
  return DRUMCA_OK;
}

drumca_status drumca_timeseries_append(drumca_timeseries *ts,
                                       const drumca_sample *s,
                                       drumca_error *err) {
  if (ts == NULL || ts->f == NULL || s == NULL)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "timeseries: append to a series that is not open");
  char a[NUM_LEN], b[NUM_LEN], c[NUM_LEN], d[NUM_LEN], e[NUM_LEN], g[NUM_LEN];
  if (fprintf(ts->f, "%ld,%" PRIu64 ",%s,%s,%s,%s,%d,%s,%s,%d\n", s->t,
              s->accepted, fmt_double(a, s->surface_b_fraction),
              fmt_double(b, s->radial_index), fmt_double(c, s->axial_index),
              fmt_double(d, s->k_star), s->n_bands,
              fmt_double(e, s->mean_h_high), fmt_double(g, s->mean_h_low),
              s->h_max) < 0 ||
      fflush(ts->f) != 0)
    return drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", ts->path,
                       strerror(errno));
  return DRUMCA_OK;
}

drumca_status drumca_timeseries_close(drumca_timeseries *ts,
                                      drumca_error *err) {
  if (ts == NULL || ts->f == NULL)
    return DRUMCA_OK;
  drumca_status st = DRUMCA_OK;
  if (fflush(ts->f) != 0 || fsync(fileno(ts->f)) != 0)
    st = drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", ts->path,
                     strerror(errno));
  if (fclose(ts->f) != 0 && st == DRUMCA_OK)
    st = drumca_fail(err, DRUMCA_EIO, "cannot close %s: %s", ts->path,
                     strerror(errno));
  ts->f = NULL;
  return st;
}

drumca_status drumca_profile_write(const char *path, const double *h_mean,
                                   int nx, drumca_error *err) {
  if (path == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "profile: no path given");
  if (nx < 0 || (nx > 0 && h_mean == NULL))
    return drumca_fail(err, DRUMCA_EINVAL, "profile %s: no data (nx = %d)",
                       path, nx);
  drumca_atomic_file af;
  drumca_status st = drumca_atomic_open(&af, path, "w", err);
  if (st != DRUMCA_OK)
    return st;
  int ok = fputs("x,h_mean\n", af.f) >= 0;
  for (int x = 0; ok && x < nx; x++) {
    char buf[NUM_LEN];
    ok = fprintf(af.f, "%d,%s\n", x, fmt_double(buf, h_mean[x])) >= 0;
  }
  if (!ok) {
    st = drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", af.tmp,
                     strerror(errno));
    drumca_atomic_abort(&af);
    return st;
  }
  return drumca_atomic_commit(&af, err);
}
