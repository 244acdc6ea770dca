/*
 * test_npy.c: the .npy writers and header reader against bytes written out
 * by hand from what numpy 1.24's np.save produces, and the reader against
 * malformed files (it must reject them, never crash: run it under ASan).
 */
#define _XOPEN_SOURCE 700

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "drumca/npy.h"
#include "tempdir.h"

/* ------------------------------------------------------------ helpers -- */

typedef tempdir_fixture fixture;

static int setup(void **state) { return tempdir_setup(state, "npy"); }
static int teardown(void **state) { return tempdir_teardown(state); }

static void path_in(const fixture *fx, const char *name, char *out,
                    size_t cap) {
  const int n = snprintf(out, cap, "%s/%s", fx->dir, name);
  assert_true(n > 0 && (size_t)n < cap);
}

/* Reads a whole file; *len gets its size. Caller frees. */
static unsigned char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  unsigned char *buf = NULL;
  size_t n = 0, cap = 0;
  for (;;) {
    if (n == cap) {
      cap = cap ? 2 * cap : 4096;
      buf = realloc(buf, cap);
      assert_non_null(buf);
    }
    const size_t got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (got == 0)
      break;
  }
  fclose(f);
  *len = n;
  return buf;
}

static void spit(const char *path, const void *data, size_t len) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(data, 1, len, f), len);
  assert_int_equal(fclose(f), 0);
}

/* numpy's header: prefix, dict, spaces, '\n', `total` bytes in all. */
static void expect_header(const unsigned char *got, size_t got_len,
                          const char *dict, size_t total) {
  assert_true(got_len >= total);
  assert_int_equal(total % 64, 0);
  const unsigned char prefix[8] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
  assert_memory_equal(got, prefix, 8);
  assert_int_equal(got[8] | (got[9] << 8), total - 10);
  const size_t dlen = strlen(dict);
  assert_memory_equal(got + 10, dict, dlen);
  for (size_t i = 10 + dlen; i < total - 1; i++)
    assert_int_equal(got[i], ' ');
  assert_int_equal(got[total - 1], '\n');
}

/* ------------------------------------------------------ whole arrays -- */

static void test_f32_2d_bytes(void **state) {
  const fixture *fx = *state;
  char path[256];
  path_in(fx, "a.npy", path, sizeof path);
  float data[12];
  for (int i = 0; i < 12; i++)
    data[i] = (float)i * 0.25f;
  const size_t shape[2] = {3, 4};
  drumca_error err = {{0}};
  assert_int_equal(drumca_npy_write(path, DRUMCA_NPY_F32, data, shape, 2, &err),
                   DRUMCA_OK);
  size_t len;
  unsigned char *got = slurp(path, &len);
  /* np.save(np.zeros((3, 4), np.float32)), numpy 1.24. */
  static const char want[] =
      "\x93NUMPY\x01\x00\x76\x00"
      "{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }"
      "                                                          \n";
  assert_int_equal(sizeof want - 1, 128);
  assert_int_equal(len, 128 + sizeof data);
  assert_memory_equal(got, want, 128);
  assert_memory_equal(got + 128, data, sizeof data);
  free(got);

  /* No temp file is left behind. */
  char tmp[300];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  assert_int_equal(access(tmp, F_OK), -1);
}

