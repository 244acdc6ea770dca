/*
 * test_plot.c: the plot module's readers and derived quantities, without
 * drawing: the CSV table keyed by column name (good files and every kind of
 * bad one), the B-core height of a column, the plateaus of a profile, the
 * --only parser, run loading on a missing or foreign directory, and the
 * check that a figure's file is whole (PNG, SVG, PDF, good and cut short);
 * and the layout of every figure's text: each line one line, within the
 * page's width, clear of the tick labels and of the next line (measured
 * by drawing it with cairo). (tests/plot_test.sh draws every figure of a
 * real run as drumca plot does.)
 */
#define _XOPEN_SOURCE 700

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <zlib.h>

#include "drumca/config.h"
#include "drumca/run.h"
#include "plot/plot.h"
#include "plot/plot_internal.h"
#include "tempdir.h"

typedef struct fixture {
  char dir[64];
  char path[128];
} fixture;

static int setup(void **state) {
  fixture *fx = calloc(1, sizeof *fx);
  if (fx == NULL)
    return -1;
  if (tempdir_make(fx->dir, sizeof fx->dir, "plot") != 0) {
    free(fx);
    return -1;
  }
  snprintf(fx->path, sizeof fx->path, "%s/t.csv", fx->dir);
  *state = fx;
  return 0;
}

static int teardown(void **state) {
  fixture *fx = *state;
  tempdir_remove(fx->dir);
  free(fx);
  return 0;
}

static void write_bytes(const char *path, const char *data, size_t n) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(data, 1, n, f), n);
  assert_int_equal(fclose(f), 0);
}

static void write_text(const char *path, const char *text) {
  write_bytes(path, text, strlen(text));
}

/* ---------------------------------------------------------------- table -- */

static void test_table_by_name(void **state) {
  fixture *fx = *state;
  write_text(fx->path, "t,k_star, n_bands\r\n0,0.5,3\r\n\r\n10, nan ,4\r\n"
                       "20,1e-3,5");
  drumca_table t;
  drumca_error err;
  assert_int_equal(drumca_table_read_csv(fx->path, &t, &err), DRUMCA_OK);
  assert_int_equal(t.ncols, 3);
  assert_int_equal(t.nrows, 3);
  const double *tt = drumca_table_column(&t, "t");
  const double *k = drumca_table_column(&t, "k_star");
  const double *n = drumca_table_column(&t, "n_bands");
  assert_non_null(tt);
  assert_non_null(k);
  assert_non_null(n);
  assert_null(drumca_table_column(&t, "missing"));
  assert_true(tt[0] == 0 && tt[1] == 10 && tt[2] == 20);
  assert_true(k[0] == 0.5 && isnan(k[1]) && k[2] == 1e-3);
  assert_true(n[0] == 3 && n[1] == 4 && n[2] == 5);
  drumca_table_free(&t);
  drumca_table_free(&t); /* idempotent */
  drumca_table_free(NULL);
}

static void test_table_header_only(void **state) {
  fixture *fx = *state;
  write_text(fx->path, "x,h_mean\n");
  drumca_table t;
  drumca_error err;
  assert_int_equal(drumca_table_read_csv(fx->path, &t, &err), DRUMCA_OK);
  assert_int_equal(t.nrows, 0);
  assert_non_null(drumca_table_column(&t, "h_mean"));
  drumca_table_free(&t);
}

static void expect_bad(fixture *fx, const char *text, const char *needle) {
  write_text(fx->path, text);
  drumca_table t;
  drumca_error err = {{0}};
  assert_int_equal(drumca_table_read_csv(fx->path, &t, &err), DRUMCA_EFORMAT);
  if (strstr(err.msg, needle) == NULL)
    fail_msg("message '%s' lacks '%s'", err.msg, needle);
  assert_null(t.data);
  drumca_table_free(&t);
}

