/*
 * plan.c: the job planning of sweep and reproduce (plan.h).
 */
#define _POSIX_C_SOURCE 200809L
#include "plan.h"

#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "children.h"
#include "drumca/checkpoint.h"
#include "drumca/init.h"
#include "drumca/config.h"
#include "drumca/run.h"
#include "drumca/runinfo.h"
#include "exit_code.h"
#include "io/text_file.h"

/* The parameters object of run.json without what does not change a run's
 * result or belongs to where it lies: the thread count and the path. */
static cJSON *comparable(cJSON *params) {
  cJSON_DeleteItemFromObjectCaseSensitive(params, "threads");
  cJSON_DeleteItemFromObjectCaseSensitive(params, "out");
  return params;
}

batch_plan batch_plan_run(const char *dir, const drumca_config *cfg,
                          bool *overflowed, const char **why) {
  *why = NULL;
  char path[DRUMCA_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/run.json", dir);
  cJSON *info = NULL;
  drumca_error ignored;
  if (drumca_read_json_file(path, &info, &ignored) != DRUMCA_OK) {
    if (access(path, F_OK) == 0)
      *why = "its run.json cannot be read";
    return BATCH_PLAN_START;
  }
  /* A run from --init records what its file fixes (the checksum, h0,
   * lambda): the settings are compared as the run resolved them, so a
   * finished run is found again, and a changed file is another run. */
  drumca_config resolved = *cfg;
  if (drumca_config_load_init(&resolved, NULL, &ignored) != DRUMCA_OK)
    resolved = *cfg;
  char *text = drumca_runinfo_parameters_text(&resolved);
  cJSON *want = text != NULL ? cJSON_Parse(text) : NULL;
  free(text);
  cJSON *have = cJSON_GetObjectItemCaseSensitive(info, "parameters");
  const cJSON *status = cJSON_GetObjectItemCaseSensitive(info, "status");
  batch_plan plan = BATCH_PLAN_START;
  if (want == NULL || !cJSON_IsObject(have) ||
      !cJSON_Compare(comparable(want), comparable(have), true)) {
    *why = "its run.json holds other parameters";
  } else if (cJSON_IsString(status) &&
             (strcmp(status->valuestring, "completed") == 0 ||
              strcmp(status->valuestring, "overflow") == 0)) {
    plan = BATCH_PLAN_KEEP;
    if (overflowed != NULL)
      *overflowed = strcmp(status->valuestring, "overflow") == 0;
  } else {
    snprintf(path, sizeof path, "%s/%s", dir, DRUMCA_CHECKPOINT_FILE);
    if (access(path, F_OK) == 0)
      plan = BATCH_PLAN_RESUME;
    else
      *why = "it stopped without a checkpoint";
  }
  cJSON_Delete(want);
  cJSON_Delete(info);
  return plan;
}

bool batch_wait_free(const char *dir, double deadline,
                     void (*waiting)(void *ctx, double left), void *ctx) {
  if (!drumca_rundir_busy(dir))
    return true;
  waiting(ctx, deadline > batch_now() ? deadline - batch_now() : 0.0);
  const struct timespec poll = {0, 100000000}; /* 0.1 s */
  while (drumca_rundir_busy(dir)) {
    if (batch_now() >= deadline)
      return false;
    nanosleep(&poll, NULL);
  }
  return true;
}

size_t batch_share(size_t total, int rank, int size, size_t *mine) {
  size_t n = 0;
  for (size_t k = (size_t)rank; k < total; k += (size_t)size)
    mine[n++] = k;
  return n;
}

bool batch_stopped(int code) {
  return code == CLI_EXIT_STOPPED || (batch_stop_count() > 0 && code > 128);
}

bool batch_resume_refused(batch_plan act, int code, const char *dir) {
  return act == BATCH_PLAN_RESUME && code == CLI_EXIT_USAGE &&
         batch_stop_count() == 0 && !drumca_rundir_busy(dir);
}

int batch_stop_code(void) {
  return batch_stop_count() > 1 ? 128 + batch_stop_last() : CLI_EXIT_STOPPED;
}

double batch_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

drumca_status batch_check_own_dir(const char *path, drumca_error *err) {
  struct stat sb;
  if (lstat(path, &sb) != 0 || S_ISDIR(sb.st_mode))
    return DRUMCA_OK;
  if (S_ISLNK(sb.st_mode))
    return drumca_fail(err, DRUMCA_EINVAL,
                       "'%s' is a symbolic link: drumca follows no link inside "
                       "its output; remove it first",
                       path);
  return drumca_fail(err, DRUMCA_EINVAL,
                     "'%s' exists and is not a directory; remove it first",
                     path);
}