static void test_1d_and_u8_and_f64_headers(void **state) {
  const fixture *fx = *state;
  char path[256];
  drumca_error err = {{0}};
  size_t len;

  path_in(fx, "v.npy", path, sizeof path);
  const float v[5] = {0, 0.5f, 1, 1.5f, 2};
  const size_t s1[1] = {5};
  assert_int_equal(drumca_npy_write(path, DRUMCA_NPY_F32, v, s1, 1, &err),
                   DRUMCA_OK);
  unsigned char *got = slurp(path, &len);
  expect_header(got, len,
                "{'descr': '<f4', 'fortran_order': False, 'shape': (5,), }",
                128);
  assert_int_equal(len, 128 + sizeof v);
  assert_memory_equal(got + 128, v, sizeof v);
  free(got);

  path_in(fx, "u.npy", path, sizeof path);
  uint8_t u[24];
  for (int i = 0; i < 24; i++)
    u[i] = (uint8_t)(i % 3);
  const size_t s3[3] = {2, 3, 4};
  assert_int_equal(drumca_npy_write(path, DRUMCA_NPY_U8, u, s3, 3, &err),
                   DRUMCA_OK);
  got = slurp(path, &len);
  expect_header(got, len,
                "{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3, "
                "4), }",
                128);
  assert_int_equal(len, 128 + sizeof u);
  assert_memory_equal(got + 128, u, sizeof u);
  free(got);

  path_in(fx, "d.npy", path, sizeof path);
  double d[12];
  for (int i = 0; i < 12; i++)
    d[i] = -1.0 / (i + 1);
  const size_t s4[4] = {2, 1, 3, 2};
  assert_int_equal(drumca_npy_write(path, DRUMCA_NPY_F64, d, s4, 4, &err),
                   DRUMCA_OK);
  got = slurp(path, &len);
  expect_header(got, len,
                "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 1, 3, "
                "2), }",
                128);
  assert_int_equal(len, 128 + sizeof d);
  assert_memory_equal(got + 128, d, sizeof d);
  free(got);
}

/* When magic + length + dict + growth spaces + '\n' is already a multiple of
 * 64, numpy still pads with 64 more spaces: (0, 1e16, 1e19) float64 gives a
 * 192-byte header (checked against numpy 1.24). */
static void test_header_alignment_edge(void **state) {
  const fixture *fx = *state;
  char path[256];
  path_in(fx, "edge.npy", path, sizeof path);
  const size_t shape[3] = {0, 10000000000000000u, 10000000000000000000u};
  drumca_error err = {{0}};
  assert_int_equal(drumca_npy_write(path, DRUMCA_NPY_F64, NULL, shape, 3, &err),
                   DRUMCA_OK);
  size_t len;
  unsigned char *got = slurp(path, &len);
  assert_int_equal(len, 192);
  expect_header(got, len,
                "{'descr': '<f8', 'fortran_order': False, 'shape': (0, "
                "10000000000000000, 10000000000000000000), }",
                192);
  free(got);

  drumca_npy_dtype dt;
  size_t sh[4];
  int nd;
  size_t off;
  assert_int_equal(drumca_npy_read_header(path, &dt, sh, &nd, &off, &err),
                   DRUMCA_OK);
  assert_int_equal(dt, DRUMCA_NPY_F64);
  assert_int_equal(nd, 3);
  assert_true(sh[0] == 0 && sh[1] == shape[1] && sh[2] == shape[2]);
  assert_int_equal(off, 192);
}

static void test_write_rejects_bad_args(void **state) {
  const fixture *fx = *state;
  char path[256];
  path_in(fx, "bad.npy", path, sizeof path);
  const float v[1] = {0};
  const size_t s[5] = {1, 1, 1, 1, 1};
  drumca_error err = {{0}};
  assert_int_equal(drumca_npy_write(path, DRUMCA_NPY_F32, v, s, 0, &err),
                   DRUMCA_EINVAL);
  assert_int_equal(drumca_npy_write(path, DRUMCA_NPY_F32, v, s, 5, &err),
                   DRUMCA_EINVAL);
  const size_t huge[2] = {SIZE_MAX / 2, 3};
  assert_int_equal(drumca_npy_write(path, DRUMCA_NPY_F32, v, huge, 2, &err),
                   DRUMCA_EINVAL);
  assert_int_equal(drumca_npy_write(path, DRUMCA_NPY_F32, NULL, s, 1, &err),
                   DRUMCA_EINVAL);
  assert_int_equal(access(path, F_OK), -1);
}

static void test_write_into_missing_dir(void **state) {
  const fixture *fx = *state;
  char path[256];
  path_in(fx, "no/such/dir/a.npy", path, sizeof path);
  const float v[2] = {1, 2};
  const size_t s[1] = {2};
  drumca_error err = {{0}};
  assert_int_equal(drumca_npy_write(path, DRUMCA_NPY_F32, v, s, 1, &err),
                   DRUMCA_EIO);
  assert_non_null(strstr(err.msg, path));
  assert_non_null(strstr(err.msg, "No such file or directory"));
}

