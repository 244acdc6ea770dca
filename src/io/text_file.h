/*
 * text_file.h (private to drumca's libraries): the one reader of a whole
 * text file, for run.json and the CSV tables (runinfo.c, the criteria, the
 * plot module's tables), and the one reader of a whole JSON file (run.json
 * wherever it is read: resume, criteria, plot, sweep, reproduce).
 */
#ifndef DRUMCA_IO_TEXT_FILE_H
#define DRUMCA_IO_TEXT_FILE_H

#include <stddef.h>

#include "drumca/status.h"

/* Reads the whole file at path, of any size, into *out: malloc'd and
 * NUL-terminated, the caller frees it; *len (when len is not NULL) is its
 * length without the NUL. Returns DRUMCA_EIO when the file cannot be
 * opened or read, DRUMCA_ENOMEM, or DRUMCA_EFORMAT ("PATH: not a text
 * file") when it holds a NUL byte; *out is then NULL. */
drumca_status drumca_read_text_file(const char *path, char **out, size_t *len,
                                    drumca_error *err);

struct cJSON;

/* Reads the whole JSON file at path, of any size, into *out (cJSON_Delete
 * it). DRUMCA_EIO, DRUMCA_ENOMEM, or DRUMCA_EFORMAT ("PATH: not valid
 * JSON", or not a text file); *out is then NULL. */
drumca_status drumca_read_json_file(const char *path, struct cJSON **out,
                                    drumca_error *err);

#endif
