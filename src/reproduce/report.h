/*
 * report.h: the reproduction's one report writer (src/reproduce/
 * report.c): every call writes the same content to DIR/report.md and
 * DIR/report.html at once, so the two files never say different things.
 *
 * Invariant: text given to the writer is escaped for HTML where it goes
 * into the HTML file; Markdown gets it as it is. A figure that is missing is
 * named, not linked.
 */
#ifndef DRUMCA_REPRODUCE_REPORT_H
#define DRUMCA_REPRODUCE_REPORT_H

#include <stdio.h>

#include "analysis/ensemble.h"

/* The two files being written, and DIR (where the figures are looked
 * for). */
typedef struct report {
  FILE *md, *html;
  const char *out;
} report;

/* A heading of `level` (1..6). */
void rep_heading(report *r, int level, const char *text);
/* A paragraph (up to 2 KiB after formatting). */
void rep_para(report *r, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* A quotation of the paper. */
void rep_quote(report *r, const char *text);
/* Images in one row, each path relative to DIR. */
void rep_images(report *r, const char *const *paths, int n);
/* A table with n columns named head[0..n-1], then its rows, each one
 * '|'-separated format (up to 1 KiB after formatting), then its end. */
void rep_table_start(report *r, const char *const *head, int n);
void rep_row(report *r, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
void rep_table_end(report *r);
/* A claim's verdict line: the verdict v, the seeds that support it, how
 * the seeds voted (e), and why. */
void rep_verdict(report *r, int claim, drumca_verdict v,
                 const drumca_ensemble_verdict *e, const char *why);

#endif