static void test_failed_write_keeps_existing_file(void **state) {
  const fixture *fx = *state;
  char path[256], tmp[300];
  path_in(fx, "keep.npy", path, sizeof path);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  spit(path, "old contents", 12);
  /* A directory where the temp file should go makes fopen fail. */
  assert_int_equal(mkdir(tmp, 0700), 0);

  const float v[2] = {1, 2};
  const size_t s[1] = {2};
  drumca_error err = {{0}};
  assert_int_equal(drumca_npy_write(path, DRUMCA_NPY_F32, v, s, 1, &err),
                   DRUMCA_EIO);
  assert_non_null(strstr(err.msg, path));

  size_t len;
  unsigned char *got = slurp(path, &len);
  assert_int_equal(len, 12);
  assert_memory_equal(got, "old contents", 12);
  free(got);
  struct stat sb;
  assert_int_equal(stat(tmp, &sb), 0);
  assert_true(S_ISDIR(sb.st_mode));
  assert_int_equal(rmdir(tmp), 0);

  /* With the obstacle gone the same write replaces the file whole. */
  assert_int_equal(drumca_npy_write(path, DRUMCA_NPY_F32, v, s, 1, &err),
                   DRUMCA_OK);
  got = slurp(path, &len);
  assert_int_equal(len, 128 + sizeof v);
  free(got);
}

/* ------------------------------------------------------------ stream -- */

static void test_stream_zero_rows(void **state) {
  const fixture *fx = *state;
  char path[256];
  path_in(fx, "s0.npy", path, sizeof path);
  drumca_error err = {{0}};
  drumca_npy_stream *s;
  assert_int_equal(drumca_npy_stream_open(path, 7, &s, &err), DRUMCA_OK);
  assert_non_null(s);
  assert_int_equal(drumca_npy_stream_rows(s), 0);
  assert_int_equal(drumca_npy_stream_close(s, &err), DRUMCA_OK);
  size_t len;
  unsigned char *got = slurp(path, &len);
  assert_int_equal(len, 128);
  expect_header(got, len,
                "{'descr': '<f4', 'fortran_order': False, 'shape': (0, 7), }",
                128);
  free(got);
}

static void test_stream_three_rows(void **state) {
  const fixture *fx = *state;
  char path[256];
  path_in(fx, "s3.npy", path, sizeof path);
  drumca_error err = {{0}};
  drumca_npy_stream *s;
  assert_int_equal(drumca_npy_stream_open(path, 4, &s, &err), DRUMCA_OK);
  assert_non_null(s);
  float rows[3][4];
  for (int r = 0; r < 3; r++) {
    for (int c = 0; c < 4; c++)
      rows[r][c] = (float)(r * 10 + c);
    assert_int_equal(drumca_npy_stream_append(s, rows[r], &err), DRUMCA_OK);
    assert_int_equal(drumca_npy_stream_rows(s), (size_t)r + 1);
    /* Read while still open (a run in progress): the rows so far. */
    drumca_npy_dtype odt;
    size_t osh[4], ooff;
    int ond;
    assert_int_equal(drumca_npy_read_header(path, &odt, osh, &ond, &ooff, &err),
                     DRUMCA_OK);
    assert_int_equal(osh[0], (size_t)r + 1);
    assert_int_equal(osh[1], 4);
    size_t now;
    unsigned char *part = slurp(path, &now);
    assert_int_equal(now, 128 + (size_t)(r + 1) * sizeof rows[0]);
    free(part);
  }
  assert_int_equal(drumca_npy_stream_close(s, &err), DRUMCA_OK);
  size_t len;
  unsigned char *got = slurp(path, &len);
  /* The same bytes np.save writes for the finished (3, 4) array. */
  static const char want[] =
      "\x93NUMPY\x01\x00\x76\x00"
      "{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }"
      "                                                          \n";
  assert_int_equal(len, 128 + sizeof rows);
  assert_memory_equal(got, want, 128);
  assert_memory_equal(got + 128, rows, sizeof rows);
  free(got);

  drumca_npy_dtype dt;
  size_t sh[4];
  int nd;
  size_t off;
  assert_int_equal(drumca_npy_read_header(path, &dt, sh, &nd, &off, &err),
                   DRUMCA_OK);
  assert_int_equal(dt, DRUMCA_NPY_F32);
  assert_int_equal(nd, 2);
  assert_int_equal(sh[0], 3);
  assert_int_equal(sh[1], 4);
  assert_int_equal(off, 128);
}

