/*
 * npy.c: NumPy .npy writer and header reader (format 1.0), see npy.h.
 *
 * Invariant: the header we write is byte for byte the one numpy >= 1.23's
 * np.save writes for the same dtype and shape: the sorted dict, then the
 * spare spaces numpy reserves so the first dimension can grow to 21 digits,
 * then spaces and '\n' to a multiple of 64 bytes. Because of that reserve
 * the header's length does not depend on the row count, which is what lets
 * the stream writer rewrite its header in place on close. A whole-array
 * file at PATH only ever appears complete: it is built in PATH.tmp, synced
 * and renamed over PATH (atomic_file.h).
 */
#define _POSIX_C_SOURCE 200809L

#include "drumca/npy.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic_file.h"
#include "out_file.h"
#include "text_file.h"

/* The raw data is written as it lies in memory and labelled little-endian. */
#if defined(__BYTE_ORDER__) && defined(__ORDER_LITTLE_ENDIAN__)
#if __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "npy.c writes host-order data labelled '<': little-endian hosts only"
#endif
#endif

enum {
  NPY_MAGIC_LEN = 6,
  NPY_PREFIX_LEN = 10, /* magic, two version bytes, uint16 header length */
  NPY_ALIGN = 64,
  NPY_GROWTH_DIGITS = 21, /* numpy's GROWTH_AXIS_MAX_DIGITS */
  NPY_MAX_DIMS = 4,
  NPY_HEADER_CAP = 512 /* far above the longest header of <= 4 dims */
};

static const char npy_magic[NPY_MAGIC_LEN] = {'\x93', 'N', 'U', 'M', 'P', 'Y'};

static const char *npy_descr(drumca_npy_dtype dtype) {
  switch (dtype) {
  case DRUMCA_NPY_U8:
    return "|u1";
  case DRUMCA_NPY_F32:
    return "<f4";
  case DRUMCA_NPY_F64:
    return "<f8";
  }
  return NULL;
}

static size_t npy_itemsize(drumca_npy_dtype dtype) {
  switch (dtype) {
  case DRUMCA_NPY_U8:
    return 1;
  case DRUMCA_NPY_F32:
    return 4;
  case DRUMCA_NPY_F64:
    return 8;
  }
  return 0;
}

/* Bytes of data for shape, or 0 with *ok cleared on size_t overflow (a
 * zero-sized array is legitimate, hence the separate flag). */
static size_t npy_nbytes(drumca_npy_dtype dtype, const size_t *shape, int ndim,
                         int *ok) {
  size_t n = npy_itemsize(dtype);
  *ok = 1;
  for (int i = 0; i < ndim; i++) {
    if (shape[i] != 0 && n > SIZE_MAX / shape[i]) {
      *ok = 0;
      return 0;
    }
    n *= shape[i];
  }
  return n;
}

/* Formats the full header (prefix included) into buf, as numpy would.
 * Returns its length, or 0 if it does not fit (cannot happen for <= 4
 * dims, checked anyway since the result sizes a file region). */
