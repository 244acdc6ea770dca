/*
 * test_vti.c: the .vti writer, read back by hand: the XML header, then the
 * appended compressed blocks decoded with zlib's uncompress, checked to be
 * sigma in VTK's x-fastest order for lattices with every cell labelled.
 * (check_writers.py reads the same format with VTK itself.)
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
#include <zlib.h>

#include "drumca/lattice.h"
#include "drumca/vti.h"
#include "tempdir.h"

typedef tempdir_fixture fixture;

static int setup(void **state) { return tempdir_setup(state, "vti"); }
static int teardown(void **state) { return tempdir_teardown(state); }

static unsigned char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  unsigned char *buf = NULL;
  size_t n = 0, cap = 0;
  for (;;) {
    if (n == cap) {
      cap = cap ? 2 * cap : 4096;
      buf = realloc(buf, cap + 1);
      assert_non_null(buf);
    }
    const size_t got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (got == 0)
      break;
  }
  fclose(f);
  buf[n] = 0; /* so the XML part can be searched as a string */
  *len = n;
  return buf;
}

static uint64_t get_u64le(const unsigned char *p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; i--)
    v = (v << 8) | p[i];
  return v;
}

/* A label unique enough per cell to catch any mix-up of the axes. */
static uint8_t label(int x, int y, int z) {
  return (uint8_t)((x * 7 + y * 31 + z * 101) & 0xff);
}

static drumca_lattice *labelled(int nx, int ny, int nz) {
  drumca_error err = {{0}};
  drumca_lattice *lat;
  assert_int_equal(drumca_lattice_alloc(nx, ny, nz, &lat, &err), DRUMCA_OK);
  assert_non_null(lat);
  for (int x = 0; x < nx; x++)
    for (int y = 0; y < ny; y++)
      for (int z = 0; z < nz; z++)
        drumca_column(lat, x, y)[z] = label(x, y, z);
  return lat;
}

/* Writes lat, parses the file and checks header and every point. Returns
 * the number of compressed blocks. */
static uint64_t write_and_check(const fixture *fx, const drumca_lattice *lat) {
  char path[256];
  snprintf(path, sizeof path, "%s/lat.vti", fx->dir);
  drumca_error err = {{0}};
  assert_int_equal(drumca_vti_write(path, lat, NULL, &err), DRUMCA_OK);
  char tmp[300];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  assert_int_equal(access(tmp, F_OK), -1);

  size_t len;
  unsigned char *file = slurp(path, &len);
  const char *text = (const char *)file;
  static const char head[] =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n";
  assert_true(len > sizeof head);
  assert_memory_equal(file, head, sizeof head - 1);

  char extent[128];
  /* One cube per cell: the points run to nx, ny, nz. */
  snprintf(extent, sizeof extent, "WholeExtent=\"0 %d 0 %d 0 %d\"", lat->nx,
           lat->ny, lat->nz);
  assert_non_null(strstr(text, extent));
  snprintf(extent, sizeof extent, "<Piece Extent=\"0 %d 0 %d 0 %d\">", lat->nx,
           lat->ny, lat->nz);
  assert_non_null(strstr(text, extent));
  assert_non_null(strstr(text, "Origin=\"0 0 0\""));
  assert_non_null(strstr(text, "Spacing=\"1 1 1\""));
  assert_non_null(strstr(text, "<CellData Scalars=\"sigma\">"));
  assert_null(strstr(text, "<FieldData>")); /* none without a meta */
  assert_non_null(strstr(text, "<DataArray type=\"UInt8\" Name=\"sigma\" "
                               "format=\"appended\" offset=\"0\""));

  const char *app = strstr(text, "<AppendedData encoding=\"raw\">");
  assert_non_null(app);
  const char *under = strchr(app, '_');
  assert_non_null(under);
  const unsigned char *p = (const unsigned char *)under + 1;
  const unsigned char *end = file + len;

  const size_t total = (size_t)lat->nx * (size_t)lat->ny * (size_t)lat->nz;
  assert_true(end - p >= 24);
  const uint64_t nblocks = get_u64le(p);
  const uint64_t bsize = get_u64le(p + 8);
  const uint64_t last = get_u64le(p + 16);
  assert_true(bsize > 0);
  assert_int_equal(nblocks, (total + bsize - 1) / bsize);
  assert_int_equal(last, total % bsize);
  assert_true((uint64_t)(end - p) >= 24 + 8 * nblocks);
  const unsigned char *sizes = p + 24;
  const unsigned char *blk = sizes + 8 * nblocks;

  unsigned char *out = malloc(total);
  assert_non_null(out);
  size_t done = 0;
  for (uint64_t b = 0; b < nblocks; b++) {
    const uint64_t clen = get_u64le(sizes + 8 * b);
    assert_true((uint64_t)(end - blk) >= clen);
    const uint64_t want = (b + 1 < nblocks || last == 0) ? bsize : last;
    uLongf dlen = (uLongf)want;
    assert_int_equal(uncompress(out + done, &dlen, blk, (uLong)clen), Z_OK);
    assert_int_equal(dlen, want);
    done += (size_t)dlen;
    blk += clen;
  }
  assert_int_equal(done, total);
  static const char tail[] = "\n  </AppendedData>\n</VTKFile>\n";
  assert_int_equal((size_t)(end - blk), sizeof tail - 1);
  assert_memory_equal(blk, tail, sizeof tail - 1);

  /* VTK point order: x fastest, then y, then z. */
  for (int z = 0; z < lat->nz; z++)
    for (int y = 0; y < lat->ny; y++)
      for (int x = 0; x < lat->nx; x++) {
        const size_t i =
            ((size_t)z * (size_t)lat->ny + (size_t)y) * (size_t)lat->nx +
            (size_t)x;
        assert_int_equal(out[i], drumca_cell(lat, x, y, z));
      }
  free(out);
  free(file);
  return nblocks;
}