static void test_table_bad(void **state) {
  fixture *fx = *state;
  expect_bad(fx, "", "empty file");
  expect_bad(fx, "\n\n", "empty file");
  expect_bad(fx, "a,,b\n1,2,3\n", "no name");
  expect_bad(fx, "a,b,a\n1,2,3\n", "twice");
  expect_bad(fx, "a,b\n1,2\n3\n", ":3: 1 fields");
  expect_bad(fx, "a,b\n1,2,3\n", "3 fields");
  expect_bad(fx, "a,b\n1,two\n", "'two' is not a number");
  expect_bad(fx, "a,b\n1,2x\n", "not a number");
  expect_bad(fx, "a,b\n1,\n", "not a number");
  static const char nul[] = "a,b\n1,2\0junk\n";
  write_bytes(fx->path, nul, sizeof nul - 1);
  drumca_table t;
  drumca_error err = {{0}};
  assert_int_equal(drumca_table_read_csv(fx->path, &t, &err), DRUMCA_EFORMAT);
  assert_non_null(strstr(err.msg, "not a text file"));
  drumca_table_free(&t);
}

static void test_table_missing(void **state) {
  fixture *fx = *state;
  char p[160];
  snprintf(p, sizeof p, "%s/none.csv", fx->dir);
  drumca_table t;
  drumca_error err;
  assert_int_equal(drumca_table_read_csv(p, &t, &err), DRUMCA_EIO);
  assert_non_null(strstr(err.msg, "none.csv"));
  drumca_table_free(&t);
}

/* ---------------------------------------------------------------- core -- */

static int core_of(const char *s) {
  uint8_t col[64] = {0};
  int h = 0;
  for (; s[h]; h++)
    col[h] = s[h] == 'A' ? 1 : 2;
  return drumca_core_height(col, h);
}

static void test_core_height(void **state) {
  (void)state;
  assert_int_equal(core_of(""), 0);
  assert_int_equal(core_of("BBBB"), 4);
  assert_int_equal(core_of("AAAA"), 0);
  assert_int_equal(core_of("BBBAAA"), 3);     /* B under A: the B layer */
  assert_int_equal(core_of("ABBBAA"), 4);     /* surplus 2 at k = 4 */
  assert_int_equal(core_of("BABABA"), 1);     /* smallest k on ties */
  assert_int_equal(core_of("ABAB"), 0);       /* never more B than A */
  assert_int_equal(core_of("BBABBAAAAB"), 5); /* 4 B, 1 A below 5 */
  /* More than half of the cells below the core top are B. */
  const char *cols[] = {"BBABBAAAAB", "ABBBAA", "BAABBBAB", "BBBBBBBBBB"};
  for (size_t i = 0; i < sizeof cols / sizeof *cols; i++) {
    const int k = core_of(cols[i]);
    int b = 0;
    for (int z = 0; z < k; z++)
      b += cols[i][z] == 'B';
    assert_true(k == 0 || 2 * b > k);
  }
}

/* ------------------------------------------------------------ plateaus -- */

static void test_plateaus(void **state) {
  (void)state;
  /* The paper's S shape: a wide upper plateau, a slope, a narrow lower. */
  const double h[10] = {20, 20.2, 20.1, 19.9, 16, 11, 6, 3, 2.9, 3.0};
  const double tau = drumca_plateau_threshold(h, 10);
  assert_true(fabs(tau - (20.2 - 2.9) / 36.0) < 1e-12);
  drumca_plateau up, lo;
  assert_int_equal(drumca_find_plateaus(h, 10, tau, &up, &lo), 2);
  assert_int_equal(up.x0, 0);
  assert_int_equal(up.x1, 3);
  assert_true(fabs(up.h_mean - 20.05) < 1e-12);
  assert_int_equal(lo.x0, 7);
  assert_int_equal(lo.x1, 9);

  /* A straight line has none. */
  const double line[5] = {8, 6, 4, 2, 0};
  assert_int_equal(drumca_find_plateaus(
                       line, 5, drumca_plateau_threshold(line, 5), &up, &lo),
                   0);
  assert_int_equal(up.x0, -1);
  assert_int_equal(lo.x1, -1);

  /* One plateau is both. */
  const double one[5] = {8, 8, 8, 4, 0};
  assert_int_equal(drumca_find_plateaus(one, 5, 0.5, &up, &lo), 1);
  assert_int_equal(up.x0, 0);
  assert_int_equal(up.x1, 2);
  assert_int_equal(lo.x0, 0);

  /* NaN breaks a run and gives no threshold. */
  const double gap[5] = {8, 8, NAN, 8, 8};
  assert_true(drumca_plateau_threshold(gap, 5) == 0.0);
  assert_int_equal(drumca_find_plateaus(gap, 5, 0.5, &up, &lo), 2);
  assert_int_equal(up.x1, 1);
  assert_true(drumca_plateau_threshold(gap, 1) == 0.0);
}