static size_t npy_format_header(char *buf, size_t cap, drumca_npy_dtype dtype,
                                const size_t *shape, int ndim) {
  char dict[NPY_HEADER_CAP];
  size_t len = 0;
  int n = snprintf(dict, sizeof dict,
                   "{'descr': '%s', 'fortran_order': False, 'shape': (",
                   npy_descr(dtype));
  if (n < 0)
    return 0;
  len = (size_t)n;
  for (int i = 0; i < ndim; i++) {
    const char *sep = (i + 1 < ndim) ? ", " : (ndim == 1 ? "," : "");
    n = snprintf(dict + len, sizeof dict - len, "%zu%s", shape[i], sep);
    if (n < 0 || (size_t)n >= sizeof dict - len)
      return 0;
    len += (size_t)n;
  }
  n = snprintf(dict + len, sizeof dict - len, "), }");
  if (n < 0 || (size_t)n >= sizeof dict - len)
    return 0;
  len += (size_t)n;

  /* numpy's spare room for the first dimension to grow in place. */
  char digits[32];
  n = snprintf(digits, sizeof digits, "%zu", shape[0]);
  if (n < 0 || n > NPY_GROWTH_DIGITS)
    return 0;
  size_t spaces = (size_t)(NPY_GROWTH_DIGITS - n);

  /* numpy: padlen = 64 - ((10 + hlen) % 64), hlen counting the '\n'; so an
   * already aligned header still gets 64 spaces. Kept for identical bytes. */
  const size_t hlen = len + spaces + 1;
  spaces += NPY_ALIGN - (NPY_PREFIX_LEN + hlen) % NPY_ALIGN;
  const size_t total = NPY_PREFIX_LEN + len + spaces + 1;
  if (total > cap || total - NPY_PREFIX_LEN > UINT16_MAX)
    return 0;

  memcpy(buf, npy_magic, NPY_MAGIC_LEN);
  buf[6] = 1;
  buf[7] = 0;
  const size_t header_len = total - NPY_PREFIX_LEN;
  buf[8] = (char)(header_len & 0xffu);
  buf[9] = (char)(header_len >> 8);
  memcpy(buf + NPY_PREFIX_LEN, dict, len);
  memset(buf + NPY_PREFIX_LEN + len, ' ', spaces);
  buf[total - 1] = '\n';
  return total;
}

size_t drumca_npy_header(char *buf, size_t cap, drumca_npy_dtype dtype,
                         const size_t *shape, int ndim) {
  if (npy_descr(dtype) == NULL || ndim < 1 || ndim > NPY_MAX_DIMS)
    return 0;
  return npy_format_header(buf, cap, dtype, shape, ndim);
}

size_t drumca_npy_itemsize(drumca_npy_dtype dtype) {
  return npy_itemsize(dtype);
}

/* ------------------------------------------------------ whole arrays -- */

drumca_status drumca_npy_write(const char *path, drumca_npy_dtype dtype,
                               const void *data, const size_t *shape, int ndim,
                               drumca_error *err) {
  if (path == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "npy: no path given");
  if (npy_descr(dtype) == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "npy %s: unknown dtype %d", path,
                       (int)dtype);
  if (shape == NULL || ndim < 1 || ndim > NPY_MAX_DIMS)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "npy %s: %d dimensions (1 to %d supported)", path, ndim,
                       NPY_MAX_DIMS);
  int ok;
  const size_t nbytes = npy_nbytes(dtype, shape, ndim, &ok);
  if (!ok)
    return drumca_fail(err, DRUMCA_EINVAL, "npy %s: array size overflows",
                       path);
  if (nbytes > 0 && data == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "npy %s: no data given", path);

  char header[NPY_HEADER_CAP];
  const size_t hlen =
      npy_format_header(header, sizeof header, dtype, shape, ndim);
  if (hlen == 0)
    return drumca_fail(err, DRUMCA_EINVAL, "npy %s: header too long", path);

  drumca_atomic_file af;
  drumca_status st = drumca_atomic_open(&af, path, "wb", err);
  if (st != DRUMCA_OK)
    return st;
  if (fwrite(header, 1, hlen, af.f) != hlen ||
      (nbytes > 0 && fwrite(data, 1, nbytes, af.f) != nbytes)) {
    st = drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", af.tmp,
                     strerror(errno));
    drumca_atomic_abort(&af);
    return st;
  }
  return drumca_atomic_commit(&af, err);
}

/* ------------------------------------------------------------ stream -- */

struct drumca_npy_stream {
  FILE *f;
  char *path;
  size_t ncols;
  size_t rows;
  size_t header_len; /* fixed at open; close must write exactly as many */
};

static void stream_free(drumca_npy_stream *s) {
  free(s->path);
  free(s);
}

