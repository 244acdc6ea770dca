/*
 * sweep_spec.h: the spec file of `drumca sweep` (docs/sweep.md) read into a
 * list of jobs (sweep_spec.c); the CLI's cmd_sweep.c runs them and its
 * sweep_summary.c writes the summary from their directories.
 *
 * Invariant: a sweep_spec that sweep_spec_load returned holds only jobs
 * whose settings `drumca run` accepts (each was built and validated as the
 * run's own parser does), with distinct directory names; the job list and
 * every name derive from the file alone, so every rank of an MPI job and
 * every later invocation sees the same jobs in the same order. A job name
 * is one safe path component (sweep_unsafe_name), so a job's directory is
 * always a folder of its own directly under the sweep's; no two values of
 * a [grid] list are the same setting value.
 */
#ifndef DRUMCA_BATCH_SWEEP_SPEC_H
#define DRUMCA_BATCH_SWEEP_SPEC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "drumca/config.h"
#include "drumca/status.h"

enum {
  SWEEP_MAX_JOBS = 10000, /* jobs in one spec */
  SWEEP_NAME_MAX = 160,   /* bytes of a job's directory name */
  SWEEP_RUN_NAME_MAX =
      40, /* bytes of a [run NAME] (inih keeps 50 of a section) */
  SWEEP_MAX_CONCURRENT = 1024,
  /* OUT/<name>, and a file in it (the names drumca writes are short) */
  SWEEP_DIR_LEN = DRUMCA_PATH_MAX + SWEEP_NAME_MAX + 2,
  SWEEP_FILE_LEN = SWEEP_DIR_LEN + 300
};

/* One `key = value` of the spec, with its line for the messages. */
typedef struct sweep_setting {
  char *key, *value;
  int line;
} sweep_setting;

/* One [grid] key and its list of values. */
typedef struct sweep_axis {
  char *key;
  char **values;
  uint64_t *hash; /* of each value's setting as parsed (duplicates check) */
  size_t n;
  int line;
} sweep_axis;

/* Why name cannot be a job's directory under the sweep's, or NULL when it
 * can: one path component of letters, digits and . _ = + -, not '.' or
 * '..', not one of the sweep's own entries (logs, sweep.ini, sweep.lock,
 * summary.csv, summary_mean.csv, phase.png). Every job name of a loaded
 * spec passes. */
const char *sweep_unsafe_name(const char *name);

/* One [run NAME] section: an explicit parameter set. */
typedef struct sweep_run {
  char *name; /* as written, sanitised for a directory name */
  sweep_setting *set;
  size_t n;
  int line;
} sweep_run;

typedef struct sweep_job {
  char *name;      /* its directory under out: "fab=0.3_fbb=0.5_seed=2" */
  char *group;     /* name without the seed: its row of the mean table */
  char *figure;    /* name without fab, fbb and seed: its phase diagram */
  long run;        /* index into runs, -1 when the spec has none */
  size_t *pick;    /* pick[a]: the index of axis a's value */
  double fab, fbb; /* as the job's config has them */
  uint64_t seed;
} sweep_job;

typedef struct sweep_spec {
  char *path;
  char out[DRUMCA_PATH_MAX]; /* the sweep's directory ("drumca-sweep") */
  int jobs;                  /* jobs at once on this machine; 0: unset */
  sweep_setting *base;       /* [sweep]'s run settings */
  size_t nbase;
  sweep_axis *axes;
  size_t naxes;
  sweep_run *runs;
  size_t nruns;
  sweep_job *job;
  size_t njobs;
  long axis_fab, axis_fbb, axis_seed; /* their axes, -1 when not on the grid */
} sweep_spec;

/* Reads and checks the spec file at path into *s (which the caller frees
 * with sweep_spec_free, also after a failure): every key is a run setting
 * (or [sweep]'s out and jobs) with a value its parser accepts, every job
 * validates, no two jobs share a name. DRUMCA_EINVAL with a message naming
 * the file, the line and the key (or the job) on a mistake, DRUMCA_EIO when
 * the file cannot be read, DRUMCA_ENOMEM. Prints nothing. */
drumca_status sweep_spec_load(const char *path, sweep_spec *s,
                              drumca_error *err);

void sweep_spec_free(sweep_spec *s);

/* Sets the sweep's directory (the spec's out, or --out), checking it as
 * --out is checked and that every job's directory under it fits. */
drumca_status sweep_spec_set_out(sweep_spec *s, const char *out,
                                 drumca_error *err);

/* The most settings a job can have (the size of sweep_job_settings' arrays). */
size_t sweep_max_settings(const sweep_spec *s);

/* The settings of job j as `drumca run` flags, in the order they are applied:
 * preset first (a preset sets a whole reading, and run's parser applies it
 * before the other flags), then [sweep]'s, the [run] section's and the grid
 * values, a later key replacing an earlier one (h0 and fill replace each
 * other: they are one choice). Fills keys[] and values[] (pointers into s)
 * and returns their count. */
size_t sweep_job_settings(const sweep_spec *s, const sweep_job *j,
                          const char **keys, const char **values);

/* Job j's config exactly as `drumca run` with its settings and --out
 * OUT/<name> builds it, validated. cfg is initialised here; the caller
 * frees it with drumca_config_free, also after a failure. */
drumca_status sweep_job_config(const sweep_spec *s, const sweep_job *j,
                               drumca_config *cfg, drumca_error *err);

#endif