/* -------------------------------------------------------------- select -- */

static void test_select(void **state) {
  (void)state;
  bool sel[DRUMCA_FIG_COUNT];
  drumca_error err;
  assert_int_equal(drumca_figure_select("fig3_profile,bands.png", sel, &err),
                   DRUMCA_OK);
  for (int f = 0; f < DRUMCA_FIG_COUNT; f++)
    assert_int_equal(sel[f], f == DRUMCA_FIG3_PROFILE || f == DRUMCA_FIG_BANDS);
  assert_int_equal(drumca_figure_select("fig1,spacetime", sel, &err),
                   DRUMCA_OK);
  assert_true(sel[DRUMCA_FIG1_CORE] && sel[DRUMCA_FIG1_TOP] &&
              sel[DRUMCA_FIG1_FRONT] && sel[DRUMCA_FIG_SPACETIME]);
  assert_false(sel[DRUMCA_FIG3_PROFILE]);
  assert_int_equal(drumca_figure_select("fig4", sel, &err), DRUMCA_OK);
  assert_true(sel[DRUMCA_FIG4_GRAD] && sel[DRUMCA_FIG4_FLUX_A] &&
              sel[DRUMCA_FIG4_FLUX_B] && !sel[DRUMCA_FIG5_RHO]);
  assert_int_equal(drumca_figure_select("fig9", sel, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "fig9"));
  /* The error lists every figure of the table and every group (issue 25:
   * it left out indices), each as a whole word; and guesses. */
  for (int f = 0; f < DRUMCA_FIG_COUNT; f++) {
    const char *name = drumca_figure_name((drumca_figure)f);
    char word[72];
    snprintf(word, sizeof word, " %s,", name);
    char last[72];
    snprintf(last, sizeof last, " %s)", name);
    if (strstr(err.msg, word) == NULL && strstr(err.msg, last) == NULL)
      fail_msg("the --only error omits %s: %s", name, err.msg);
    const char *us = strchr(name, '_');
    if (strncmp(name, "fig", 3) != 0 || us == NULL)
      continue;
    int members = 0;
    for (int g = 0; g < DRUMCA_FIG_COUNT; g++)
      members += strncmp(drumca_figure_name((drumca_figure)g), name,
                         (size_t)(us - name) + 1) == 0;
    snprintf(word, sizeof word, " %.*s%s", (int)(us - name), name,
             members >= 2 ? "" : "_");
    if (members >= 2 && strstr(err.msg, word) == NULL)
      fail_msg("the --only error omits the group %s: %s", word + 1, err.msg);
  }
  assert_int_equal(drumca_figure_select("indics", sel, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "did you mean 'indices'?"));
  assert_int_equal(drumca_figure_select("fig1_", sel, &err), DRUMCA_EINVAL);
  assert_int_equal(drumca_figure_select("bands,", sel, &err), DRUMCA_EINVAL);
  assert_int_equal(drumca_figure_select("", sel, &err), DRUMCA_EINVAL);
  for (int f = 0; f < DRUMCA_FIG_COUNT; f++)
    assert_non_null(drumca_figure_name((drumca_figure)f));
}

/* ----------------------------------------------------------------- run -- */