drumca_status drumca_npy_stream_open(const char *path, size_t ncols,
                                     drumca_npy_stream **out,
                                     drumca_error *err) {
  *out = NULL;
  drumca_status st;
  if (path == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "npy stream: no path given");
  if (ncols > SIZE_MAX / sizeof(float))
    return drumca_fail(err, DRUMCA_EINVAL,
                       "npy stream %s: %zu columns is too many", path, ncols);
  drumca_npy_stream *s = calloc(1, sizeof *s);
  const size_t n = strlen(path);
  char *copy = malloc(n + 1);
  if (s == NULL || copy == NULL) {
    free(s);
    free(copy);
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory opening %s", path);
  }
  memcpy(copy, path, n + 1);
  s->path = copy;
  s->ncols = ncols;

  char header[NPY_HEADER_CAP];
  const size_t shape[2] = {0, ncols};
  s->header_len =
      npy_format_header(header, sizeof header, DRUMCA_NPY_F32, shape, 2);
  if (s->header_len == 0) {
    st =
        drumca_fail(err, DRUMCA_EINVAL, "npy stream %s: header too long", path);
    stream_free(s);
    return st;
  }
  /* Not through a link (out_file.h): rho_y.npy is written in place. */
  st = drumca_out_open(path, DRUMCA_OUT_TRUNC, &s->f, err);
  if (st != DRUMCA_OK) {
    stream_free(s);
    return st;
  }
  if (fwrite(header, 1, s->header_len, s->f) != s->header_len ||
      fflush(s->f) != 0) {
    st = drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", path,
                     strerror(errno));
    fclose(s->f);
    stream_free(s);
    return st;
  }
  *out = s;
  return DRUMCA_OK;
}

/* Writes the header for the rows so far in place and returns to the end;
 * the header's length never changes (see the file comment). */
static int stream_write_header(drumca_npy_stream *s) {
  char header[NPY_HEADER_CAP];
  const size_t shape[2] = {s->rows, s->ncols};
  const size_t hlen =
      npy_format_header(header, sizeof header, DRUMCA_NPY_F32, shape, 2);
  if (hlen != s->header_len) {
    errno = EOVERFLOW;
    return -1;
  }
  if (fflush(s->f) != 0 || fseek(s->f, 0, SEEK_SET) != 0 ||
      fwrite(header, 1, hlen, s->f) != hlen || fflush(s->f) != 0 ||
      fseek(s->f, 0, SEEK_END) != 0)
    return -1;
  return 0;
}

drumca_status drumca_npy_stream_append(drumca_npy_stream *s, const float *row,
                                       drumca_error *err) {
  if (s == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "npy stream: append to NULL");
  if (s->ncols > 0 && row == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "npy stream %s: no row given",
                       s->path);
  if (s->ncols > 0 && fwrite(row, sizeof *row, s->ncols, s->f) != s->ncols)
    return drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", s->path,
                       strerror(errno));
  s->rows++;
  /* The row first, then the header that counts it: a reader (numpy.load
   * in the middle of a run) sees a valid array of the rows so far. */
  if (stream_write_header(s) != 0)
    return drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", s->path,
                       strerror(errno));
  return DRUMCA_OK;
}

drumca_status drumca_npy_stream_sync(drumca_npy_stream *s, drumca_error *err) {
  if (s == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "npy stream: sync of NULL");
  if (stream_write_header(s) != 0 || fsync(fileno(s->f)) != 0)
    return drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", s->path,
                       strerror(errno));
  return DRUMCA_OK;
}

/* The fixed part of the header dict our streams write, up to the row
 * count; the rest must be ", NCOLS), }" and padding. */
static const char stream_dict_prefix[] =
    "{'descr': '<f4', 'fortran_order': False, 'shape': (";

