/*
 * thread_check.h: makes sure the threads of the sector mode can be
 * created before a run writes anything.
 *
 * libgomp, when it cannot create a thread (a process limit, RLIMIT_NPROC,
 * or no memory for the stacks), prints "libgomp: Thread creation failed"
 * and exits the whole process, from inside the first parallel region: a
 * run would stop half-written, with no "drumca: error:" line. So the CLI
 * creates the same threads itself up front, where a failure can still be
 * reported, and then has libgomp create its pool, which later regions
 * reuse.
 *
 * Invariant: after cli_check_threads returned -1, libgomp's pool already
 * holds the threads the run's parallel regions ask for.
 */
#ifndef DRUMCA_CLI_THREAD_CHECK_H
#define DRUMCA_CLI_THREAD_CHECK_H

/* For a run of `sectors` slabs (0: serial, no threads) on `threads`
 * threads (0: one per processor, as the run resolves it): creates the
 * threads - 1 extra threads at once, with the stack size libgomp gives its
 * threads (OMP_STACKSIZE or GOMP_STACKSIZE, else the default), joins them,
 * then runs one empty parallel region of `threads` threads. Returns -1 to
 * go on, or CLI_EXIT_FAILURE after one error line naming the thread count
 * and the reason. Writes nothing. */
int cli_check_threads(int sectors, int threads);

#endif