static void test_run_missing(void **state) {
  fixture *fx = *state;
  drumca_plot_run *run = (drumca_plot_run *)1;
  drumca_error err;
  char p[160];
  snprintf(p, sizeof p, "%s/absent", fx->dir);
  assert_int_equal(drumca_plot_run_load(p, &run, &err), DRUMCA_EINVAL);
  assert_null(run);
  assert_non_null(strstr(err.msg, "not found"));
  /* A directory without run.json. */
  assert_int_equal(drumca_plot_run_load(fx->dir, &run, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "run.json"));
  /* run.json with a bad size. */
  snprintf(p, sizeof p, "%s/run.json", fx->dir);
  write_text(p, "{\"parameters\": {\"nx\": 9, \"ny\": 10, \"nz\": 5, "
                "\"steps\": 1}}");
  assert_int_equal(drumca_plot_run_load(fx->dir, &run, &err), DRUMCA_EFORMAT);
  assert_non_null(strstr(err.msg, "odd"));
  write_text(p, "{\"parameters\": {\"nx\": 10, \"ny\": -1, \"nz\": 5, "
                "\"steps\": 1}}");
  assert_int_equal(drumca_plot_run_load(fx->dir, &run, &err), DRUMCA_EFORMAT);
  assert_non_null(strstr(err.msg, "parameters.ny"));
  /* A good run.json, no timeseries.csv. */
  write_text(p, "{\"parameters\": {\"nx\": 4, \"ny\": 8, \"nz\": 5, "
                "\"steps\": 1}}");
  assert_int_equal(drumca_plot_run_load(fx->dir, &run, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "timeseries.csv"));
  /* With a time series whose t goes back. */
  snprintf(p, sizeof p, "%s/timeseries.csv", fx->dir);
  write_text(p, "t,k_star\n0,0\n10,0\n5,0\n");
  assert_int_equal(drumca_plot_run_load(fx->dir, &run, &err), DRUMCA_EFORMAT);
  assert_non_null(strstr(err.msg, "increasing"));
  /* A consistent minimal run: loads; rho_y and the profile absent. */
  write_text(p, "t,k_star\n0,0\n10,0\n");
  assert_int_equal(drumca_plot_run_load(fx->dir, &run, &err), DRUMCA_OK);
  assert_non_null(run);
  assert_int_equal(drumca_plot_run_samples(run), 2);
  assert_int_equal(drumca_plot_run_sample_t(run, 1), 10);
  size_t n = 99;
  drumca_plot_run_snapshots(run, &n);
  assert_int_equal(n, 0);
  size_t i1, i2;
  const drumca_plot_opts opts = {-1, -1, DRUMCA_PLOT_PNG};
  assert_int_equal(drumca_plot_pick_samples(run, &opts, &i1, &i2, &err),
                   DRUMCA_OK);
  assert_int_equal(i1, 0);
  assert_int_equal(i2, 1);
  const drumca_plot_opts late = {5, 11, DRUMCA_PLOT_PNG};
  assert_int_equal(drumca_plot_pick_samples(run, &late, &i1, &i2, &err),
                   DRUMCA_EINVAL);
  const drumca_plot_opts mid = {5, 10, DRUMCA_PLOT_PNG};
  assert_int_equal(drumca_plot_pick_samples(run, &mid, &i1, &i2, &err),
                   DRUMCA_OK);
  assert_int_equal(i1, 1);
  assert_int_equal(i2, 1);
  drumca_plot_run_free(run);
  drumca_plot_run_free(NULL);
}

/* Names that only look like snapshots are not snapshots (sigma_05.npy used
 * to be listed as step 5, and loading then failed on the sigma_5.npy that
 * is not there), and a profile_h.csv with only its header (a run that
 * ended before its first profile sample) is no profile, not an error. */
static void test_run_not_snapshots(void **state) {
  fixture *fx = *state;
  char p[160];
  snprintf(p, sizeof p, "%s/run.json", fx->dir);
  write_text(p, "{\"parameters\": {\"nx\": 4, \"ny\": 8, \"nz\": 5, "
                "\"steps\": 1}}");
  snprintf(p, sizeof p, "%s/timeseries.csv", fx->dir);
  write_text(p, "t,k_star\n0,0\n");
  snprintf(p, sizeof p, "%s/profile_h.csv", fx->dir);
  write_text(p, "x,h_mean\n");
  static const char *const names[] = {"sigma_05.npy", "sigma_.npy",
                                      "sigma_x.npy", "sigma_1.vti",
                                      "sigma_99999999999999999999.npy"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
    snprintf(p, sizeof p, "%s/%s", fx->dir, names[i]);
    write_text(p, "junk");
  }
  drumca_plot_run *run = NULL;
  drumca_error err = {{0}};
  assert_int_equal(drumca_plot_run_load(fx->dir, &run, &err), DRUMCA_OK);
  size_t n = 99;
  drumca_plot_run_snapshots(run, &n);
  assert_int_equal(n, 0);
  drumca_plot_run_free(run);
}

/* ------------------------------------------------------ whole figures -- */

/* Appends a PNG chunk (length, type, data, CRC) at buf + *n. */
static void png_chunk(unsigned char *buf, size_t *n, const char *type,
                      const unsigned char *data, uint32_t len) {
  unsigned char *p = buf + *n;
  p[0] = (unsigned char)(len >> 24);
  p[1] = (unsigned char)(len >> 16);
  p[2] = (unsigned char)(len >> 8);
  p[3] = (unsigned char)len;
  memcpy(p + 4, type, 4);
  if (len > 0)
    memcpy(p + 8, data, len);
  const uint32_t crc = (uint32_t)crc32(0L, p + 4, len + 4);
  p[8 + len] = (unsigned char)(crc >> 24);
  p[9 + len] = (unsigned char)(crc >> 16);
  p[10 + len] = (unsigned char)(crc >> 8);
  p[11 + len] = (unsigned char)crc;
  *n += 12 + len;
}