drumca_status drumca_npy_stream_open_append(const char *path, size_t ncols,
                                            size_t rows,
                                            drumca_npy_stream **out,
                                            drumca_error *err) {
  *out = NULL;
  if (path == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "npy stream: no path given");
  drumca_npy_stream *s = calloc(1, sizeof *s);
  const size_t n = strlen(path);
  char *copy = malloc(n + 1);
  if (s == NULL || copy == NULL) {
    free(s);
    free(copy);
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory opening %s", path);
  }
  memcpy(copy, path, n + 1);
  s->path = copy;
  s->ncols = ncols;
  s->rows = rows;
  char want[NPY_HEADER_CAP], have[NPY_HEADER_CAP];
  const size_t shape[2] = {0, ncols};
  s->header_len =
      npy_format_header(want, sizeof want, DRUMCA_NPY_F32, shape, 2);
  const size_t row_bytes = ncols * sizeof(float);
  if (s->header_len == 0 ||
      (ncols > 0 && rows > (SIZE_MAX - s->header_len) / row_bytes)) {
    stream_free(s);
    return drumca_fail(err, DRUMCA_EINVAL,
                       "npy stream %s: %zu rows of %zu is too many", path, rows,
                       ncols);
  }
  const size_t keep = s->header_len + rows * row_bytes;
  const drumca_status ost =
      drumca_out_open(path, DRUMCA_OUT_UPDATE, &s->f, err);
  if (ost != DRUMCA_OK) {
    stream_free(s);
    return ost;
  }
  struct stat sb;
  const char *why = NULL;
  if (fstat(fileno(s->f), &sb) != 0) {
    why = "its size cannot be read";
  } else if (fread(have, 1, s->header_len, s->f) != s->header_len) {
    why = "cannot read its header";
  } else if (memcmp(have, want, NPY_PREFIX_LEN) != 0 ||
             memcmp(have + NPY_PREFIX_LEN, stream_dict_prefix,
                    sizeof stream_dict_prefix - 1) != 0) {
    why = "not a float32 2-D stream of this program";
  } else {
    /* The row count, then exactly the column count we expect. */
    const char *p = have + NPY_PREFIX_LEN + sizeof stream_dict_prefix - 1;
    const char *end = have + s->header_len;
    while (p < end && *p >= '0' && *p <= '9')
      p++;
    char tail[64];
    snprintf(tail, sizeof tail, ", %zu), }", ncols);
    const size_t tlen = strlen(tail);
    if ((size_t)(end - p) < tlen || memcmp(p, tail, tlen) != 0)
      why = "its column count differs from the run's";
    else if ((uintmax_t)sb.st_size < keep)
      why = "it holds fewer rows than the checkpoint recorded";
  }
  if (why != NULL) {
    fclose(s->f);
    stream_free(s);
    return drumca_fail(err, DRUMCA_EFORMAT,
                       "cannot append to %s at row %zu: %s", path, rows, why);
  }
  /* Cut the rows written after the checkpoint, then make the header say
   * what the file holds, so it is a valid .npy again at once. */
  if (fflush(s->f) != 0 || ftruncate(fileno(s->f), (off_t)keep) != 0 ||
      stream_write_header(s) != 0 || fsync(fileno(s->f)) != 0) {
    const drumca_status st = drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s",
                                         path, strerror(errno));
    fclose(s->f);
    stream_free(s);
    return st;
  }
  *out = s;
  return DRUMCA_OK;
}

size_t drumca_npy_stream_rows(const drumca_npy_stream *s) {
  return s == NULL ? 0 : s->rows;
}

drumca_status drumca_npy_stream_close(drumca_npy_stream *s, drumca_error *err) {
  if (s == NULL)
    return DRUMCA_OK;
  drumca_status st = DRUMCA_OK;
  char header[NPY_HEADER_CAP];
  const size_t shape[2] = {s->rows, s->ncols};
  const size_t hlen =
      npy_format_header(header, sizeof header, DRUMCA_NPY_F32, shape, 2);
  if (hlen != s->header_len) {
    /* Cannot happen (numpy's growth room covers 21 digits); kept because
     * writing a longer header would overwrite the first row. */
    st = drumca_fail(err, DRUMCA_EIO,
                     "npy stream %s: header for %zu rows does not fit", s->path,
                     s->rows);
  } else if (fflush(s->f) != 0 || fseek(s->f, 0, SEEK_SET) != 0 ||
             fwrite(header, 1, hlen, s->f) != hlen || fflush(s->f) != 0 ||
             fsync(fileno(s->f)) != 0) {
    st = drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", s->path,
                     strerror(errno));
  }
  if (fclose(s->f) != 0 && st == DRUMCA_OK)
    st = drumca_fail(err, DRUMCA_EIO, "cannot close %s: %s", s->path,
                     strerror(errno));
  stream_free(s);
  return st;
}

