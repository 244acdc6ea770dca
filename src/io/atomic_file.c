/*
 * atomic_file.c: whole-file replacement by temp file, fsync and rename (see
 * atomic_file.h), the one copy of the discipline every whole-file writer of
 * the library and its program uses (.npy arrays, .vti snapshots,
 * profile_h.csv, run.json, checkpoints, figures, the sweep's tables). Files
 * that another writer produced (PLplot, MPI-IO) come in through
 * drumca_atomic_install, which does the same from the fsync on.
 *
 * Invariant: PATH is either its old content (or absent, if it was) or the
 * complete new content, never partial. New content goes to PATH.tmp, which
 * is flushed, fsynced and closed before it is renamed over PATH; rename(2)
 * replaces PATH in one step. The containing directory is then fsynced so
 * that the rename survives a crash too. Whatever fails before the rename
 * removes PATH.tmp and leaves PATH alone. No byte goes through a link:
 * PATH.tmp is always a file this process created (out_file.h), and the
 * rename replaces a link at PATH rather than writing to its target.
 */
#define _POSIX_C_SOURCE 200809L

#include "atomic_file.h"
#include "out_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Closes nothing and frees the temp name; leaves the handle inert, so a
 * second abort (or an abort after a failed open) does nothing. */
static void atomic_release(drumca_atomic_file *af) {
  free(af->tmp);
  af->f = NULL;
  af->tmp = NULL;
}

/* Fsyncs the directory holding path, writing the directory's name into
 * scratch (at least strlen(path) + 1 bytes, path's own copy or a longer
 * string that begins with it, such as PATH.tmp). A directory that cannot be
 * opened is not an error: there is then nothing we can sync, and the rename
 * has happened. A failed fsync is, except EINVAL/ENOTSUP: some filesystems
 * cannot sync a directory at all. */
static drumca_status sync_dir(const char *path, char *scratch,
                              drumca_error *err) {
  const char *slash = strrchr(path, '/');
  const char *dir = ".";
  if (slash != NULL) {
    const size_t len = slash == path ? 1 : (size_t)(slash - path);
    memcpy(scratch, path, len);
    scratch[len] = '\0';
    dir = scratch;
  }
  const int fd = open(dir, O_RDONLY | O_DIRECTORY);
  if (fd < 0)
    return DRUMCA_OK;
  drumca_status st = DRUMCA_OK;
  if (fsync(fd) != 0 && errno != EINVAL && errno != ENOTSUP)
    st = drumca_fail(err, DRUMCA_EIO, "cannot sync directory %s (for %s): %s",
                     dir, path, strerror(errno));
  close(fd);
  return st;
}

/* Creates PATH.tmp afresh (drumca_out_temp: a stale regular PATH.tmp is
 * unlinked, then the name is created with O_EXCL | O_NOFOLLOW, so the
 * content never goes through a link into another file) as a stream of
 * fopen(3) MODE ("wb" or "w") and fills *af: af->f is the stream to write
 * the new content to, af->tmp the temp file's name (for error messages),
 * af->path is PATH itself, borrowed: the caller keeps it alive until
 * drumca_atomic_commit or drumca_atomic_abort, one of which must follow
 * every successful open.
 *
 * Returns DRUMCA_OK, or on failure DRUMCA_ENOMEM ("out of memory writing
 * PATH") or DRUMCA_EIO ("cannot create PATH.tmp: <strerror>", or "...: it
 * is a symbolic link ...", a directory, not a regular file) with err set
 * and nothing left to release
 * (af->f and af->tmp are NULL). A PATH.tmp that is not a regular file is
 * never removed: it is not ours. PATH is never touched here; the rename of
 * the commit replaces PATH itself, a link included, and never writes to
 * what a link at PATH points at. */