/* Whole, and not whole cut at any length (or a byte changed, or bytes
 * after the end that are not white space). */
static void expect_whole_only_at(const unsigned char *buf, size_t n,
                                 drumca_plot_format fmt) {
  assert_true(plot_file_whole(buf, n, fmt));
  for (size_t k = 0; k < n; k++)
    assert_false(plot_file_whole(buf, k, fmt));
  unsigned char more[512];
  assert_true(n + 2 <= sizeof more);
  memcpy(more, buf, n);
  more[n] = 'x';
  assert_false(plot_file_whole(more, n + 1, fmt));
}

static void test_file_whole(void **state) {
  (void)state;
  unsigned char png[256];
  size_t n = 0;
  memcpy(png, "\x89PNG\r\n\x1a\n", 8);
  n = 8;
  const unsigned char ihdr[13] = {0, 0, 0, 1, 0, 0, 0, 1, 8, 2, 0, 0, 0};
  const unsigned char idat[12] = {0x78, 0x9c, 0x63, 0xf8, 0xcf, 0xc0,
                                  0,    0,    0x03, 0x01, 0x01, 0};
  png_chunk(png, &n, "IHDR", ihdr, sizeof ihdr);
  png_chunk(png, &n, "IDAT", idat, sizeof idat);
  png_chunk(png, &n, "IEND", NULL, 0);
  /* The IEND chunk every PNG ends with: length 0, "IEND", its CRC. */
  assert_memory_equal(png + n - 12, "\0\0\0\0IEND\xae\x42\x60\x82", 12);
  expect_whole_only_at(png, n, DRUMCA_PLOT_PNG);
  assert_false(plot_file_whole(png, n, DRUMCA_PLOT_SVG));
  /* A byte lost in the middle: the IDAT chunk's CRC no longer holds. */
  png[8 + 25 + 9] ^= 1;
  assert_false(plot_file_whole(png, n, DRUMCA_PLOT_PNG));
  png[8 + 25 + 9] ^= 1;
  /* IEND where IHDR must be. */
  unsigned char bare[20];
  size_t m = 8;
  memcpy(bare, png, 8);
  png_chunk(bare, &m, "IEND", NULL, 0);
  assert_false(plot_file_whole(bare, m, DRUMCA_PLOT_PNG));

  const char *svg = "<?xml version=\"1.0\"?>\n<svg width=\"1\">\n</svg>\n";
  expect_whole_only_at((const unsigned char *)svg, strlen(svg) - 1,
                       DRUMCA_PLOT_SVG);
  assert_true(plot_file_whole((const unsigned char *)svg, strlen(svg),
                              DRUMCA_PLOT_SVG));
  const char *pdf = "%PDF-1.5\n%\xb5\xed\n1 0 obj\nendobj\n%%EOF";
  expect_whole_only_at((const unsigned char *)pdf, strlen(pdf),
                       DRUMCA_PLOT_PDF);
  const char *pdf_crlf = "%PDF-1.5\nstartxref\n9\n%%EOF\r\n";
  assert_true(plot_file_whole((const unsigned char *)pdf_crlf, strlen(pdf_crlf),
                              DRUMCA_PLOT_PDF));
  assert_false(plot_file_whole((const unsigned char *)pdf_crlf,
                               strlen(pdf_crlf), DRUMCA_PLOT_PNG));
}

/* ---------------------------------------------------------- the layout -- */

/* The width in mm of text's ink drawn at character height h (mm) by cairo,
 * as the figures' devices draw it: PLplot's memcairo device into a
 * buffer, the dark pixels' extent. */