/* ------------------------------------------------------------ reader -- */

/* A cursor over the header dict text. Every read checks p < end, so any
 * byte string is safe to parse. */
typedef struct npy_cursor {
  const char *p, *end;
} npy_cursor;

static void skip_space(npy_cursor *c) {
  while (c->p < c->end &&
         (*c->p == ' ' || *c->p == '\t' || *c->p == '\n' || *c->p == '\r'))
    c->p++;
}

static int expect(npy_cursor *c, char ch) {
  skip_space(c);
  if (c->p < c->end && *c->p == ch) {
    c->p++;
    return 1;
  }
  return 0;
}

/* A quoted Python string without escapes (none of our keys or values need
 * them), returned as a pointer into the header and a length. */
static int parse_string(npy_cursor *c, const char **s, size_t *len) {
  skip_space(c);
  if (c->p >= c->end || (*c->p != '\'' && *c->p != '"'))
    return 0;
  const char q = *c->p++;
  const char *start = c->p;
  while (c->p < c->end && *c->p != q) {
    if (*c->p == '\\' || *c->p == '\n')
      return 0;
    c->p++;
  }
  if (c->p >= c->end)
    return 0;
  *s = start;
  *len = (size_t)(c->p - start);
  c->p++;
  return 1;
}

static int str_is(const char *s, size_t len, const char *lit) {
  return strlen(lit) == len && memcmp(s, lit, len) == 0;
}

static int parse_size(npy_cursor *c, size_t *out) {
  skip_space(c);
  if (c->p >= c->end || *c->p < '0' || *c->p > '9')
    return 0;
  size_t v = 0;
  while (c->p < c->end && *c->p >= '0' && *c->p <= '9') {
    const size_t d = (size_t)(*c->p - '0');
    if (v > (SIZE_MAX - d) / 10)
      return 0;
    v = v * 10 + d;
    c->p++;
  }
  *out = v;
  return 1;
}

/* A tuple of up to NPY_MAX_DIMS non-negative ints, Python syntax: "()",
 * "(5,)", "(3, 4)", a trailing comma allowed. */
static int parse_shape(npy_cursor *c, size_t shape[NPY_MAX_DIMS], int *ndim) {
  if (!expect(c, '('))
    return 0;
  int n = 0;
  if (expect(c, ')')) {
    *ndim = 0;
    return 1;
  }
  for (;;) {
    if (n == NPY_MAX_DIMS || !parse_size(c, &shape[n]))
      return 0;
    n++;
    const int comma = expect(c, ',');
    if (expect(c, ')')) {
      /* (5) is an int in Python, not a tuple; one element needs "(5,)". */
      if (n == 1 && !comma)
        return 0;
      break;
    }
    if (!comma)
      return 0;
  }
  *ndim = n;
  return 1;
}

static int parse_bool(npy_cursor *c, int *out) {
  skip_space(c);
  const size_t left = (size_t)(c->end - c->p);
  if (left >= 4 && memcmp(c->p, "True", 4) == 0) {
    c->p += 4;
    *out = 1;
    return 1;
  }
  if (left >= 5 && memcmp(c->p, "False", 5) == 0) {
    c->p += 5;
    *out = 0;
    return 1;
  }
  return 0;
}

