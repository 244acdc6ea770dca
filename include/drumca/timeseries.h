/*
 * timeseries.h: the CSV outputs of a run: timeseries.csv (one row per
 * sample, the fields of drumca_sample) and profile_h.csv (mean h per x).
 *
 * Numbers are printed with %.17g or as integers, so a CSV round-trips the
 * doubles exactly and identical runs give identical bytes.
 */
#ifndef DRUMCA_TIMESERIES_H
#define DRUMCA_TIMESERIES_H

#include <stdio.h>

#include "drumca/observe.h"
#include "drumca/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The header line of timeseries.csv (without newline): t, accepted,
 * surface_b_fraction, radial_index, axial_index, k_star, n_bands,
 * mean_h_high, mean_h_low, h_max. */
extern const char drumca_timeseries_header[];

typedef struct drumca_timeseries {
  FILE *f;
  char path[4096];
} drumca_timeseries;

/* Creates (truncating) path and writes the header. DRUMCA_EIO on failure,
 * a symbolic link at path (never followed) or a file that is not regular
 * included: nothing is changed then. */
drumca_status drumca_timeseries_open(drumca_timeseries *ts, const char *path,
                                     drumca_error *err);

/* Appends one row and flushes it to the OS, so a killed run keeps every row
 * written before. DRUMCA_EIO on failure. */
drumca_status drumca_timeseries_append(drumca_timeseries *ts,
                                       const drumca_sample *s,
                                       drumca_error *err);

/* fsyncs and closes. DRUMCA_EIO on failure. Safe on a closed series. */
drumca_status drumca_timeseries_close(drumca_timeseries *ts, drumca_error *err);

/* Writes profile_h.csv: a header "x,h_mean", then one row per x (NaN
 * printed as "nan" where no sample was averaged). Written to PATH.tmp,
 * fsynced and renamed. DRUMCA_EIO on failure. */
drumca_status drumca_profile_write(const char *path, const double *h_mean,
                                   int nx, drumca_error *err);

#ifdef __cplusplus
}
#endif

#endif