static double ink_width_mm(const char *text, double h) {
  enum { W = 4000, H = 120 };
  static unsigned char rgb[W * H * 3];
  memset(rgb, 255, sizeof rgb);
  plsdev("memcairo");
  plsmem(W, H, rgb);
  plspage(0.0, 0.0, W, H, 0, 0);
  plinit();
  pladv(0);
  plvpor(0.0, 1.0, 0.0, 0.5);
  plwind(0.0, 1.0, 0.0, 1.0);
  plscol0(1, 0, 0, 0);
  plcol0(1);
  plschr(h, 1.0);
  PLFLT x0, x1, y0, y1;
  plgspa(&x0, &x1, &y0, &y1);
  plmtex("t", 1.0, 0.02, 0.0, text);
  plend1();
  int lo = W, hi = -1;
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++) {
      const unsigned char *p = rgb + 3 * ((size_t)y * W + (size_t)x);
      if (p[0] < 160 || p[1] < 160 || p[2] < 160) {
        lo = x < lo ? x : lo;
        hi = x > hi ? x : hi;
      }
    }
  assert_true(hi >= lo);
  return (hi - lo + 1) * (x1 - x0) / W;
}

/* A small run of every file drumca plot reads, made by the library. */
static void make_run(const char *dir) {
  drumca_config cfg;
  drumca_config_init(&cfg);
  drumca_error err;
  static const char *const set[][2] = {{"nx", "10"},
                                       {"ny", "64"},
                                       {"nz", "40"},
                                       {"h0", "12"},
                                       {"steps", "300"},
                                       {"sample-every", "10"},
                                       {"snapshot-at", "0,300"}};
  for (size_t i = 0; i < sizeof set / sizeof set[0]; i++)
    assert_int_equal(drumca_config_set(&cfg, set[i][0], set[i][1], &err),
                     DRUMCA_OK);
  snprintf(cfg.out_dir, sizeof cfg.out_dir, "%s", dir);
  drumca_run *run = NULL;
  assert_int_equal(drumca_run_open(&cfg, &run, &err), DRUMCA_OK);
  drumca_status st = drumca_run_step(run, cfg.steps, NULL, &err);
  assert_int_equal(drumca_run_finish(run, st, NULL, &err), DRUMCA_OK);
  drumca_run_free(run);
  drumca_config_free(&cfg);
}

/* Every figure's title, subtitle and note (issue 25: titles ran to three
 * lines above the plot and fig5_kstar's third ran into its 10^0 tick
 * label): one title and one subtitle above the plot, the note under it;
 * each one line, within the width the page leaves it (by the estimate the
 * layout uses and by cairo's own drawing), no smaller than 3/4 of its
 * size, and clear of its neighbours. */
/* Names a line that breaks the layout's rules; counted in `bad`. */
#define bad_line(...) (print_error(__VA_ARGS__), print_error("\n"), bad++)

