/*
 * outdir.c: the reproduction's directory DIR (reproduce.h): the checks
 * before anything is written, its lock, and DIR/reproduce.json.
 *
 * Invariant: DIR is written by one reproduce at a time (rank 0 holds its
 * lock, drumca_rundir_lock, for the whole command); DIR/reproduce.json,
 * written before the first run, names the settings that change the runs
 * (mode, seeds), and its status ("completed" or "failed") is written last,
 * after the report. A DIR of other settings, or with files reproduce does
 * not write, is refused before anything is written; --force writes into it
 * (drumca's own files replaced, the others left).
 */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "batch/exit_code.h"
#include "batch/plan.h"
#include "drumca/run.h"
#include "io/atomic_file.h"
#include "io/text_file.h"
#include "reproduce.h"

/* mkdir -p: 0, or -1 with errno set. */
static int make_dirs(const char *path) {
  drumca_error ignored;
  return drumca_make_dirs(path, &ignored) == DRUMCA_OK ? 0 : -1;
}

/* The file that says DIR is a reproduce's, and with which settings: those
 * that change its runs' results (the mode and the seed count; --jobs and
 * --threads do not). Written before the first run, its status last. */
#define REPRO_MARK "reproduce.json"

/* Whether name, at the top of DIR, is one reproduce writes. */
static bool reproduce_file(const repro *R, const char *name) {
  static const char *const fixed[] = {
      DRUMCA_RUN_LOCK_FILE, REPRO_MARK,    REPRO_MARK ".tmp",
      "report.md",          "report.html", "report.md.tmp",
      "report.html.tmp",    "logs",        "criteria"};
  for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++)
    if (strcmp(name, fixed[i]) == 0)
      return true;
  for (int k = 0; k < R->n; k++)
    if (strcmp(name, R->sc[k].name) == 0)
      return true;
  return false;
}

/* The first entry of DIR that reproduce does not write (into buf), and
 * whether DIR holds anything but its lock file; false when it cannot be
 * read (as a missing DIR). */
static bool scan_out(const repro *R, char *foreign, size_t size,
                     bool *anything) {
  foreign[0] = '\0';
  *anything = false;
  DIR *d = opendir(R->out);
  if (d == NULL)
    return false;
  for (struct dirent *e; (e = readdir(d)) != NULL;) {
    if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
      continue;
    *anything |= strcmp(e->d_name, DRUMCA_RUN_LOCK_FILE) != 0;
    if (foreign[0] == '\0' && !reproduce_file(R, e->d_name))
      snprintf(foreign, size, "%s", e->d_name);
  }
  closedir(d);
  return true;
}

/* Rank 0's checks of DIR, before anything is written; -1 to go on. A DIR
 * in use by another drumca process (a reproduce still running) is refused.
 * An empty or missing DIR starts afresh, and so does --force (every run
 * started again, the user's files left). Otherwise DIR must be this same
 * reproduce's, stopped or done (its reproduce.json with the same mode and
 * seeds, nothing at its top reproduce does not write): then it continues
 * (R->continuing). --report-only measures what DIR holds. In every case a
 * link (or a file) in place of a folder reproduce makes is refused. */
int repro_check_out(repro *R) {
  struct stat st;
  if (stat(R->out, &st) == 0 && !S_ISDIR(st.st_mode)) {
    repro_error(R, "--out '%s' exists and is not a directory", R->out);
    return CLI_EXIT_USAGE;
  }
  if (drumca_rundir_busy(R->out)) {
    repro_error(R,
                "--out '%s' is in use by another drumca process (a reproduce "
                "still running?); wait for it to finish or stop it first",
                R->out);
    return CLI_EXIT_USAGE;
  }
  /* No folder of its own inside DIR may be a link: a run would follow it
   * (with --force, wiping the run it points at), a log or criteria file be
   * written where it points. */
  char sub[REPRO_PATH];
  static const char *const own[] = {"logs", "criteria"};
  drumca_error err;
  for (size_t i = 0; i < sizeof own / sizeof own[0]; i++) {
    snprintf(sub, sizeof sub, "%s/%s", R->out, own[i]);
    if (batch_check_own_dir(sub, &err) != DRUMCA_OK) {
      repro_error(R, "%s", err.msg);
      return CLI_EXIT_USAGE;
    }
  }
  for (int k = 0; k < R->n; k++) {
    snprintf(sub, sizeof sub, "%s/%s", R->out, R->sc[k].name);
    drumca_status dir_st = batch_check_own_dir(sub, &err);
    for (int seed = 1; dir_st == DRUMCA_OK && seed <= R->seeds; seed++) {
      repro_run_dir(R, &R->sc[k], seed, sub, sizeof sub);
      dir_st = batch_check_own_dir(sub, &err);
    }
    if (dir_st != DRUMCA_OK) {
      repro_error(R, "%s", err.msg);
      return CLI_EXIT_USAGE;
    }
  }
  char foreign[256];
  bool anything = false;
  if (R->report_only || R->force ||
      !scan_out(R, foreign, sizeof foreign, &anything) || !anything)
    return -1;
  char path[REPRO_PATH];
  snprintf(path, sizeof path, "%s/%s", R->out, REPRO_MARK);
  cJSON *mark = NULL;
  drumca_error ignored;
  if (drumca_read_json_file(path, &mark, &ignored) != DRUMCA_OK) {
    repro_error(R,
                "--out '%s' is not empty and holds no readable %s, so it is "
                "not a drumca reproduce's; choose another directory or add "
                "--force to write into it",
                R->out, REPRO_MARK);
    return CLI_EXIT_USAGE;
  }
  const cJSON *mode = cJSON_GetObjectItemCaseSensitive(mark, "mode");
  const cJSON *seeds = cJSON_GetObjectItemCaseSensitive(mark, "seeds");
  /* Absent: the default engine (a reproduce.json from before --engine). */
  const cJSON *engine = cJSON_GetObjectItemCaseSensitive(mark, "engine");
  const char *engine_name = cJSON_IsString(engine)
                                ? engine->valuestring
                                : drumca_engine_name(DRUMCA_ENGINE_FAST);
  /* Absent: version 1's scenarios (a reproduce.json from before
   * --matrix). */
  const bool was_matrix =
      cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(mark, "matrix"));
  const bool same = cJSON_IsString(mode) && cJSON_IsNumber(seeds) &&
                    strcmp(mode->valuestring, R->mode->name) == 0 &&
                    seeds->valueint == R->seeds && was_matrix == R->matrix &&
                    strcmp(engine_name, drumca_engine_name(R->engine)) == 0;
  if (!same) {
    repro_error(R,
                "--out '%s' holds a drumca reproduce in %s mode%s with %d "
                "seed(s) and engine %s, not %s mode%s with %d and engine %s; "
                "run it with its own settings to continue it, choose another "
                "directory, or add --force to start over",
                R->out, cJSON_IsString(mode) ? mode->valuestring : "another",
                was_matrix ? " (--matrix)" : "",
                cJSON_IsNumber(seeds) ? seeds->valueint : 0, engine_name,
                R->mode->name, R->matrix ? " (--matrix)" : "", R->seeds,
                drumca_engine_name(R->engine));
    cJSON_Delete(mark);
    return CLI_EXIT_USAGE;
  }
  cJSON_Delete(mark);
  if (foreign[0] != '\0') {
    repro_error(R,
                "--out '%s' holds '%s', which drumca reproduce does not "
                "write; choose another directory or add --force to write "
                "into it",
                R->out, foreign);
    return CLI_EXIT_USAGE;
  }
  R->continuing = true;
  return -1;
}

