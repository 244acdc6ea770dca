/*
 * run_files.h: the names of the files `drumca run` and `drumca resume`
 * write into a run directory (README.md "Outputs"), in one place, for the
 * code that clears a directory before a run is started in it again (the
 * sweep's job directories, `drumca run --force`).
 *
 * Invariant: cli_is_run_file is true exactly for the names drumca writes
 * into a run directory (and their temporary .tmp files), so a cleanup that
 * removes only those never removes a file drumca did not write. The run's
 * lock file (run_lock.h) is not one of them: it is never removed.
 */
#ifndef DRUMCA_CLI_RUN_FILES_H
#define DRUMCA_CLI_RUN_FILES_H

#include <stdbool.h>

/* Whether name (a file name, no directory part) is one drumca writes into
 * a run directory: run.json, timeseries.csv, rho_y.npy, profile_h.csv,
 * rho_xy.npy, h_xy.npy, grad_h.npy, flux_a.npy, flux_b.npy,
 * checkpoint.bin, checkpoint.prev.bin, sigma_<t>.npy, sigma_<t>.vti,
 * sigma_<t>.pvti and an MPI rank's piece sigma_<t>_<rank>.vti (t and rank
 * in decimal digits), or one of these followed by ".tmp". */
bool cli_is_run_file(const char *name);

/* Removes from run directory dir every regular file whose name
 * cli_is_run_file accepts, and nothing else (a symbolic link or a folder
 * of such a name stays). The caller holds the directory's lock. Returns -1
 * when done (a missing dir included), or CLI_EXIT_FAILURE after one error
 * line. */
int cli_remove_run_files(const char *dir);

#endif
