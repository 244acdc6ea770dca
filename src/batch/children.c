/*
 * children.c: the child processes of sweep and reproduce (children.h).
 *
 * Why posix_spawn (vfork-like in glibc) rather than fork: an MPI rank may
 * hold pinned memory that a full fork would have to copy or would break.
 * Why the children get a process group of their own: a terminal's ^C then
 * reaches the parent alone, which passes one signal on to each child; a
 * child given two (the terminal's and the parent's) would exit without its
 * checkpoint.
 */
#define _POSIX_C_SOURCE 200809L
#include "children.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/out_file.h"

extern char **environ;

/* The environment of a child: this one without the variables through which
 * an MPI launcher tells a process its rank (a child is one process of its
 * own, and an MPI build of drumca would otherwise join the launcher's job
 * as a copy of this rank), and with passive OpenMP waiting unless the user
 * chose (spinning threads of concurrent sector-mode runs would steal each
 * other's cores: many times slower on a busy machine, no cost on an idle
 * one), and with this process's pid in BATCH_PARENT_PID_ENV, so that the
 * child ends with it even when it is killed (parent_death.h). */
char **batch_child_environment(void) {
  static const char *const drop[] = {"OMPI_",     "PMIX_",
                                     "PMI_",      "HYDRA_",
                                     "MPI_LOCAL", BATCH_PARENT_PID_ENV "="};
  static char parent[64];
  snprintf(parent, sizeof parent, "%s=%ld", BATCH_PARENT_PID_ENV,
           (long)getpid());
  size_t n = 0;
  while (environ != NULL && environ[n] != NULL)
    n++;
  char **env = malloc((n + 3) * sizeof *env);
  if (env == NULL)
    return NULL;
  size_t k = 0;
  bool wait_policy = false;
  for (size_t i = 0; i < n; i++) {
    bool keep = true;
    for (size_t d = 0; d < sizeof drop / sizeof drop[0]; d++)
      keep = keep && strncmp(environ[i], drop[d], strlen(drop[d])) != 0;
    wait_policy |= strncmp(environ[i], "OMP_WAIT_POLICY=", 16) == 0;
    if (keep)
      env[k++] = environ[i];
  }
  if (!wait_policy)
    env[k++] = (char *)"OMP_WAIT_POLICY=passive";
  env[k++] = parent;
  env[k] = NULL;
  return env;
}

/* The stop signals (a background shell's ignored ones would make the
 * child deaf to the stop). */
static void stop_set(sigset_t *set) {
  sigemptyset(set);
  sigaddset(set, SIGINT);
  sigaddset(set, SIGTERM);
  sigaddset(set, SIGUSR1);
}

int batch_child_spawn(const char *log_path, char *const argv[],
                      char *const env[], pid_t *pid) {
  /* The log is appended to, never through a link (out_file.h). */
  FILE *lf;
  drumca_error ignored;
  if (drumca_out_open(log_path, DRUMCA_OUT_APPEND, &lf, &ignored) != DRUMCA_OK)
    return errno;
  fputs("$", lf);
  for (size_t k = 0; argv[k] != NULL; k++)
    fprintf(lf, " %s", argv[k]);
  fputc('\n', lf);
  if (fclose(lf) != 0)
    return errno;
  posix_spawn_file_actions_t fa;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&fa);
  posix_spawnattr_init(&attr);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(
      &fa, 1, log_path, O_WRONLY | O_CREAT | O_APPEND | O_NOFOLLOW, 0666);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  sigset_t none, defaults;
  sigemptyset(&none);
  stop_set(&defaults);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP |
                                      POSIX_SPAWN_SETSIGMASK |
                                      POSIX_SPAWN_SETSIGDEF);
  fflush(stdout);
  fflush(stderr);
  const int rc = posix_spawn(pid, "/proc/self/exe", &fa, &attr, argv, env);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  return rc;
}