/* The header is rewritten in place, so a row count of any width must give
 * the same header length as the 0 written at open. */
static void test_stream_many_rows(void **state) {
  const fixture *fx = *state;
  char path[256];
  path_in(fx, "smany.npy", path, sizeof path);
  drumca_error err = {{0}};
  drumca_npy_stream *s;
  assert_int_equal(drumca_npy_stream_open(path, 1, &s, &err), DRUMCA_OK);
  assert_non_null(s);
  for (int r = 0; r < 12345; r++) {
    const float v = (float)r;
    assert_int_equal(drumca_npy_stream_append(s, &v, &err), DRUMCA_OK);
  }
  assert_int_equal(drumca_npy_stream_close(s, &err), DRUMCA_OK);
  size_t len;
  unsigned char *got = slurp(path, &len);
  expect_header(got, len,
                "{'descr': '<f4', 'fortran_order': False, 'shape': (12345, "
                "1), }",
                128);
  assert_int_equal(len, 128 + 12345 * sizeof(float));
  float last;
  memcpy(&last, got + len - sizeof last, sizeof last);
  assert_true(last == 12344.0f);
  free(got);
}

static void test_stream_errors(void **state) {
  const fixture *fx = *state;
  char path[256];
  path_in(fx, "missing/s.npy", path, sizeof path);
  drumca_error err = {{0}};
  drumca_npy_stream *s = (drumca_npy_stream *)&err; /* not left as it was */
  assert_int_equal(drumca_npy_stream_open(path, 3, &s, &err), DRUMCA_EIO);
  assert_null(s);
  assert_non_null(strstr(err.msg, path));
  assert_int_equal(drumca_npy_stream_close(NULL, &err), DRUMCA_OK);
  assert_int_equal(drumca_npy_stream_rows(NULL), 0);
}

/* ------------------------------------------------------------ reader -- */

static void test_read_header_round_trip(void **state) {
  const fixture *fx = *state;
  char path[256];
  path_in(fx, "rt.npy", path, sizeof path);
  drumca_error err = {{0}};
  const drumca_npy_dtype types[3] = {DRUMCA_NPY_U8, DRUMCA_NPY_F32,
                                     DRUMCA_NPY_F64};
  static const size_t shapes[4][4] = {
      {7, 0, 0, 0}, {3, 5, 0, 0}, {2, 3, 4, 0}, {2, 1, 3, 2}};
  static const double zeros[120];
  for (int t = 0; t < 3; t++) {
    for (int nd = 1; nd <= 4; nd++) {
      assert_int_equal(
          drumca_npy_write(path, types[t], zeros, shapes[nd - 1], nd, &err),
          DRUMCA_OK);
      drumca_npy_dtype dt;
      size_t sh[4] = {99, 99, 99, 99};
      int got_nd;
      size_t off;
      assert_int_equal(
          drumca_npy_read_header(path, &dt, sh, &got_nd, &off, &err),
          DRUMCA_OK);
      assert_int_equal(dt, types[t]);
      assert_int_equal(got_nd, nd);
      for (int i = 0; i < 4; i++)
        assert_int_equal(sh[i], i < nd ? shapes[nd - 1][i] : 0);
      assert_int_equal(off % 64, 0);
      assert_int_equal(off, 128);
    }
  }
}

/* A valid 1.0 file whose header dict is `dict`, padded like numpy, plus
 * `data_len` zero bytes of data. */
static void write_raw_npy(const char *path, const char *dict, int major,
                          size_t data_len) {
  unsigned char buf[1024] = {0};
  const size_t dlen = strlen(dict);
  size_t total = 10 + dlen + 1;
  total = (total + 63) / 64 * 64;
  assert_true(total + data_len <= sizeof buf);
  memcpy(buf, "\x93NUMPY", 6);
  buf[6] = (unsigned char)major;
  buf[7] = 0;
  buf[8] = (unsigned char)((total - 10) & 0xff);
  buf[9] = (unsigned char)((total - 10) >> 8);
  memcpy(buf + 10, dict, dlen);
  memset(buf + 10 + dlen, ' ', total - 10 - dlen - 1);
  buf[total - 1] = '\n';
  spit(path, buf, total + data_len);
}