/* Parses the dict; returns NULL or a static description of what is wrong. */
static const char *parse_dict(npy_cursor *c, drumca_npy_dtype *dtype,
                              size_t shape[NPY_MAX_DIMS], int *ndim) {
  int have_descr = 0, have_order = 0, have_shape = 0;
  if (!expect(c, '{'))
    return "header is not a dict";
  for (;;) {
    if (expect(c, '}'))
      break;
    const char *key;
    size_t klen;
    if (!parse_string(c, &key, &klen) || !expect(c, ':'))
      return "malformed header dict";
    if (str_is(key, klen, "descr")) {
      const char *v;
      size_t vlen;
      if (have_descr++ || !parse_string(c, &v, &vlen))
        return "malformed descr";
      if (str_is(v, vlen, "|u1") || str_is(v, vlen, "<u1") ||
          str_is(v, vlen, ">u1") || str_is(v, vlen, "u1"))
        *dtype = DRUMCA_NPY_U8;
      else if (str_is(v, vlen, "<f4"))
        *dtype = DRUMCA_NPY_F32;
      else if (str_is(v, vlen, "<f8"))
        *dtype = DRUMCA_NPY_F64;
      else
        return "unsupported dtype (need |u1, <f4 or <f8)";
    } else if (str_is(key, klen, "fortran_order")) {
      int fortran;
      if (have_order++ || !parse_bool(c, &fortran))
        return "malformed fortran_order";
      if (fortran)
        return "array is in Fortran order, not C order";
    } else if (str_is(key, klen, "shape")) {
      if (have_shape++ || !parse_shape(c, shape, ndim))
        return "malformed shape (a tuple of up to 4 ints)";
    } else {
      return "unknown key in header dict";
    }
    if (!expect(c, ',')) {
      if (!expect(c, '}'))
        return "malformed header dict";
      break;
    }
  }
  if (!have_descr || !have_order || !have_shape)
    return "header dict lacks descr, fortran_order or shape";
  skip_space(c);
  if (c->p != c->end)
    return "trailing bytes after header dict";
  return NULL;
}

/* The checks on a header's text (hlen bytes, NUL-terminated) common to
 * the file and the memory reader: the dict, its dtype and shape. */
static drumca_status header_text(const char *name, const char *text,
                                 size_t hlen, drumca_npy_dtype *dt,
                                 size_t shp[NPY_MAX_DIMS], int *nd,
                                 drumca_error *err) {
  if (hlen == 0 || text[hlen - 1] != '\n')
    return drumca_fail(err, DRUMCA_EFORMAT,
                       "%s: .npy header does not end in a newline", name);
  npy_cursor c = {text, text + hlen};
  const char *why = parse_dict(&c, dt, shp, nd);
  if (why == NULL && *nd < 1)
    why = "0-dimensional arrays are not supported";
  if (why != NULL)
    return drumca_fail(err, DRUMCA_EFORMAT, "%s: %s", name, why);
  return DRUMCA_OK;
}

