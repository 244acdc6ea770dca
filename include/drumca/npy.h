/*
 * npy.h: NumPy .npy files (format version 1.0), written by hand: a magic
 * string, a little-endian header dict padded to a multiple of 64 bytes, the
 * raw C-order data.
 *
 * Whole-array writers write to PATH.tmp, fsync and rename, so an existing
 * file at PATH is either kept or replaced whole, never left half-written.
 */
#ifndef DRUMCA_NPY_H
#define DRUMCA_NPY_H

#include <stddef.h>
#include <stdint.h>

#include "drumca/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum drumca_npy_dtype {
  DRUMCA_NPY_U8,  /* '|u1' */
  DRUMCA_NPY_F32, /* '<f4' */
  DRUMCA_NPY_F64  /* '<f8' */
} drumca_npy_dtype;

/* Writes an array of `ndim` (1..4) dimensions `shape` from `data` (C order).
 * Returns DRUMCA_OK, or DRUMCA_EIO naming the path and the system error. */
drumca_status drumca_npy_write(const char *path, drumca_npy_dtype dtype,
                               const void *data, const size_t *shape, int ndim,
                               drumca_error *err);

/* The header drumca_npy_write puts before the data, into buf (cap bytes;
 * DRUMCA_NPY_HEADER_MAX always suffices). Returns its length, or 0 for a
 * bad dtype or ndim. For writers that place the data themselves (dist.h). */
#define DRUMCA_NPY_HEADER_MAX 4096
size_t drumca_npy_header(char *buf, size_t cap, drumca_npy_dtype dtype,
                         const size_t *shape, int ndim);

/* Bytes of one element of dtype. */
size_t drumca_npy_itemsize(drumca_npy_dtype dtype);

/* A 2-D float32 array (rows, ncols) written a row at a time, for data whose
 * row count is not known ahead (the samples of a run). The header reserves
 * room for any row count and always counts the rows appended. */
typedef struct drumca_npy_stream drumca_npy_stream;

/* Creates (truncating) `path`, the stream in *out. DRUMCA_OK, or with
 * *out NULL and err set: DRUMCA_EINVAL, DRUMCA_ENOMEM, DRUMCA_EIO (also
 * when path is a symbolic link, never followed, or not a regular file:
 * nothing changed). */
drumca_status drumca_npy_stream_open(const char *path, size_t ncols,
                                     drumca_npy_stream **out,
                                     drumca_error *err);

/* Appends one row of ncols values and rewrites the header for it (not
 * fsynced: drumca_npy_stream_sync makes the rows durable), so the file is
 * a valid .npy of the rows so far after every append. DRUMCA_EIO on a
 * write error. */
drumca_status drumca_npy_stream_append(drumca_npy_stream *s, const float *row,
                                       drumca_error *err);

/* Reopens a stream this program wrote, to continue it after row `rows`
 * (resuming a run): checks that the file is a '<f4' 2-D stream of ncols
 * columns with our header length and at least `rows` rows, cuts what lies
 * after them, and rewrites the header for `rows`; the stream into *out.
 * On failure *out is NULL and err set: DRUMCA_EIO (cannot open or write),
 * DRUMCA_EFORMAT (absent, a symbolic link (never followed), not a regular
 * file, not such a file, or too short: nothing changed). */
drumca_status drumca_npy_stream_open_append(const char *path, size_t ncols,
                                            size_t rows,
                                            drumca_npy_stream **out,
                                            drumca_error *err);

/* Makes the rows so far durable: rewrites the header for them (so the file
 * is a valid .npy as it stands), flushes and fsyncs. DRUMCA_EIO on failure. */
drumca_status drumca_npy_stream_sync(drumca_npy_stream *s, drumca_error *err);

/* Rows appended so far. */
size_t drumca_npy_stream_rows(const drumca_npy_stream *s);

/* Writes the final row count into the header, flushes, fsyncs and closes;
 * frees s in every case. DRUMCA_EIO on failure. NULL is a no-op. */
drumca_status drumca_npy_stream_close(drumca_npy_stream *s, drumca_error *err);

/* Reads the header of an .npy file: dtype, ndim and shape (up to 4 dims),
 * and the data offset. DRUMCA_EIO if unreadable, DRUMCA_EFORMAT if not a
 * version 1.0 .npy of a supported dtype in C order. */
drumca_status drumca_npy_read_header(const char *path, drumca_npy_dtype *dtype,
                                     size_t shape[4], int *ndim,
                                     size_t *data_offset, drumca_error *err);

/* The header of an .npy file held in memory (buf, len bytes: the file or
 * at least its header), with drumca_npy_read_header's checks; name labels
 * the messages. DRUMCA_EFORMAT when buf does not start with such a header
 * (the data after it is not looked at), DRUMCA_ENOMEM. */
drumca_status drumca_npy_parse_header(const void *buf, size_t len,
                                      const char *name, drumca_npy_dtype *dtype,
                                      size_t shape[4], int *ndim,
                                      size_t *data_offset, drumca_error *err);

#ifdef __cplusplus
}
#endif

#endif