drumca_status drumca_atomic_open(drumca_atomic_file *af, const char *path,
                                 const char *mode, drumca_error *err) {
  af->f = NULL;
  af->tmp = NULL;
  af->path = path;
  const size_t n = strlen(path);
  char *tmp = malloc(n + sizeof ".tmp");
  if (tmp == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory writing %s", path);
  memcpy(tmp, path, n);
  memcpy(tmp + n, ".tmp", sizeof ".tmp");
  int fd;
  drumca_status st = drumca_out_temp(tmp, &fd, err);
  FILE *f = st == DRUMCA_OK ? fdopen(fd, mode) : NULL;
  if (st == DRUMCA_OK && f == NULL) {
    const int e = errno;
    st = drumca_fail(err, DRUMCA_EIO, "cannot create %s: %s", tmp, strerror(e));
    close(fd);
    unlink(tmp);
    errno = e;
  }
  if (st != DRUMCA_OK) {
    free(tmp);
    return st;
  }
  af->f = f;
  af->tmp = tmp;
  return DRUMCA_OK;
}

/* Makes the content written to af->f the content of PATH: fflush, fsync and
 * fclose PATH.tmp, rename it over PATH, then fsync PATH's directory.
 *
 * Returns DRUMCA_OK, or DRUMCA_EIO with err set: "cannot write PATH.tmp:
 * <strerror>" when flushing, syncing or closing fails, "cannot rename
 * PATH.tmp to PATH: <strerror>" when the rename does; in both cases PATH.tmp
 * is removed and PATH keeps its old content. If only the directory fsync
 * fails ("cannot sync directory DIR (for PATH): <strerror>"), PATH already
 * holds the complete new content but the rename may not survive a crash.
 *
 * In every case the stream is closed and the handle's memory freed; af is
 * left inert (a later drumca_atomic_abort on it does nothing). */
drumca_status drumca_atomic_commit(drumca_atomic_file *af, drumca_error *err) {
  if (af->f == NULL)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "atomic file: commit of a file "
                       "that is not open");
  drumca_status st = DRUMCA_OK;
  if (fflush(af->f) != 0 || fsync(fileno(af->f)) != 0) {
    st = drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", af->tmp,
                     strerror(errno));
    fclose(af->f);
  } else if (fclose(af->f) != 0) {
    st = drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", af->tmp,
                     strerror(errno));
  } else if (rename(af->tmp, af->path) != 0) {
    st = drumca_fail(err, DRUMCA_EIO, "cannot rename %s to %s: %s", af->tmp,
                     af->path, strerror(errno));
  }
  if (st != DRUMCA_OK)
    unlink(af->tmp);
  else
    /* PATH.tmp is gone: nothing to remove, and its name (which begins
     * with PATH) is scratch for the directory's. */
    st = sync_dir(af->path, af->tmp, err);
  atomic_release(af);
  return st;
}

/* Gives up on the new content after a failed write: closes af->f, removes
 * PATH.tmp and frees the handle's memory. PATH is left exactly as it was.
 * Sets no error (the caller reports what went wrong, naming af->tmp if it
 * likes, before calling this) and cannot fail. Safe on an inert handle: one
 * whose open failed, or already committed or aborted. */
void drumca_atomic_abort(drumca_atomic_file *af) {
  if (af->f == NULL)
    return;
  fclose(af->f);
  unlink(af->tmp);
  atomic_release(af);
}

/* Installs a file another writer produced (PLplot, MPI-IO) as PATH: opens
 * TMP, fsyncs it (its bytes reach the disk before any name points at them),
 * renames it over PATH, then fsyncs PATH's directory, as
 * drumca_atomic_commit does for a file written through af->f. TMP and PATH
 * are the caller's; TMP need not be named PATH.tmp, but must be on PATH's
 * filesystem. The writer must have closed (or at least flushed) TMP.
 *
 * Returns DRUMCA_OK, or with err set: DRUMCA_ENOMEM ("out of memory
 * installing PATH"); DRUMCA_EIO "cannot open TMP: <strerror>" (a missing
 * TMP, or a symbolic link: never followed), "cannot install TMP: it is not
 * a regular file", "cannot sync TMP: <strerror>", "cannot rename TMP to PATH:
 * <strerror>" (PATH's directory missing, say). On each of these TMP is
 * removed (a TMP that could not be opened included: it is the caller's
 * unfinished file, and no one else's) and PATH keeps its old content. If
 * only the directory fsync fails ("cannot sync directory DIR (for PATH):
 * <strerror>"), PATH already holds the new content but the rename may not
 * survive a crash. */
drumca_status drumca_atomic_install(const char *tmp, const char *path,
                                    drumca_error *err) {
  /* Allocated before the rename, so that running out of memory leaves PATH
   * as it was rather than failing after the rename. */
  char *dir = malloc(strlen(path) + 1);
  if (dir == NULL) {
    unlink(tmp);
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory installing %s", path);
  }
  drumca_status st = DRUMCA_OK;
  /* Not through a link, and not blocking on a FIFO: what is installed is
   * the regular file the writer made. */
  const int fd = open(tmp, O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  struct stat sb;
  if (fd < 0) {
    st = drumca_fail(err, DRUMCA_EIO, "cannot open %s: %s", tmp,
                     strerror(errno));
  } else {
    if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode))
      st = drumca_fail(err, DRUMCA_EIO,
                       "cannot install %s: it is not a "
                       "regular file",
                       tmp);
    else if (fsync(fd) != 0)
      st = drumca_fail(err, DRUMCA_EIO, "cannot sync %s: %s", tmp,
                       strerror(errno));
    close(fd);
  }
  if (st == DRUMCA_OK && rename(tmp, path) != 0)
    st = drumca_fail(err, DRUMCA_EIO, "cannot rename %s to %s: %s", tmp, path,
                     strerror(errno));
  if (st != DRUMCA_OK)
    unlink(tmp);
  else
    st = sync_dir(path, dir, err);
  free(dir);
  return st;
}