int batch_child_exit_code(int status) {
  if (WIFEXITED(status))
    return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

/* ---------------------------------------------------------- the queue -- */

/* The signal count and the last signal, set by the handler and read by the
 * loop between waits (the stop signals and SIGCHLD are blocked outside
 * sigsuspend, so nothing is missed between a check and the wait). */
static volatile sig_atomic_t g_signals = 0, g_last_signal = 0;

static void on_stop(int sig) {
  g_last_signal = sig;
  g_signals = g_signals + 1;
}

/* SIGCHLD only has to end sigsuspend. */
static void on_child(int sig) { (void)sig; }

int batch_stop_count(void) { return (int)g_signals; }
int batch_stop_last(void) { return (int)g_last_signal; }

const char *batch_signal_name(int sig) {
  return sig == SIGTERM   ? "SIGTERM"
         : sig == SIGINT  ? "SIGINT"
         : sig == SIGUSR1 ? "SIGUSR1"
                          : "a signal";
}

/* The loop proper, with the handlers installed and the signals blocked.
 * q holds room for 2 n + 1 entries from q[0]; a job asking for its next
 * child goes back in front of the head, where the slot it was taken from
 * is free. */
static void run_queue(size_t *q, size_t head, size_t tail, pid_t *pid,
                      size_t njobs, int jobs, const batch_child_ops *ops,
                      const sigset_t *wait_mask) {
  int running = 0, forwarded = 0;
  for (;;) {
    int status = 0;
    pid_t p;
    while ((p = waitpid(-1, &status, WNOHANG)) > 0)
      for (size_t i = 0; i < njobs; i++)
        if (pid[i] == p) {
          pid[i] = 0;
          running--;
          const batch_child_next next = ops->ended(ops->ctx, i, status);
          if (next == BATCH_CHILD_AGAIN)
            q[tail++] = i;
          else if (next == BATCH_CHILD_NEXT)
            q[--head] = i;
          break;
        }
    for (; forwarded < g_signals; forwarded++)
      for (size_t i = 0; i < njobs; i++)
        if (pid[i] > 0)
          kill(pid[i], g_last_signal);
    while (g_signals == 0 && running < jobs && head < tail) {
      const size_t i = q[head++];
      if (ops->start(ops->ctx, i, &pid[i]))
        running++;
      else
        pid[i] = 0;
    }
    if (running == 0 && (g_signals > 0 || head == tail))
      break;
    sigsuspend(wait_mask);
  }
}

bool batch_run_children(size_t njobs, const size_t *queue, size_t n, int jobs,
                        const batch_child_ops *ops) {
  /* Each job can be queued twice (AGAIN). */
  size_t *q = malloc((2 * n + 1) * sizeof *q);
  pid_t *pid = calloc(njobs + 1, sizeof *pid);
  if (q == NULL || pid == NULL) {
    free(q);
    free(pid);
    return false;
  }
  memcpy(q, queue, n * sizeof *q);
  /* The stop signals are the runner's: SIGINT, SIGTERM, and SIGUSR1, which
   * mpirun passes on to every rank as it is (SIGINT and SIGTERM it turns
   * into a kill of the whole job). */
  struct sigaction sa, old_int, old_term, old_usr1, old_chld;
  memset(&sa, 0, sizeof sa);
  stop_set(&sa.sa_mask);
  sa.sa_handler = on_stop;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  sigaction(SIGUSR1, &sa, &old_usr1);
  sa.sa_handler = on_child;
  sa.sa_flags = SA_NOCLDSTOP;
  sigaction(SIGCHLD, &sa, &old_chld);
  sigset_t block, old_mask, wait_mask;
  stop_set(&block);
  sigaddset(&block, SIGCHLD);
  sigprocmask(SIG_BLOCK, &block, &old_mask);
  wait_mask = old_mask;
  sigdelset(&wait_mask, SIGINT);
  sigdelset(&wait_mask, SIGTERM);
  sigdelset(&wait_mask, SIGUSR1);
  sigdelset(&wait_mask, SIGCHLD);
  run_queue(q, 0, n, pid, njobs, jobs, ops, &wait_mask);
  sigprocmask(SIG_SETMASK, &old_mask, NULL);
  /* After the children a signal ends the program at once again: what it
   * writes next (a summary, a report) is written whole through temporary
   * files. */
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
  sigaction(SIGUSR1, &old_usr1, NULL);
  sigaction(SIGCHLD, &old_chld, NULL);
  free(q);
  free(pid);
  return true;
}
