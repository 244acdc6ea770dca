/*
 * table.h (private to drumca's libraries): a CSV file of numbers keyed by
 * column name (timeseries.csv, profile_h.csv), read whole; for the reader of
 * a run directory (rundir_read.h) and the sweep's summary.
 *
 * Invariant: a table that was read holds ncols x nrows finite-or-not
 * doubles and ncols distinct, non-empty names.
 */
#ifndef DRUMCA_IO_TABLE_H
#define DRUMCA_IO_TABLE_H

#include <stddef.h>

#include "drumca/status.h"

/* A CSV file of numbers with a header line of column names. Every field is
 * parsed as a double (strtod: "nan" and "inf" are accepted); values are kept
 * column by column, data[c * nrows + r]. */
typedef struct drumca_table {
  size_t ncols, nrows;
  char **names; /* ncols column names, as in the header */
  double *data; /* ncols * nrows values */
} drumca_table;

/* Reads path into *t (which the caller frees with drumca_table_free, also
 * after a failure). DRUMCA_EIO if the file cannot be read; DRUMCA_EFORMAT
 * naming the line for an empty file, an empty or repeated column name, a row
 * with the wrong number of fields, or a field that is not a number. Blank
 * lines, a trailing newline and CRLF line ends are accepted. */
drumca_status drumca_table_read_csv(const char *path, drumca_table *t,
                                    drumca_error *err);

/* The nrows values of the column called name, or NULL if there is none. */
const double *drumca_table_column(const drumca_table *t, const char *name);

/* Frees what drumca_table_read_csv allocated and zeroes *t. NULL-safe. */
void drumca_table_free(drumca_table *t);

#endif
