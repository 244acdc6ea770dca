/*
 * sweep.h: `drumca sweep SPEC_FILE` (docs/sweep.md) in the program: the
 * jobs of a spec (batch/sweep_spec.h) run by cmd_sweep.c, and the summary
 * table and phase diagram written from the finished jobs' directories
 * (sweep_summary.c).
 */
#ifndef DRUMCA_CLI_SWEEP_H
#define DRUMCA_CLI_SWEEP_H

#include "batch/sweep_spec.h"

struct cJSON;

/* The JSON document in the file at path (a run.json), or NULL when it
 * cannot be read or parsed (or is over 16 MB). The caller frees it with
 * cJSON_Delete. */
struct cJSON *sweep_read_json(const char *path);

/* Writes OUT/summary.csv and OUT/summary_mean.csv from the jobs' run.json
 * and timeseries.csv, prints the mean table, and draws the phase diagram(s)
 * where fab and fbb are both grid axes (a note on stdout otherwise).
 * Returns -1 when done, or the exit code after printing an error. */
int sweep_write_summary(const sweep_spec *s);

#endif