drumca_status drumca_npy_parse_header(const void *buf, size_t len,
                                      const char *name, drumca_npy_dtype *dtype,
                                      size_t shape[4], int *ndim,
                                      size_t *data_offset, drumca_error *err) {
  const unsigned char *b = buf;
  if (len < NPY_PREFIX_LEN)
    return drumca_fail(err, DRUMCA_EFORMAT, "%s: not a .npy file (truncated)",
                       name);
  if (memcmp(b, npy_magic, NPY_MAGIC_LEN) != 0)
    return drumca_fail(err, DRUMCA_EFORMAT, "%s: not a .npy file (bad magic)",
                       name);
  if (b[6] != 1 || b[7] != 0)
    return drumca_fail(err, DRUMCA_EFORMAT,
                       "%s: .npy format version %u.%u (only 1.0 is supported)",
                       name, (unsigned)b[6], (unsigned)b[7]);
  const size_t hlen = (size_t)b[8] | ((size_t)b[9] << 8);
  if (len - NPY_PREFIX_LEN < hlen)
    return drumca_fail(err, DRUMCA_EFORMAT, "%s: .npy header truncated", name);
  char *text = malloc(hlen + 1);
  if (text == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory reading %s", name);
  memcpy(text, b + NPY_PREFIX_LEN, hlen);
  text[hlen] = '\0';
  drumca_npy_dtype dt = DRUMCA_NPY_U8;
  size_t shp[NPY_MAX_DIMS] = {0, 0, 0, 0};
  int nd = 0;
  const drumca_status st = header_text(name, text, hlen, &dt, shp, &nd, err);
  free(text);
  if (st != DRUMCA_OK)
    return st;
  *dtype = dt;
  for (int i = 0; i < NPY_MAX_DIMS; i++)
    shape[i] = i < nd ? shp[i] : 0;
  *ndim = nd;
  *data_offset = NPY_PREFIX_LEN + hlen;
  return DRUMCA_OK;
}

drumca_status drumca_npy_read_header(const char *path, drumca_npy_dtype *dtype,
                                     size_t shape[4], int *ndim,
                                     size_t *data_offset, drumca_error *err) {
  if (path == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "npy: no path given");
  FILE *f = NULL;
  drumca_status st = drumca_open_regular(path, NULL, &f, err);
  if (st != DRUMCA_OK)
    return st;
  char *text = NULL;
  unsigned char prefix[NPY_PREFIX_LEN];
  if (fread(prefix, 1, sizeof prefix, f) != sizeof prefix) {
    st = ferror(f) ? drumca_fail(err, DRUMCA_EIO, "cannot read %s: %s", path,
                                 strerror(errno))
                   : drumca_fail(err, DRUMCA_EFORMAT,
                                 "%s: not a .npy file (truncated)", path);
    goto done;
  }
  if (memcmp(prefix, npy_magic, NPY_MAGIC_LEN) != 0) {
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: not a .npy file (bad magic)",
                     path);
    goto done;
  }
  if (prefix[6] != 1 || prefix[7] != 0) {
    st = drumca_fail(err, DRUMCA_EFORMAT,
                     "%s: .npy format version %u.%u (only 1.0 is supported)",
                     path, (unsigned)prefix[6], (unsigned)prefix[7]);
    goto done;
  }
  const size_t hlen = (size_t)prefix[8] | ((size_t)prefix[9] << 8);
  text = malloc(hlen + 1);
  if (text == NULL) {
    st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory reading %s", path);
    goto done;
  }
  if (fread(text, 1, hlen, f) != hlen) {
    st = ferror(f) ? drumca_fail(err, DRUMCA_EIO, "cannot read %s: %s", path,
                                 strerror(errno))
                   : drumca_fail(err, DRUMCA_EFORMAT,
                                 "%s: .npy header truncated", path);
    goto done;
  }
  text[hlen] = '\0';
  drumca_npy_dtype dt = DRUMCA_NPY_U8;
  size_t shp[NPY_MAX_DIMS] = {0, 0, 0, 0};
  int nd = 0;
  st = header_text(path, text, hlen, &dt, shp, &nd, err);
  if (st != DRUMCA_OK)
    goto done;

  int ok;
  const size_t nbytes = npy_nbytes(dt, shp, nd, &ok);
  const size_t offset = NPY_PREFIX_LEN + hlen;
  struct stat sb;
  if (fstat(fileno(f), &sb) != 0) {
    st = drumca_fail(err, DRUMCA_EIO, "cannot stat %s: %s", path,
                     strerror(errno));
    goto done;
  }
  if (!ok || nbytes > SIZE_MAX - offset) {
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: array size overflows", path);
    goto done;
  }
  /* A regular file must hold all the data the header promises. */
  if (S_ISREG(sb.st_mode) &&
      (sb.st_size < 0 || (uintmax_t)sb.st_size < offset + nbytes)) {
    st = drumca_fail(err, DRUMCA_EFORMAT,
                     "%s: truncated: %jd bytes, the header needs %zu", path,
                     (intmax_t)sb.st_size, offset + nbytes);
    goto done;
  }

  if (dtype != NULL)
    *dtype = dt;
  if (shape != NULL)
    for (int i = 0; i < NPY_MAX_DIMS; i++)
      shape[i] = i < nd ? shp[i] : 0;
  if (ndim != NULL)
    *ndim = nd;
  if (data_offset != NULL)
    *data_offset = offset;

done:
  free(text);
  fclose(f);
  return st;
}
