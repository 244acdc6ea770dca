/*
 * table.c: a small CSV reader for drumca's own outputs (timeseries.csv,
 * profile_h.csv): a header of column names, then rows of numbers (see
 * table.h).
 *
 * Invariant: on success every row has exactly ncols fields, every field is a
 * whole number token that strtod consumed entirely, and the names are
 * non-empty and distinct, so a column looked up by name is the column meant.
 */
#define _POSIX_C_SOURCE 200809L
#include "io/table.h"

#include <errno.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/text_file.h"

/* Cuts the next line out of *cursor (in place), dropping a final '\r'.
 * NULL at the end of the text. */
static char *next_line(char **cursor) {
  char *s = *cursor;
  if (s == NULL || *s == '\0')
    return NULL;
  char *nl = strchr(s, '\n');
  if (nl != NULL) {
    *nl = '\0';
    *cursor = nl + 1;
  } else {
    *cursor = s + strlen(s);
  }
  const size_t len = strlen(s);
  if (len > 0 && s[len - 1] == '\r')
    s[len - 1] = '\0';
  return s;
}

static bool blank(const char *s) { return s[strspn(s, " \t")] == '\0'; }

static size_t count_fields(const char *s) {
  size_t n = 1;
  for (; *s; s++)
    n += *s == ',';
  return n;
}

/* Trims spaces and tabs around a field, in place. */
static char *trim(char *s) {
  s += strspn(s, " \t");
  size_t len = strlen(s);
  while (len > 0 && (s[len - 1] == ' ' || s[len - 1] == '\t'))
    s[--len] = '\0';
  return s;
}

void drumca_table_free(drumca_table *t) {
  if (t == NULL)
    return;
  if (t->names != NULL)
    for (size_t c = 0; c < t->ncols; c++)
      free(t->names[c]);
  free(t->names);
  free(t->data);
  memset(t, 0, sizeof *t);
}

drumca_status drumca_table_read_csv(const char *path, drumca_table *t,
                                    drumca_error *err) {
  memset(t, 0, sizeof *t);
  char *text = NULL;
  size_t len = 0;
  drumca_status st = drumca_read_text_file(path, &text, &len, err);
  if (st != DRUMCA_OK)
    return st;

  /* Header. */
  char *cursor = text, *line;
  size_t lineno = 0;
  do {
    line = next_line(&cursor);
    lineno++;
  } while (line != NULL && blank(line));
  if (line == NULL) {
    free(text);
    return drumca_fail(err, DRUMCA_EFORMAT, "%s: empty file (no header line)",
                       path);
  }
  const size_t ncols = count_fields(line);
  t->names = calloc(ncols, sizeof *t->names);
  if (t->names == NULL) {
    free(text);
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory reading %s", path);
  }
  t->ncols = ncols;
  char *field = line;
  for (size_t c = 0; c < ncols; c++) {
    char *comma = strchr(field, ',');
    if (comma != NULL)
      *comma = '\0';
    const char *name = trim(field);
    if (*name == '\0') {
      st = drumca_fail(err, DRUMCA_EFORMAT,
                       "%s:%zu: column %zu of the header has no name", path,
                       lineno, c + 1);
      goto fail;
    }
    for (size_t k = 0; k < c; k++)
      if (strcmp(t->names[k], name) == 0) {
        st = drumca_fail(err, DRUMCA_EFORMAT,
                         "%s:%zu: column '%s' appears twice", path, lineno,
                         name);
        goto fail;
      }
    if ((t->names[c] = strdup(name)) == NULL) {
      st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory reading %s", path);
      goto fail;
    }
    field = comma != NULL ? comma + 1 : field + strlen(field);
  }

  /* Rows: at most one per remaining newline, plus one. */
  size_t max_rows = 1;
  for (const char *p = cursor; *p; p++)
    max_rows += *p == '\n';
  if (max_rows > SIZE_MAX / sizeof(double) / ncols) {
    st = drumca_fail(err, DRUMCA_ENOMEM, "%s: too many rows", path);
    goto fail;
  }
  double *rows = malloc(max_rows * ncols * sizeof *rows);
  if (rows == NULL) {
    st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory reading %s", path);
    goto fail;
  }
  size_t nrows = 0;
  while ((line = next_line(&cursor)) != NULL) {
    lineno++;
    if (blank(line))
      continue;
    const size_t nf = count_fields(line);
    if (nf != ncols) {
      free(rows);
      st = drumca_fail(err, DRUMCA_EFORMAT,
                       "%s:%zu: %zu fields, the header has %zu", path, lineno,
                       nf, ncols);
      goto fail;
    }
    field = line;
    for (size_t c = 0; c < ncols; c++) {
      char *comma = strchr(field, ',');
      if (comma != NULL)
        *comma = '\0';
      const char *tok = trim(field);
      char *end = NULL;
      errno = 0;
      const double v = strtod(tok, &end);
      /* ERANGE on underflow still gives a usable value; only an empty or
       * partly read token is an error. */
      if (*tok == '\0' || end == NULL || *end != '\0') {
        free(rows);
        st = drumca_fail(err, DRUMCA_EFORMAT,
                         "%s:%zu: column '%s': '%.40s' is not a number", path,
                         lineno, t->names[c], tok);
        goto fail;
      }
      rows[nrows * ncols + c] = v;
      field = comma != NULL ? comma + 1 : field + strlen(field);
    }
    nrows++;
  }

  /* Transpose to column order. */
  t->data = malloc((nrows > 0 ? nrows : 1) * ncols * sizeof *t->data);
  if (t->data == NULL) {
    free(rows);
    st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory reading %s", path);
    goto fail;
  }
  for (size_t r = 0; r < nrows; r++)
    for (size_t c = 0; c < ncols; c++)
      t->data[c * nrows + r] = rows[r * ncols + c];
  t->nrows = nrows;
  free(rows);
  free(text);
  return DRUMCA_OK;

fail:
  free(text);
  drumca_table_free(t);
  return st;
}

const double *drumca_table_column(const drumca_table *t, const char *name) {
  if (t == NULL || t->names == NULL || name == NULL)
    return NULL;
  for (size_t c = 0; c < t->ncols; c++)
    if (strcmp(t->names[c], name) == 0)
      return t->data + c * t->nrows;
  return NULL;
}