static void test_small_lattice_order(void **state) {
  drumca_lattice *lat = labelled(3, 2, 4);
  /* The first points in VTK order, spelled out: (0,0,0), (1,0,0), (2,0,0),
   * (0,1,0) ... */
  assert_int_equal(label(1, 0, 0), 7);
  assert_int_equal(label(0, 1, 0), 31);
  assert_int_equal(write_and_check(*state, lat), 1);
  drumca_lattice_free(lat);
}

static void test_one_cell(void **state) {
  drumca_lattice *lat = labelled(1, 1, 1);
  lat->sigma[0] = 2;
  assert_int_equal(write_and_check(*state, lat), 1);
  drumca_lattice_free(lat);
}

/* Several blocks, the last one partial. */
static void test_multi_block_partial(void **state) {
  drumca_lattice *lat = labelled(41, 37, 45); /* 68265 points */
  assert_true(write_and_check(*state, lat) >= 2);
  drumca_lattice_free(lat);
}

/* A size that fills its blocks exactly: the header's last-block size is 0,
 * as VTK writes it. */
static void test_multi_block_exact(void **state) {
  drumca_lattice *lat = labelled(64, 32, 32); /* 65536 points */
  assert_true(write_and_check(*state, lat) >= 1);
  drumca_lattice_free(lat);
}

static void test_write_errors(void **state) {
  const fixture *fx = *state;
  drumca_lattice *lat = labelled(2, 2, 2);
  drumca_error err = {{0}};
  char path[256], tmp[300];

  snprintf(path, sizeof path, "%s/no/such/dir/a.vti", fx->dir);
  assert_int_equal(drumca_vti_write(path, lat, NULL, &err), DRUMCA_EIO);
  assert_non_null(strstr(err.msg, path));

  snprintf(path, sizeof path, "%s/keep.vti", fx->dir);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  fputs("old", f);
  fclose(f);
  assert_int_equal(mkdir(tmp, 0700), 0);
  assert_int_equal(drumca_vti_write(path, lat, NULL, &err), DRUMCA_EIO);
  assert_non_null(strstr(err.msg, path));
  size_t len;
  unsigned char *got = slurp(path, &len);
  assert_int_equal(len, 3);
  assert_memory_equal(got, "old", 3);
  free(got);
  assert_int_equal(rmdir(tmp), 0);

  assert_int_equal(drumca_vti_write(path, NULL, NULL, &err), DRUMCA_EINVAL);
  drumca_lattice_free(lat);
}

/* The step and the parameters as FieldData, before the piece. */
static void test_field_data(void **state) {
  const fixture *fx = *state;
  drumca_lattice *lat = labelled(2, 3, 4);
  drumca_params p = drumca_params_default();
  p.seed = 18446744073709551615u;
  const drumca_vti_meta meta = {4200, &p, 8};
  char path[256];
  snprintf(path, sizeof path, "%s/meta.vti", fx->dir);
  drumca_error err = {{0}};
  assert_int_equal(drumca_vti_write(path, lat, &meta, &err), DRUMCA_OK);
  size_t len;
  unsigned char *file = slurp(path, &len);
  const char *text = (const char *)file;
  const char *fd = strstr(text, "<FieldData>");
  assert_non_null(fd);
  assert_true(fd < strstr(text, "<Piece"));
  assert_non_null(strstr(text, "<DataArray type=\"Int64\" Name=\"step\" "
                               "NumberOfTuples=\"1\" format=\"ascii\">4200<"));
  assert_non_null(strstr(text, "Name=\"seed\" NumberOfTuples=\"1\" "
                               "format=\"ascii\">18446744073709551615<"));
  assert_non_null(strstr(text, "Name=\"sectors\" NumberOfTuples=\"1\" "
                               "format=\"ascii\">8<"));
  /* "downhill", byte by byte, then 0 */
  assert_non_null(strstr(text, "Name=\"friction-side\" NumberOfTuples=\"1\" "
                               "format=\"ascii\">100 111 119 110 104 105 "
                               "108 108 0<"));
  free(file);
  drumca_lattice_free(lat);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_small_lattice_order),
      cmocka_unit_test(test_one_cell),
      cmocka_unit_test(test_multi_block_partial),
      cmocka_unit_test(test_multi_block_exact),
      cmocka_unit_test(test_write_errors),
      cmocka_unit_test(test_field_data),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
