/*
 * run_lock.h: the lock that makes one process the only writer of a run
 * directory: an flock(2) on DIR/.drumca.lock, held from before the first
 * write of `drumca run` or `drumca resume` until the process exits.
 *
 * Invariant: while a process holds the lock, every other run, resume or
 * sweep job on the same directory is refused before it writes anything.
 * The lock file itself is never removed: unlinking it would let a process
 * that opened the old file and one that creates a new one both "hold" it.
 */
#ifndef DRUMCA_CLI_RUN_LOCK_H
#define DRUMCA_CLI_RUN_LOCK_H

#include <stdbool.h>

/* The lock file's name inside a run directory. */
#define CLI_RUN_LOCK_FILE ".drumca.lock"

/* Takes the lock of run directory `dir` (which must exist) without
 * waiting. Returns the lock's descriptor (>= 0; keep it open: closing it
 * releases the lock; it is close-on-exec, so no child inherits it), or -1
 * after one error line: CLI_EXIT_USAGE's "DIR is in use by another drumca
 * process (pid N)" in *code when another process holds it, CLI_EXIT_FAILURE
 * when the lock file cannot be created or locked. */
int cli_lock_run_dir(const char *dir, int *code);

/* Whether another process holds the lock of `dir` right now (false when
 * the directory or its lock file does not exist). Takes and releases the
 * lock to find out; writes nothing. */
bool cli_run_dir_busy(const char *dir);

#endif