/* Rank 0 writes DIR/reproduce.json with `status` ("running", then
 * "completed", "failed" or "interrupted"), whole through a .tmp. */
int repro_write_mark(const repro *R, const char *status) {
  char path[REPRO_PATH];
  snprintf(path, sizeof path, "%s/%s", R->out, REPRO_MARK);
  cJSON *o = cJSON_CreateObject();
  char *text = NULL;
  if (o != NULL && cJSON_AddStringToObject(o, "program", "drumca reproduce") &&
      cJSON_AddStringToObject(o, "mode", R->mode->name) &&
      cJSON_AddNumberToObject(o, "seeds", R->seeds) &&
      (!R->matrix || cJSON_AddTrueToObject(o, "matrix")) &&
      (R->engine == DRUMCA_ENGINE_FAST ||
       cJSON_AddStringToObject(o, "engine", drumca_engine_name(R->engine))) &&
      cJSON_AddStringToObject(o, "status", status))
    text = cJSON_Print(o);
  cJSON_Delete(o);
  if (text == NULL) {
    repro_error(R, "out of memory writing %s", path);
    return CLI_EXIT_FAILURE;
  }
  drumca_error err;
  drumca_atomic_file af;
  drumca_status st = drumca_atomic_open(&af, path, "w", &err);
  if (st == DRUMCA_OK && (fputs(text, af.f) < 0 || fputc('\n', af.f) == EOF)) {
    st = drumca_fail(&err, DRUMCA_EIO, "cannot write %s: %s", af.tmp,
                     strerror(errno));
    drumca_atomic_abort(&af);
  } else if (st == DRUMCA_OK) {
    st = drumca_atomic_commit(&af, &err);
  }
  free(text);
  if (st != DRUMCA_OK) {
    repro_error(R, "%s", err.msg);
    return CLI_EXIT_FAILURE;
  }
  return -1;
}

/* Rank 0 creates DIR and takes its lock for the whole command (a second
 * reproduce into DIR is refused, not run beside this one), then, unless
 * --report-only, writes reproduce.json ("running"), removes with --force
 * the report of an earlier reproduce (the runs it summed up are started
 * again), and creates DIR/logs and DIR/criteria; -1 when done. */
int repro_make_out(repro *R) {
  if (make_dirs(R->out) != 0) {
    repro_error(R, "cannot create --out '%s': %s", R->out, strerror(errno));
    return CLI_EXIT_FAILURE;
  }
  drumca_error err;
  const drumca_status st = drumca_rundir_lock(R->out, &R->lock, &err);
  if (st != DRUMCA_OK) {
    repro_error(R, "%s", err.msg);
    return cli_exit_code(st);
  }
  char sub[REPRO_PATH];
  if (!R->report_only) {
    if (R->force) {
      snprintf(sub, sizeof sub, "%s/report.md", R->out);
      unlink(sub);
      snprintf(sub, sizeof sub, "%s/report.html", R->out);
      unlink(sub);
    }
    const int code = repro_write_mark(R, "running");
    if (code >= 0)
      return code;
  }
  snprintf(sub, sizeof sub, "%s/logs", R->out);
  const int e1 = make_dirs(sub);
  snprintf(sub, sizeof sub, "%s/criteria", R->out);
  if (e1 != 0 || make_dirs(sub) != 0) {
    repro_error(R, "cannot create --out '%s': %s", R->out, strerror(errno));
    return CLI_EXIT_FAILURE;
  }
  return -1;
}