static void test_titles_layout(void **state) {
  fixture *fx = *state;
  char run_dir[160], out[160];
  snprintf(run_dir, sizeof run_dir, "%s/run", fx->dir);
  snprintf(out, sizeof out, "%s/figures", fx->dir);
  make_run(run_dir);
  assert_int_equal(mkdir(out, 0777), 0);
  drumca_plot_run *run = NULL;
  drumca_error err;
  assert_int_equal(drumca_plot_run_load(run_dir, &run, &err), DRUMCA_OK);
  static plot_text_line lines[DRUMCA_FIG_COUNT][16];
  size_t n[DRUMCA_FIG_COUNT];
  for (int f = 0; f < DRUMCA_FIG_COUNT; f++) {
    plot_layout_trace(lines[f], 16);
    if (drumca_plot_figure(run, (drumca_figure)f, out, NULL, NULL, NULL,
                           &err) != DRUMCA_OK)
      fail_msg("%s: %s", drumca_figure_name((drumca_figure)f), err.msg);
    n[f] = plot_layout_count();
    plot_layout_trace(NULL, 0);
  }
  drumca_plot_run_free(run);
  int bad = 0; /* every bad line is named before the test fails */
  static const char *const role[] = {"title", "subtitle", "note"};
  for (int f = 0; f < DRUMCA_FIG_COUNT; f++) {
    const char *name = drumca_figure_name((drumca_figure)f);
    /* fig1 draws one page per snapshot; 16 lines hold both. */
    assert_true(n[f] >= 1 && n[f] <= 16);
    int count[3] = {0, 0, 0};
    for (size_t i = 0; i < n[f]; i++) {
      const plot_text_line *l = &lines[f][i];
      count[l->role]++;
      if (strchr(l->text, '\n') != NULL)
        bad_line("%s: the %s '%s' is more than one line", name, role[l->role],
                 l->text);
      if (l->width_mm > l->room_mm)
        bad_line("%s: the %s '%s' is %.0f mm wide in %.0f mm", name,
                 role[l->role], l->text, l->width_mm, l->room_mm);
      if (l->scale < 0.75)
        bad_line("%s: the %s '%s' is shrunk to %.2f of its size", name,
                 role[l->role], l->text, l->scale);
      if (l->clear_mm < 0.0)
        bad_line("%s: the %s '%s' overlaps its neighbour by %.1f mm", name,
                 role[l->role], l->text, -l->clear_mm);
    }
    /* One title and one subtitle per page (fig1: per snapshot). */
    assert_true(count[PLOT_TEXT_TITLE] >= 1);
    if (count[PLOT_TEXT_SUB] != count[PLOT_TEXT_TITLE] ||
        count[PLOT_TEXT_NOTE] > count[PLOT_TEXT_TITLE])
      bad_line("%s: %d titles, %d subtitles, %d notes", name,
               count[PLOT_TEXT_TITLE], count[PLOT_TEXT_SUB],
               count[PLOT_TEXT_NOTE]);
  }
  /* A sweep's phase diagram: the page's title and subtitle above the two
   * panels' (the sweep's own words, its longest subtitle). */
  static const double fab[2] = {0.3, 0.8}, fbb[2] = {0.5, 1.0};
  static const double radial[4] = {0.74, 0.36, 0.55, 0.08};
  static const double axial[4] = {0.006, 0.008, 0.014, 0.011};
  const drumca_phase_map map = {
      2,
      2,
      fab,
      fbb,
      radial,
      axial,
      0.4,
      "Segregation over f#dAB#u × f#dBB#u",
      "10×32×40, h#d0#u = 16, f#dAA#u = 0.4, r = 30, λ = 0.5, downhill "
      "friction side; at step 200, each cell the mean over its seeds"};
  plot_text_line phase[16];
  plot_layout_trace(phase, 16);
  assert_int_equal(drumca_plot_phase(&map, out, "phase.png", &err), DRUMCA_OK);
  const size_t np = plot_layout_count();
  plot_layout_trace(NULL, 0);
  int titles = 0, subs = 0;
  for (size_t i = 0; i < np && i < 16; i++) {
    const plot_text_line *l = &phase[i];
    titles += l->role == PLOT_TEXT_TITLE;
    subs += l->role == PLOT_TEXT_SUB;
    if (l->width_mm > l->room_mm || l->scale < 0.75 || l->clear_mm < 0.0 ||
        strchr(l->text, '\n') != NULL)
      bad_line("phase: '%s': %.0f mm in %.0f, scale %.2f, clear %.1f mm",
               l->text, l->width_mm, l->room_mm, l->scale, l->clear_mm);
  }
  assert_int_equal(titles, 3); /* the page's and each panel's */
  assert_int_equal(subs, 3);
  /* The estimate is what the layout trusts: it must not fall short of
   * what cairo draws (the first page of each figure is enough). */
  for (int f = 0; f < DRUMCA_FIG_COUNT; f++)
    for (size_t i = 0; i < n[f] && i < 3; i++) {
      const plot_text_line *l = &lines[f][i];
      const double ink = ink_width_mm(l->text, l->height_mm);
      if (ink > l->width_mm || ink > l->room_mm)
        bad_line("%s: '%s' draws %.1f mm wide, estimated %.1f, room %.1f",
                 drumca_figure_name((drumca_figure)f), l->text, ink,
                 l->width_mm, l->room_mm);
    }
  drumca_plot_shutdown();
  assert_int_equal(bad, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(test_table_by_name, setup, teardown),
      cmocka_unit_test_setup_teardown(test_table_header_only, setup, teardown),
      cmocka_unit_test_setup_teardown(test_table_bad, setup, teardown),
      cmocka_unit_test_setup_teardown(test_table_missing, setup, teardown),
      cmocka_unit_test(test_core_height),
      cmocka_unit_test(test_plateaus),
      cmocka_unit_test(test_select),
      cmocka_unit_test_setup_teardown(test_run_missing, setup, teardown),
      cmocka_unit_test_setup_teardown(test_run_not_snapshots, setup, teardown),
      cmocka_unit_test(test_file_whole),
      cmocka_unit_test_setup_teardown(test_titles_layout, setup, teardown),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
