/*
 * run_files.c: the names of a run directory's files (run_files.h).
 *
 * Invariant: the list below is every name the writers use (runner.c,
 * cmd_run.c, run_dist.c, checkpoint.h, engine/dist.c's snapshots and their
 * per-rank pieces); a name drumca does not write is never matched, however
 * close (sigma_.npy, sigma_1x.vti, run.json.bak).
 */
#define _POSIX_C_SOURCE 200809L
#include "run_files.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

#include "drumca/checkpoint.h"

/* The fixed names: the whole-run files, the streams, the checkpoints. */
static const char *const fixed[] = {
    "run.json",   "timeseries.csv", "rho_y.npy",  "profile_h.csv",
    "rho_xy.npy", "h_xy.npy",       "grad_h.npy", "flux_a.npy",
    "flux_b.npy", DRUMCA_CHECKPOINT_FILE, DRUMCA_CHECKPOINT_PREV_FILE};

/* The number of decimal digits at the start of s (at least one needed). */
static size_t digits(const char *s, size_t len) {
  size_t n = 0;
  while (n < len && s[n] >= '0' && s[n] <= '9')
    n++;
  return n;
}

/* Whether the len bytes of s are "<digits>", then ".npy", ".vti", ".pvti",
 * or "_<digits>.vti": a snapshot after its "sigma_". */
static bool snapshot_tail(const char *s, size_t len) {
  size_t n = digits(s, len);
  if (n == 0)
    return false;
  s += n;
  len -= n;
  if ((len == 4 && (memcmp(s, ".npy", 4) == 0 || memcmp(s, ".vti", 4) == 0)) ||
      (len == 5 && memcmp(s, ".pvti", 5) == 0))
    return true;
  if (len < 2 || s[0] != '_')
    return false;
  n = digits(s + 1, len - 1);
  return n > 0 && len - 1 - n == 4 && memcmp(s + 1 + n, ".vti", 4) == 0;
}

/* Whether the first len bytes of name are one of the names above. */
static bool is_output(const char *name, size_t len) {
  for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++)
    if (strlen(fixed[i]) == len && memcmp(fixed[i], name, len) == 0)
      return true;
  return len > 6 && memcmp(name, "sigma_", 6) == 0 &&
         snapshot_tail(name + 6, len - 6);
}

bool cli_is_run_file(const char *name) {
  size_t len = strlen(name);
  /* A whole file is written as NAME.tmp and renamed (atomic_file.h); a run
   * killed in between leaves the .tmp. */
  if (len > 4 && strcmp(name + len - 4, ".tmp") == 0)
    len -= 4;
  return is_output(name, len);
}

int cli_remove_run_files(const char *dir) {
  DIR *d = opendir(dir);
  if (d == NULL) {
    if (errno == ENOENT)
      return -1;
    cli_error("cannot open %s: %s", dir, strerror(errno));
    return CLI_EXIT_FAILURE;
  }
  int code = -1;
  char path[4096 + 512];
  for (struct dirent *e; code < 0 && (e = readdir(d)) != NULL;) {
    if (!cli_is_run_file(e->d_name))
      continue;
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    struct stat st;
    if (lstat(path, &st) == 0 && S_ISREG(st.st_mode) && unlink(path) != 0 &&
        errno != ENOENT) {
      cli_error("cannot remove %s: %s", path, strerror(errno));
      code = CLI_EXIT_FAILURE;
    }
  }
  closedir(d);
  return code;
}
