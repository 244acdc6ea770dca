/*
 * out_file.h (private to drumca's libraries and program): the one way a
 * file in a run, sweep or reproduce directory is opened for writing, so
 * that no write, truncation or append goes through a link drumca did not
 * make (docs/reliability.md, "No link followed"). Every open uses
 * O_NOFOLLOW: a symbolic link in place of the file (dangling or not) is
 * refused, never written through to its target. A temporary file is also
 * created with O_EXCL, after a stale one of ours (a regular file) is
 * unlinked: unlink(2) removes a name, never what a link points at, and
 * O_EXCL fails on whatever else took the name in between. A FIFO or any
 * other file that is not regular is refused at once (the open does not
 * block).
 *
 * Users: atomic_file.c (every PATH.tmp), npy.c and timeseries.c (the
 * streams), run/run_open.c (the resume's timeseries.csv), dist_io.c and
 * dist_checkpoint.c (the MPI-IO temp files), the program's logs
 * (cli/children.c, cli/cmd_reproduce.c).
 */
#ifndef DRUMCA_IO_OUT_FILE_H
#define DRUMCA_IO_OUT_FILE_H

#include <stdio.h>

#include "drumca/status.h"

typedef enum drumca_out_how {
  DRUMCA_OUT_TRUNC,  /* create or truncate ("wb") */
  DRUMCA_OUT_APPEND, /* create or append ("ab") */
  DRUMCA_OUT_UPDATE  /* an existing file, read and written ("r+b") */
} drumca_out_how;

/* Opens path as `how` says, never through a symbolic link, into *f (the
 * caller fcloses it). Returns DRUMCA_OK, or with *f NULL and err set:
 * "cannot create|open PATH: it is a symbolic link (drumca writes through
 * no link)", "...: it is a directory", "...: it is not a regular file"
 * (nothing changed), or "...: <strerror>"; the status is DRUMCA_EIO, but
 * DRUMCA_EFORMAT for DRUMCA_OUT_UPDATE of a missing file or of something
 * in the way (the caller expected its own file there). errno is left as
 * the failed call set it. A run refuses such a directory before this
 * (drumca_rundir_check_outputs, exit 2); here it is what a link made in
 * the meantime meets. */
drumca_status drumca_out_open(const char *path, drumca_out_how how, FILE **f,
                              drumca_error *err);

/* Creates the temporary file path afresh: a regular file of that name (a
 * stale temp of ours) is unlinked first, then path is created with
 * O_CREAT | O_EXCL | O_NOFOLLOW, so what is opened is always a new file
 * of this process. *fd is its descriptor, open for writing (the caller
 * closes it). Returns DRUMCA_OK, or with *fd -1 and err set, DRUMCA_EIO:
 * "cannot create PATH: it is a symbolic link ..." (or a directory, or not
 * a regular file: left where it is, not ours), else "...: <strerror>";
 * errno is left as the failed call set it. */
drumca_status drumca_out_temp(const char *path, int *fd, drumca_error *err);

/* DRUMCA_OK when nothing is at path or a regular file is; otherwise
 * DRUMCA_EINVAL "PATH is a symbolic link: drumca writes through no link;
 * remove it first" (or "is a directory" / "is not a regular file" ...).
 * Looks only (lstat), writes nothing. */
drumca_status drumca_out_check(const char *path, drumca_error *err);

#endif
