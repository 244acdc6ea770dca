/*
 * text_file.h (private to drumca's libraries): the one reader of a whole
 * text file, for run.json and the CSV tables (runinfo.c, the criteria, the
 * plot module's tables), the one reader of a whole JSON file (run.json
 * wherever it is read: resume, criteria, plot, sweep, reproduce), and the
 * one way every reader of drumca opens a file (drumca_open_regular).
 */
#ifndef DRUMCA_IO_TEXT_FILE_H
#define DRUMCA_IO_TEXT_FILE_H

#include <stddef.h>
#include <stdio.h>

#include "drumca/status.h"

/* Opens path for reading without ever blocking, and refuses at once what is
 * not a regular file: open(2) of a FIFO waits for a writer, a read of one
 * (or of a device, a socket) may wait forever, and a directory reads as
 * nothing. On success *out is a stream ("rb", close-on-exec, reads
 * blocking again as for any file) that the caller fcloses. Otherwise *out
 * is NULL and it returns DRUMCA_EIO ("cannot open PATH: REASON") or
 * DRUMCA_EFORMAT ("PATH is not a regular file (a FIFO)"); after DRUMCA_EIO
 * errno is the failed call's. what, when not
 * NULL, names the file in the message: "cannot read WHAT 'PATH': REASON",
 * "WHAT 'PATH' is not a regular file (a FIFO)". */
drumca_status drumca_open_regular(const char *path, const char *what,
                                  FILE **out, drumca_error *err);

/* Reads the whole file at path, of any size, into *out: malloc'd and
 * NUL-terminated, the caller frees it; *len (when len is not NULL) is its
 * length without the NUL. Returns DRUMCA_EIO when the file cannot be
 * opened or read, DRUMCA_ENOMEM, or DRUMCA_EFORMAT when it is not a regular
 * file (drumca_open_regular) or holds a NUL byte ("PATH: not a text
 * file"); *out is then NULL. */
drumca_status drumca_read_text_file(const char *path, char **out, size_t *len,
                                    drumca_error *err);

struct cJSON;

/* Reads the whole JSON file at path, of any size, into *out (cJSON_Delete
 * it). DRUMCA_EIO, DRUMCA_ENOMEM, or DRUMCA_EFORMAT ("PATH: not valid
 * JSON", or not a text file); *out is then NULL. */
drumca_status drumca_read_json_file(const char *path, struct cJSON **out,
                                    drumca_error *err);

#endif