static drumca_status read_hdr(const char *path, drumca_error *err) {
  drumca_npy_dtype dt;
  size_t sh[4];
  int nd;
  size_t off;
  return drumca_npy_read_header(path, &dt, sh, &nd, &off, err);
}

static void test_read_header_accepts_python_variants(void **state) {
  const fixture *fx = *state;
  char path[256];
  path_in(fx, "var.npy", path, sizeof path);
  drumca_error err = {{0}};
  /* Other key order, double quotes, no trailing comma, extra spaces. */
  write_raw_npy(path,
                "{ \"shape\" : ( 2 , 3 , ) , 'descr':\"<f8\",'fortran_order':"
                "False}",
                1, 48);
  drumca_npy_dtype dt;
  size_t sh[4];
  int nd;
  size_t off;
  assert_int_equal(drumca_npy_read_header(path, &dt, sh, &nd, &off, &err),
                   DRUMCA_OK);
  assert_int_equal(dt, DRUMCA_NPY_F64);
  assert_int_equal(nd, 2);
  assert_int_equal(sh[0], 2);
  assert_int_equal(sh[1], 3);
  assert_int_equal(off, 128);
}

static void test_read_header_rejects(void **state) {
  const fixture *fx = *state;
  char path[256];
  path_in(fx, "bad.npy", path, sizeof path);
  drumca_error err = {{0}};

  static const char *const bad_dicts[] = {
      "",
      "[]",
      "{",
      "{}",
      "{'descr': '<f4', 'fortran_order': False}",
      "{'descr': '<f4', 'shape': (3,), }",
      "{'fortran_order': False, 'shape': (3,), }",
      "{'descr': '<i4', 'fortran_order': False, 'shape': (3,), }",
      "{'descr': '>f4', 'fortran_order': False, 'shape': (3,), }",
      "{'descr': '<f4', 'fortran_order': True, 'shape': (3,), }",
      "{'descr': '<f4', 'fortran_order': false, 'shape': (3,), }",
      "{'descr': '<f4', 'fortran_order': False, 'shape': (3), }",
      "{'descr': '<f4', 'fortran_order': False, 'shape': 3, }",
      "{'descr': '<f4', 'fortran_order': False, 'shape': [3], }",
      "{'descr': '<f4', 'fortran_order': False, 'shape': (), }",
      "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 1, 1, 1, 1), }",
      "{'descr': '<f4', 'fortran_order': False, 'shape': (-1,), }",
      "{'descr': '<f4', 'fortran_order': False, 'shape': (3,,), }",
      "{'descr': '<f4', 'fortran_order': False, 'shape': (3 4), }",
      "{'descr': '<f4', 'fortran_order': False, "
      "'shape': (99999999999999999999999,), }",
      "{'descr': '<f4', 'fortran_order': False, 'shape': (3,), 'x': 1, }",
      "{'descr': '<f4', 'descr': '<f4', 'fortran_order': False, "
      "'shape': (3,), }",
      "{'descr': '<f4, 'fortran_order': False, 'shape': (3,), }",
      "{'descr': '<f4' 'fortran_order': False, 'shape': (3,), }",
      "{'descr': '<f4', 'fortran_order': False, 'shape': (3,), } x",
      "{'descr': '<f4', 'fortran_order': False, 'shape': (3,), }}",
  };
  for (size_t i = 0; i < sizeof bad_dicts / sizeof bad_dicts[0]; i++) {
    write_raw_npy(path, bad_dicts[i], 1, 64);
    err.msg[0] = '\0';
    assert_int_equal(read_hdr(path, &err), DRUMCA_EFORMAT);
    assert_non_null(strstr(err.msg, path));
  }

  /* Wrong version: the same good dict, as format 2.0. */
  const char *good =
      "{'descr': '<f4', 'fortran_order': False, 'shape': (3,), }";
  write_raw_npy(path, good, 1, 12);
  assert_int_equal(read_hdr(path, &err), DRUMCA_OK);
  write_raw_npy(path, good, 2, 12);
  assert_int_equal(read_hdr(path, &err), DRUMCA_EFORMAT);
  assert_non_null(strstr(err.msg, "version"));
  write_raw_npy(path, good, 3, 12);
  assert_int_equal(read_hdr(path, &err), DRUMCA_EFORMAT);

  /* Data shorter than the shape promises. */
  write_raw_npy(path, good, 1, 11);
  assert_int_equal(read_hdr(path, &err), DRUMCA_EFORMAT);
  assert_non_null(strstr(err.msg, "truncated"));

  /* Bad magic. */
  write_raw_npy(path, good, 1, 12);
  size_t len;
  unsigned char *bytes = slurp(path, &len);
  bytes[1] = 'n';
  spit(path, bytes, len);
  assert_int_equal(read_hdr(path, &err), DRUMCA_EFORMAT);
  assert_non_null(strstr(err.msg, "magic"));
  free(bytes);

  /* A header without its final newline. */
  write_raw_npy(path, good, 1, 12);
  bytes = slurp(path, &len);
  bytes[127] = ' ';
  spit(path, bytes, len);
  assert_int_equal(read_hdr(path, &err), DRUMCA_EFORMAT);
  free(bytes);

  /* Not there at all: an I/O error, not a format error. */
  path_in(fx, "absent.npy", path, sizeof path);
  assert_int_equal(read_hdr(path, &err), DRUMCA_EIO);
  assert_non_null(strstr(err.msg, path));
}

/* Every truncation of a valid file is rejected, cleanly. */
static void test_read_header_truncations(void **state) {
  const fixture *fx = *state;
  char src[256], path[256];
  path_in(fx, "full.npy", src, sizeof src);
  path_in(fx, "cut.npy", path, sizeof path);
  const float v[3] = {1, 2, 3};
  const size_t s[1] = {3};
  drumca_error err = {{0}};
  assert_int_equal(drumca_npy_write(src, DRUMCA_NPY_F32, v, s, 1, &err),
                   DRUMCA_OK);
  size_t len;
  unsigned char *bytes = slurp(src, &len);
  assert_int_equal(len, 140);
  for (size_t cut = 0; cut < len; cut++) {
    spit(path, bytes, cut);
    assert_int_equal(read_hdr(path, &err), DRUMCA_EFORMAT);
  }
  spit(path, bytes, len);
  assert_int_equal(read_hdr(path, &err), DRUMCA_OK);
  free(bytes);
}

/* A small deterministic fuzz of the header bytes: every result must be OK
 * or EFORMAT, and ASan must stay quiet. */
static void test_read_header_mutations(void **state) {
  const fixture *fx = *state;
  char src[256], path[256];
  path_in(fx, "seed.npy", src, sizeof src);
  path_in(fx, "mut.npy", path, sizeof path);
  static const uint8_t zeros[24];
  const size_t s[3] = {2, 3, 4};
  drumca_error err = {{0}};
  assert_int_equal(drumca_npy_write(src, DRUMCA_NPY_U8, zeros, s, 3, &err),
                   DRUMCA_OK);
  size_t len;
  unsigned char *bytes = slurp(src, &len);
  static const unsigned char subs[] = {0,   '\'', '"', '(', ')',  ',',  '{',
                                       '}', ':',  ' ', '9', '\n', 0x80, 0xff};
  for (size_t i = 0; i < 128; i++) {
    const unsigned char orig = bytes[i];
    for (size_t k = 0; k < sizeof subs; k++) {
      bytes[i] = subs[k];
      spit(path, bytes, len);
      const drumca_status st = read_hdr(path, &err);
      assert_true(st == DRUMCA_OK || st == DRUMCA_EFORMAT);
    }
    bytes[i] = orig;
  }
  free(bytes);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_f32_2d_bytes),
      cmocka_unit_test(test_1d_and_u8_and_f64_headers),
      cmocka_unit_test(test_header_alignment_edge),
      cmocka_unit_test(test_write_rejects_bad_args),
      cmocka_unit_test(test_write_into_missing_dir),
      cmocka_unit_test(test_failed_write_keeps_existing_file),
      cmocka_unit_test(test_stream_zero_rows),
      cmocka_unit_test(test_stream_three_rows),
      cmocka_unit_test(test_stream_many_rows),
      cmocka_unit_test(test_stream_errors),
      cmocka_unit_test(test_read_header_round_trip),
      cmocka_unit_test(test_read_header_accepts_python_variants),
      cmocka_unit_test(test_read_header_rejects),
      cmocka_unit_test(test_read_header_truncations),
      cmocka_unit_test(test_read_header_mutations),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
