/*
 * figures.c: every figure of `drumca plot` (plot.h, docs/figures.md) and
 * the phase diagram of `drumca sweep` (docs/sweep.md), drawn with PLplot's
 * pngcairo device, one PLplot session (plinit .. plend1) per file.
 *
 * Invariant: the data of a figure are read, checked and derived before
 * PLplot is started, so that drawing allocates nothing of ours and a PLplot
 * failure (plexit, caught by longjmp) leaks nothing; PLplot's own messages
 * go to a buffer (plsError), never to stderr; a figure appears at its
 * final name only when PLplot finished it, no write of it failed and the
 * file is whole (plot_file_whole), else the old one is kept.
 */
#define _GNU_SOURCE /* fopencookie */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <plplot.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "drumca/observe.h"
#include "io/atomic_file.h"
#include "plot_internal.h"

#define PLOT_PI 3.14159265358979323846

/* The base character scale (plschr); the cairo device's default characters
 * are large for these page sizes. */
#define CH 0.72

/* ------------------------------------------------------------ colours -- */

enum {
  C_BG = 0,
  C_FG,
  C_RED,
  C_BLUE,
  C_GREEN,
  C_ORANGE,
  C_PURPLE,
  C_GREY,
  C_LGREY,
  C_A,     /* A grains: light */
  C_B,     /* B grains: dark */
  C_EMPTY, /* empty cells: white */
  C_PLAT_UP,
  C_PLAT_LO,
  C_DGREY,
  C_SPLIT,
  C_SURF,
  C_NCOL
};

static const PLINT pal_r[C_NCOL] = {255, 0,  214, 31,  44,  255, 148, 127, 225,
                                    240, 92, 255, 198, 253, 80,  90,  175};
static const PLINT pal_g[C_NCOL] = {255, 0,  39,  119, 160, 127, 103, 127, 225,
                                    222, 52, 255, 222, 215, 80,  90,  190};
static const PLINT pal_b[C_NCOL] = {255, 0,  40,  180, 44,  14, 189, 127, 225,
                                    160, 22, 255, 244, 175, 80, 90,  225};

/* cmap1 for a mixing ratio: 0 (all A) light straw .. 1 (all B) dark brown,
 * the colours of A and B in the other figures. */
static void cmap1_rho(void) {
  const PLFLT pos[4] = {0.0, 0.35, 0.7, 1.0};
  const PLFLT r[4] = {0.98, 0.90, 0.66, 0.30};
  const PLFLT g[4] = {0.95, 0.74, 0.40, 0.15};
  const PLFLT b[4] = {0.82, 0.45, 0.16, 0.05};
  plscmap1n(256);
  plscmap1l(1, 4, pos, r, g, b, NULL);
}

/* ------------------------------------------------------ PLplot session -- */

static jmp_buf g_jmp;
static bool g_armed, g_poisoned;
static char g_exit_msg[256];
static PLINT g_pl_code;
static char g_pl_msg[1024];

/* PLplot's fatal-error hook: instead of letting plexit print and exit, jump
 * back to render(), which reports the message. */
static int on_plexit(PLCHAR_VECTOR msg) {
  snprintf(g_exit_msg, sizeof g_exit_msg, "%s", msg != NULL ? msg : "");
  if (g_armed) {
    g_armed = false;
    longjmp(g_jmp, 1);
  }
  return 1;
}

/* Where a figure goes: the directory and the file format. */
typedef struct figure_dest {
  const char *dir;
  drumca_plot_format format;
} figure_dest;

/* Each format's PLplot device and file suffix. */
static const struct {
  const char *device, *suffix;
} formats[] = {
    [DRUMCA_PLOT_PNG] = {"pngcairo", ".png"},
    [DRUMCA_PLOT_SVG] = {"svgcairo", ".svg"},
    [DRUMCA_PLOT_PDF] = {"pdfcairo", ".pdf"},
};

static uint32_t be32(const unsigned char *p) {
  return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 |
         p[3];
}

/* Whether buf[0..n) ends in text after stripping trailing white space. */
static bool ends_with(const unsigned char *buf, size_t n, const char *text) {
  while (n > 0 && (buf[n - 1] == '\n' || buf[n - 1] == '\r' ||
                   buf[n - 1] == ' ' || buf[n - 1] == '\t'))
    n--;
  const size_t k = strlen(text);
  return n >= k && memcmp(buf + n - k, text, k) == 0;
}

bool plot_file_whole(const unsigned char *buf, size_t n,
                     drumca_plot_format format) {
  switch (format) {
  case DRUMCA_PLOT_PNG: {
    static const unsigned char sig[8] = {0x89, 'P',  'N',  'G',
                                         '\r', '\n', 0x1a, '\n'};
    if (n < sizeof sig || memcmp(buf, sig, sizeof sig) != 0)
      return false;
    /* Every chunk, IHDR first, each with its CRC, to an IEND that ends the
     * file: a write lost anywhere breaks one of them. */
    for (size_t off = sizeof sig; n - off >= 12;) {
      const uint32_t len = be32(buf + off);
      if (len > n - off - 12)
        return false;
      const unsigned char *type = buf + off + 4;
      if (off == sizeof sig && memcmp(type, "IHDR", 4) != 0)
        return false;
      const uLong crc = crc32(0L, type, (uInt)len + 4);
      if (be32(type + 4 + len) != (uint32_t)crc)
        return false;
      off += 12 + (size_t)len;
      if (memcmp(type, "IEND", 4) == 0)
        return len == 0 && off == n;
    }
    return false;
  }
  case DRUMCA_PLOT_SVG:
    return n >= 5 && memcmp(buf, "<?xml", 5) == 0 &&
           ends_with(buf, n, "</svg>");
  case DRUMCA_PLOT_PDF:
    return n >= 5 && memcmp(buf, "%PDF-", 5) == 0 && ends_with(buf, n, "%%EOF");
  }
  return false;
}

/* The stream PLplot writes a figure through (plsfile): its writes go to
 * fd and the first failed one is kept in error, since PLplot's cairo
 * devices neither check a write nor the fclose of their file. Static, as
 * PLplot may hold the stream past a failed session. */
static struct {
  int fd, error;
  bool closed;
} g_sink;

static ssize_t sink_write(void *cookie, const char *buf, size_t n) {
  (void)cookie;
  for (size_t done = 0; done < n;) {
    const ssize_t w = write(g_sink.fd, buf + done, n - done);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0) {
      if (g_sink.error == 0)
        g_sink.error = w < 0 ? errno : EIO;
      return -1;
    }
    done += (size_t)w;
  }
  return (ssize_t)n;
}

/* The descriptor stays ours: it is read back and closed by figure_file. */
static int sink_close(void *cookie) {
  (void)cookie;
  g_sink.closed = true;
  return 0;
}

/* Whether this PLplot has device `name` (the cairo ones come with the
 * Debian package plplot-driver-cairo). */
static bool have_device(const char *name) {
  PLCHAR_VECTOR menu[256], names[256];
  PLCHAR_VECTOR *pm = menu, *pn = names;
  int n = 256;
  plgDevs(&pm, &pn, &n);
  for (int i = 0; i < n && i < 256; i++)
    if (names[i] != NULL && strcmp(names[i], name) == 0)
      return true;
  return false;
}

typedef void (*draw_fn)(const void *ctx);

/* One PLplot session drawing into the stream file (which PLplot closes). */
static drumca_status render(FILE *file, const char *device, int width,
                            int height, draw_fn draw, const void *ctx,
                            drumca_error *err) {
  if (g_poisoned)
    return drumca_fail(err, DRUMCA_EIO,
                       "PLplot failed earlier (%s); no further figures",
                       g_exit_msg);
  if (!have_device(device))
    return drumca_fail(err, DRUMCA_EIO,
                       "PLplot has no %s device (install the Debian "
                       "package plplot-driver-cairo)",
                       device);
  g_pl_code = 0;
  g_pl_msg[0] = '\0';
  plsexit(on_plexit);
  if (setjmp(g_jmp) != 0) {
    g_poisoned = true;
    return drumca_fail(err, DRUMCA_EIO, "PLplot: %s", g_exit_msg);
  }
  g_armed = true;
  plsdev(device);
  plsfile(file);
  plspage(0.0, 0.0, width, height, 0, 0);
  plscmap0(pal_r, pal_g, pal_b, C_NCOL);
  plscolbg(255, 255, 255);
  plsError(&g_pl_code, g_pl_msg);
  plinit();
  plsError(&g_pl_code, g_pl_msg);
  pladv(0);
  plschr(0.0, CH);
  draw(ctx);
  plend1();
  g_armed = false;
  if (g_pl_code != 0) {
    size_t len = strlen(g_pl_msg);
    while (len > 0 && (g_pl_msg[len - 1] == '\n' || g_pl_msg[len - 1] == ' '))
      g_pl_msg[--len] = '\0';
    const char *m = g_pl_msg + strspn(g_pl_msg, "\n ");
    return drumca_fail(err, DRUMCA_EIO, "PLplot: %s", m);
  }
  return DRUMCA_OK;
}

/* Reads the file at fd back whole and checks it (plot_file_whole):
 * DRUMCA_OK, or DRUMCA_EIO naming tmp when it cannot be read or is cut
 * short, DRUMCA_ENOMEM. */
static drumca_status check_whole(int fd, const char *tmp,
                                 drumca_plot_format format, drumca_error *err) {
  struct stat sb;
  if (fstat(fd, &sb) != 0)
    return drumca_fail(err, DRUMCA_EIO, "cannot read back %s: %s", tmp,
                       strerror(errno));
  const size_t n = (size_t)sb.st_size;
  unsigned char *buf = malloc(n > 0 ? n : 1);
  if (buf == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory reading back %s",
                       tmp);
  size_t got = 0;
  while (got < n) {
    const ssize_t r = pread(fd, buf + got, n - got, (off_t)got);
    if (r < 0 && errno == EINTR)
      continue;
    if (r <= 0)
      break;
    got += (size_t)r;
  }
  drumca_status st = DRUMCA_OK;
  if (got != n)
    st = drumca_fail(err, DRUMCA_EIO, "cannot read back %s: %s", tmp,
                     strerror(errno));
  else if (!plot_file_whole(buf, n, format))
    st = drumca_fail(err, DRUMCA_EIO,
                     "PLplot left %s incomplete (%zu bytes, no whole %s file)",
                     tmp, n, formats[format].suffix + 1);
  free(buf);
  return st;
}

/* Draws name (e.g. "fig3_profile.png"; its ".png" becomes the format's
 * suffix) into dest's directory via name.tmp. */
static drumca_status figure_file(const figure_dest *dest, const char *name,
                                 int width, int height, draw_fn draw,
                                 const void *ctx, drumca_plot_report report,
                                 void *rctx, drumca_error *err) {
  char path[PLOT_PATH_MAX], tmp[PLOT_PATH_MAX + 8], file[256];
  const size_t stem = strlen(name) > 4 ? strlen(name) - 4 : strlen(name);
  snprintf(file, sizeof file, "%.*s%s", (int)stem, name,
           formats[dest->format].suffix);
  drumca_status st = plot_path(path, sizeof path, dest->dir, file, err);
  if (st != DRUMCA_OK)
    return st;
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  /* The file is ours, created new: a stale temp file is removed (a link
   * there is removed, never followed), and PLplot is given the stream, so
   * it neither opens a name (it would prompt on stdin for another when it
   * cannot) nor writes unchecked. */
  if (unlink(tmp) != 0 && errno != ENOENT)
    return drumca_fail(err, DRUMCA_EIO, "cannot remove the stale %s: %s", tmp,
                       strerror(errno));
  g_sink.fd =
      open(tmp, O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (g_sink.fd < 0)
    return drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", tmp,
                       strerror(errno));
  g_sink.error = 0;
  g_sink.closed = false;
  FILE *f = fopencookie(
      NULL, "wb",
      (cookie_io_functions_t){.write = sink_write, .close = sink_close});
  if (f == NULL) {
    st = drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", tmp,
                     strerror(errno));
  } else {
    const bool poisoned = g_poisoned;
    st = render(f, formats[dest->format].device, width, height, draw, ctx, err);
    /* A session that PLplot aborted (plexit) may still hold the stream: it
     * is left to it. */
    if (!g_sink.closed && g_poisoned == poisoned)
      fclose(f);
  }
  if (st == DRUMCA_OK && g_sink.error != 0)
    st = drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", tmp,
                     strerror(g_sink.error));
  if (st == DRUMCA_OK)
    st = check_whole(g_sink.fd, tmp, dest->format, err);
  close(g_sink.fd);
  g_sink.fd = -1;
  if (st != DRUMCA_OK) {
    unlink(tmp);
    return st;
  }
  /* PLplot closed tmp without an fsync: install syncs it, renames it over
   * path and syncs the directory, removing tmp if any of that fails. */
  st = drumca_atomic_install(tmp, path, err);
  if (st != DRUMCA_OK)
    return st;
  if (report != NULL)
    report(rctx, path, NULL);
  return DRUMCA_OK;
}

static void skip(drumca_plot_report report, void *rctx, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static void skip(drumca_plot_report report, void *rctx, const char *fmt, ...) {
  char note[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(note, sizeof note, fmt, ap);
  va_end(ap);
  if (report != NULL)
    report(rctx, NULL, note);
}

/* -------------------------------------------------------- draw helpers -- */

/* Title (large), one or two subtitle lines (small: the run's parameters,
 * then details; sub2 may be NULL) and axis labels. */
static void titles(const char *xlab, const char *ylab, const char *title,
                   const char *sub, const char *sub2) {
  plcol0(C_FG);
  plschr(0.0, 1.3 * CH);
  plmtex("t", sub2 != NULL ? 3.7 : 2.2, 0.5, 0.5, title);
  plschr(0.0, 0.95 * CH);
  plmtex("t", sub2 != NULL ? 2.9 : 0.9, 0.5, 0.5, sub);
  if (sub2 != NULL)
    plmtex("t", 0.9, 0.5, 0.5, sub2);
  plschr(0.0, 1.05 * CH);
  if (xlab != NULL)
    plmtex("b", 3.0, 0.5, 0.5, xlab);
  if (ylab != NULL)
    plmtex("l", 4.0, 0.5, 0.5, ylab);
  plschr(0.0, CH);
}

/* A filled axis-aligned rectangle. */
static void rect(PLFLT x0, PLFLT x1, PLFLT y0, PLFLT y1) {
  const PLFLT x[4] = {x0, x1, x1, x0}, y[4] = {y0, y0, y1, y1};
  plfill(4, x, y);
}

/* Half a pixel in world units along x and y of the current viewport, by
 * which adjacent rectangles overlap so that antialiasing leaves no seams. */
static void half_pixel(int width, int height, PLFLT *px, PLFLT *py) {
  PLFLT dx0, dx1, dy0, dy1, wx0, wx1, wy0, wy1;
  plgvpd(&dx0, &dx1, &dy0, &dy1);
  plgvpw(&wx0, &wx1, &wy0, &wy1);
  *px = 0.5 * fabs(wx1 - wx0) / ((dx1 - dx0) * width);
  *py = 0.5 * fabs(wy1 - wy0) / ((dy1 - dy0) * height);
}

/* A legend of n colour boxes, in one row below the viewport. */
static void box_legend(int n, const PLINT *colors, PLCHAR_VECTOR *text,
                       PLFLT y_offset) {
  PLINT opt[8], tcol[8], pat[8], lcol[8], lsty[8], scol[8], snum[8];
  PLFLT scale[8], bw[8], lw[8], ss[8];
  PLCHAR_VECTOR sym[8];
  for (int i = 0; i < n && i < 8; i++) {
    opt[i] = PL_LEGEND_COLOR_BOX;
    tcol[i] = C_FG;
    pat[i] = 0;
    scale[i] = 0.9;
    bw[i] = 1.0;
    lcol[i] = C_FG;
    lsty[i] = 1;
    lw[i] = 1.0;
    scol[i] = C_FG;
    ss[i] = 1.0;
    snum[i] = 1;
    sym[i] = "";
  }
  PLFLT w, h;
  plschr(0.0, CH);
  pllegend(&w, &h,
           PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX | PL_LEGEND_ROW_MAJOR,
           PL_POSITION_BOTTOM | PL_POSITION_OUTSIDE | PL_POSITION_VIEWPORT, 0.0,
           y_offset, 0.04, C_LGREY, C_FG, 1, 1, n, n, opt, 1.0, CH, 2.0, 0.0,
           tcol, text, colors, pat, scale, bw, lcol, lsty, lw, scol, ss, snum,
           sym);
}

/* A legend of n line entries (colour, style), top right inside. */
static void line_legend(int n, const PLINT *colors, const PLINT *styles,
                        PLCHAR_VECTOR *text, PLINT position) {
  PLINT opt[8], tcol[8], pat[8], bcol[8], scol[8], snum[8];
  PLFLT scale[8], bw[8], lw[8], ss[8];
  PLCHAR_VECTOR sym[8];
  for (int i = 0; i < n && i < 8; i++) {
    opt[i] = PL_LEGEND_LINE;
    tcol[i] = C_FG;
    pat[i] = 0;
    bcol[i] = C_BG;
    scale[i] = 1.0;
    bw[i] = 1.0;
    lw[i] = 2.5;
    scol[i] = colors[i];
    ss[i] = 1.0;
    snum[i] = 1;
    sym[i] = "";
  }
  PLFLT w, h;
  plschr(0.0, 0.95 * CH);
  pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position,
           0.02, 0.02, 0.08, C_BG, C_FG, 1, n, 1, n, opt, 1.0, 0.95 * CH, 2.0,
           0.0, tcol, text, bcol, pat, scale, bw, colors, styles, lw, scol, ss,
           snum, sym);
  plschr(0.0, CH);
}

/* A colour bar of cmap1 to the right of the viewport, for values lo..hi. */
static void colour_bar(PLFLT lo, PLFLT hi, const char *label) {
  PLINT label_opts[1] = {PL_COLORBAR_LABEL_TOP};
  PLCHAR_VECTOR labels[1] = {label};
  PLCHAR_VECTOR axis_opts[1] = {"bcvtm"};
  PLFLT ticks[1] = {0.0};
  PLINT sub_ticks[1] = {0};
  PLINT n_values[1] = {2};
  PLFLT vals[2] = {lo, hi};
  const PLFLT *values[1] = {vals};
  PLFLT w, h;
  plcol0(C_FG);
  plschr(0.0, 0.95 * CH);
  plcolorbar(&w, &h, PL_COLORBAR_IMAGE,
             PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | PL_POSITION_VIEWPORT,
             0.015, 0.0, 0.025, 0.85, C_BG, C_FG, 1, 0.0, 0.0, 0, 0.0, 1,
             label_opts, labels, 1, axis_opts, ticks, sub_ticks, n_values,
             (PLFLT_MATRIX)values);
  plschr(0.0, CH);
}

/* A row-pointer matrix n0 x n1 of PLFLT (zeroed). */
typedef struct mat {
  PLFLT *data;
  PLFLT **rows;
  int n0, n1;
} mat;

static bool mat_alloc(mat *m, int n0, int n1) {
  m->n0 = n0;
  m->n1 = n1;
  m->data = calloc((size_t)n0 * (size_t)n1, sizeof *m->data);
  m->rows = malloc((size_t)n0 * sizeof *m->rows);
  if (m->data == NULL || m->rows == NULL) {
    free(m->data);
    free(m->rows);
    m->data = NULL;
    m->rows = NULL;
    return false;
  }
  for (int i = 0; i < n0; i++)
    m->rows[i] = m->data + (size_t)i * (size_t)n1;
  return true;
}

static void mat_free(mat *m) {
  free(m->data);
  free(m->rows);
  m->data = NULL;
  m->rows = NULL;
}

#define MAT(m) ((PLFLT_MATRIX)(m).rows)

/* --------------------------------------------------------- snapshots -- */

typedef struct snap_ctx {
  const drumca_plot_run *run;
  const uint8_t *sigma;
  long t;
  int width, height;
  int *h;              /* nx * ny column heights */
  mat zh;              /* fig1_core: ny x nx free surface */
  mat zc;              /* fig1_core: ny x nx core top */
  PLFLT *xs;           /* ny node coordinates (y + 0.5) */
  PLFLT *ys;           /* nx node coordinates (x + 0.5) */
  double core_frac;    /* columns whose core reaches the surface */
  double top_a, top_b; /* fractions of columns with A, B on top */
  int hmax;
} snap_ctx;

#define SIG(c, x, y, z)                                                        \
  ((c)->sigma[((size_t)(x) * (size_t)(c)->run->ny + (size_t)(y)) *             \
                  (size_t)(c)->run->nz +                                       \
              (size_t)(z)])

static int top_species(const snap_ctx *c, int x, int y) {
  const int h = c->h[(size_t)x * (size_t)c->run->ny + (size_t)y];
  return h > 0 ? SIG(c, x, y, h - 1) : 0;
}

static void draw_top(const void *p) {
  const snap_ctx *c = p;
  const drumca_plot_run *run = c->run;
  plvpor(0.05, 0.98, 0.30, 0.80);
  plwind(0.0, run->ny, run->nx, 0.0); /* x = 0 (uphill) at the top */
  PLFLT px, py;
  half_pixel(c->width, c->height, &px, &py);
  static const PLINT colour[3] = {C_EMPTY, C_A, C_B};
  for (int x = 0; x < run->nx; x++) {
    int y0 = 0;
    for (int y = 1; y <= run->ny; y++) {
      if (y < run->ny && top_species(c, x, y) == top_species(c, x, y0))
        continue;
      plcol0(colour[top_species(c, x, y0)]);
      rect(y0, y + px, x, x + 1 + py);
      y0 = y;
    }
  }
  plcol0(C_FG);
  plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
  char title[160];
  snprintf(title, sizeof title,
           "Surface seen from above: species of the top grain, t = %ld", c->t);
  titles("y (along the drum axis)", "x (across)", title, run->params,
         "x is stretched; x = 0 (the high side) at the top, the surface runs "
         "downhill down the page");
  char la[64], lb[64];
  snprintf(la, sizeof la, "A on top (%.0f%% of columns)", 100.0 * c->top_a);
  snprintf(lb, sizeof lb, "B on top (%.0f%%)", 100.0 * c->top_b);
  const PLINT colors[3] = {C_A, C_B, C_EMPTY};
  PLCHAR_VECTOR text[3] = {la, lb, "empty column"};
  box_legend(3, colors, text, 0.30);
}

static void draw_front(const void *p) {
  const snap_ctx *c = p;
  const drumca_plot_run *run = c->run;
  plvpor(0.05, 0.98, 0.26, 0.82);
  plwind(0.0, run->ny, 0.0, run->nz);
  PLFLT px, py;
  half_pixel(c->width, c->height, &px, &py);
  static const PLINT colour[3] = {C_EMPTY, C_A, C_B};
  for (int z = 0; z < run->nz; z++) {
    int y0 = 0;
    for (int y = 1; y <= run->ny; y++) {
      if (y < run->ny && SIG(c, 0, y, z) == SIG(c, 0, y0, z))
        continue;
      plcol0(colour[SIG(c, 0, y0, z)]);
      rect(y0, y + px, z, z + 1 + py);
      y0 = y;
    }
  }
  plcol0(C_FG);
  plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
  char title[160];
  snprintf(title, sizeof title, "The front wall x = 0: σ(0, y, z) at t = %ld",
           c->t);
  titles("y (along the drum axis)", "z (height)", title, run->params,
         "the face of the box on the high side (paper Fig. 1d: do the B "
         "bands reach the front wall?)");
  const PLINT colors[3] = {C_A, C_B, C_EMPTY};
  PLCHAR_VECTOR text[3] = {"A", "B", "empty"};
  box_legend(3, colors, text, 0.22);
}

static void draw_core(const void *p) {
  const snap_ctx *c = p;
  const drumca_plot_run *run = c->run;
  const PLFLT zmax = c->hmax > 0 ? c->hmax + 1 : 1;
  /* A long box like the paper's: the axis 6.5 units long, the width 1.6
   * (x is stretched: 4 times y's scale when ny = 200, nx = 10), the height
   * 1.5. */
  plvpor(0.0, 0.90, 0.08, 0.86);
  plwind(-3.9, 3.9, -1.9, 2.9);
  enum { ALT = 32, AZ = 28 };
  const PLFLT basex = 6.5, basey = 1.6, height = 1.5;
  plw3d(basex, basey, height, 0.0, run->ny, 0.0, run->nx, 0.0, zmax, ALT, AZ);
  plcol0(C_FG);
  const PLFLT ztick = zmax > 40 ? 20.0 : zmax > 16 ? 10.0 : 5.0;
  /* The z numbers and label are written here, not by plbox3: PLplot
   * writes the numbers along the slanted base edge and a good part of a
   * tick interval above their ticks, so at this view each sat among the
   * minor ticks of the next interval, which seemed to strike through it;
   * and its label stands at a fixed distance that three digits reach.
   * Here each number is level with its tick, upright, left of the axis,
   * and the label left of the widest. */
  plbox3("bnstu", "y (along the axis)", 0.0, 0, "bnstu", "x (across)", 0.0, 0,
         "bst", "", ztick, 5);
  {
    /* plw3d's projection (PLplot's plP_w3wcx/y, not public): the z axis
     * plbox3 draws at this azimuth stands at (y = 0, x = nx). */
    const double pi = 3.14159265358979323846;
    const double az = AZ * pi / 180.0, alt = ALT * pi / 180.0;
    const double cx = basex / run->ny, cy = basey / run->nx;
    const double dx = -0.5 * run->ny, dy = 0.5 * run->nx;
    const double wx = cx * cos(az) * dx - cy * sin(az) * dy;
    const double wy0 =
        cx * sin(az) * sin(alt) * dx + cy * cos(az) * sin(alt) * dy;
    const double zs = height / zmax * cos(alt);
    /* World units per mm, from the viewport's width. */
    PLFLT sx0, sx1, sy0, sy1, vx0, vx1, vy0, vy1, wx0, wx1, wy_0, wy_1;
    plgspa(&sx0, &sx1, &sy0, &sy1);
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    plgvpw(&wx0, &wx1, &wy_0, &wy_1);
    const double per_mm = (wx1 - wx0) / ((vx1 - vx0) * (sx1 - sx0));
    plschr(0.0, 0.95 * CH);
    PLFLT def_mm, ht_mm;
    plgchr(&def_mm, &ht_mm);
    const double gap = 0.8 * ht_mm * per_mm;
    char num[32];
    size_t widest = 1;
    for (PLFLT z = 0.0; z <= zmax + 1e-9; z += ztick) {
      snprintf(num, sizeof num, "%.0f", z);
      widest = strlen(num) > widest ? strlen(num) : widest;
      plptex(wx - gap, wy0 + zs * z, 1.0, 0.0, 1.0, num);
    }
    plschr(0.0, CH);
    plgchr(&def_mm, &ht_mm);
    /* A digit is about 0.75 of the character height wide. */
    const double lx = wx - gap - (0.75 * (double)widest + 1.5) * ht_mm * per_mm;
    plptex(lx, wy0 + 0.5 * zs * zmax, 0.0, 1.0, 0.5, "height z");
  }

  /* The B core, coloured by its height: pale at 0 (no core), brown up. */
  {
    const PLFLT pos[3] = {0.0, 0.04, 1.0};
    const PLFLT r[3] = {0.90, 0.66, 0.22};
    const PLFLT g[3] = {0.90, 0.42, 0.11};
    const PLFLT b[3] = {0.90, 0.20, 0.03};
    plscmap1n(128);
    plscmap1l(1, 3, pos, r, g, b, NULL);
  }
  plsurf3d(c->xs, c->ys, MAT(c->zc), run->ny, run->nx, MAG_COLOR, NULL, 0);
  colour_bar(0.0, zmax, "core top");

  /* The free surface on top, light and translucent, shaded by a light
   * source so that its slope shows. */
  {
    const PLFLT pos[2] = {0.0, 1.0};
    const PLFLT r[2] = {0.45, 0.92};
    const PLFLT g[2] = {0.55, 0.95};
    const PLFLT b[2] = {0.75, 1.00};
    const PLFLT a[2] = {0.40, 0.40};
    plscmap1n(128);
    plscmap1la(1, 2, pos, r, g, b, a, NULL);
  }
  pllightsource((PLFLT)run->ny, (PLFLT)run->nx * 3.0, zmax * 4.0);
  plsurf3d(c->xs, c->ys, MAT(c->zh), run->ny, run->nx, 0, NULL, 0);

  plvpor(0.0, 0.90, 0.08, 0.86);
  plwind(0.0, 1.0, 0.0, 1.0);
  char title[160], sub2[400];
  snprintf(title, sizeof title,
           "The B core under the free surface h(x, y), t = %ld", c->t);
  snprintf(sub2, sizeof sub2,
           "core top: the height k with the most B minus A cells below it "
           "(docs/figures.md); B reaches the surface in %.0f%% of the columns",
           100.0 * c->core_frac);
  titles(NULL, NULL, title, run->params, sub2);
  const PLINT colors[2] = {C_SURF, C_B};
  PLCHAR_VECTOR text[2] = {"free surface h (translucent)",
                           "top of the B core (colour = height)"};
  box_legend(2, colors, text, 0.02);
}

static void snap_free(snap_ctx *c) {
  free(c->h);
  free(c->xs);
  free(c->ys);
  mat_free(&c->zh);
  mat_free(&c->zc);
}

static drumca_status snap_prepare(snap_ctx *c, bool core, drumca_error *err) {
  const drumca_plot_run *run = c->run;
  const int nx = run->nx, ny = run->ny;
  c->h = malloc((size_t)nx * (size_t)ny * sizeof *c->h);
  if (c->h == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  int top[3] = {0, 0, 0}, reach = 0, nonempty = 0;
  c->hmax = 0;
  for (int x = 0; x < nx; x++)
    for (int y = 0; y < ny; y++) {
      int h = 0;
      while (h < run->nz && SIG(c, x, y, h) != 0)
        h++;
      c->h[(size_t)x * (size_t)ny + (size_t)y] = h;
      c->hmax = h > c->hmax ? h : c->hmax;
      top[top_species(c, x, y)]++;
      if (h > 0) {
        nonempty++;
        const uint8_t *col = &SIG(c, x, y, 0);
        reach += drumca_core_height(col, h) == h;
      }
    }
  const double cols = (double)nx * (double)ny;
  c->top_a = top[1] / cols;
  c->top_b = top[2] / cols;
  c->core_frac = nonempty > 0 ? (double)reach / nonempty : 0.0;
  if (!core)
    return DRUMCA_OK;
  c->xs = malloc((size_t)ny * sizeof *c->xs);
  c->ys = malloc((size_t)nx * sizeof *c->ys);
  if (c->xs == NULL || c->ys == NULL || !mat_alloc(&c->zh, ny, nx) ||
      !mat_alloc(&c->zc, ny, nx))
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  for (int y = 0; y < ny; y++)
    c->xs[y] = y + 0.5;
  for (int x = 0; x < nx; x++)
    c->ys[x] = x + 0.5;
  for (int x = 0; x < nx; x++)
    for (int y = 0; y < ny; y++) {
      const int h = c->h[(size_t)x * (size_t)ny + (size_t)y];
      c->zh.rows[y][x] = h;
      c->zc.rows[y][x] = drumca_core_height(&SIG(c, x, y, 0), h);
    }
  return DRUMCA_OK;
}

static drumca_status fig_snapshots(const drumca_plot_run *run,
                                   drumca_figure fig, const figure_dest *dest,
                                   drumca_plot_report report, void *rctx,
                                   drumca_error *err) {
  if (run->nsnaps == 0) {
    skip(report, rctx,
         "%s: no sigma_<t>.npy snapshot in %s (run with "
         "--snapshot-at)",
         drumca_figure_name(fig), run->dir);
    return DRUMCA_OK;
  }
  for (size_t i = 0; i < run->nsnaps; i++) {
    snap_ctx c;
    memset(&c, 0, sizeof c);
    c.run = run;
    c.t = run->snaps[i];
    uint8_t *sigma = NULL;
    drumca_status st = plot_read_sigma(run, c.t, &sigma, err);
    if (st != DRUMCA_OK)
      return st;
    c.sigma = sigma;
    st = snap_prepare(&c, fig == DRUMCA_FIG1_CORE, err);
    char name[96];
    if (st == DRUMCA_OK) {
      draw_fn draw = draw_top;
      const char *stem = "fig1_top";
      c.width = 1600;
      c.height = 560;
      if (fig == DRUMCA_FIG1_FRONT) {
        draw = draw_front;
        stem = "fig1_front";
        c.height = 640;
      } else if (fig == DRUMCA_FIG1_CORE) {
        draw = draw_core;
        stem = "fig1_core";
        c.height = 820;
      }
      snprintf(name, sizeof name, "%s_%ld.png", stem, c.t);
      st = figure_file(dest, name, c.width, c.height, draw, &c, report, rctx,
                       err);
    }
    snap_free(&c);
    free(sigma);
    if (st != DRUMCA_OK)
      return st;
  }
  return DRUMCA_OK;
}

/* ------------------------------------------------------------ profile -- */

typedef struct profile_ctx {
  const drumca_plot_run *run;
  PLFLT *xs; /* nx column positions */
  drumca_plateau up, lo;
  int nplateaus;
  double tau;
} profile_ctx;

static void draw_profile(const void *p) {
  const profile_ctx *c = p;
  const drumca_plot_run *run = c->run;
  const int nx = run->nx;
  double hmax = 0.0;
  for (int x = 0; x < nx; x++)
    hmax = run->profile[x] > hmax ? run->profile[x] : hmax;
  const PLFLT ytop = hmax > 0 ? 1.15 * hmax : 1.0;
  plvpor(0.10, 0.95, 0.12, 0.86);
  plwind(-0.5, nx - 0.5, 0.0, ytop);
  /* Plateaus, shaded over their columns. */
  if (c->nplateaus > 0) {
    plcol0(C_PLAT_UP);
    rect(c->up.x0 - 0.5, c->up.x1 + 0.5, 0.0, ytop);
    if (c->nplateaus > 1) {
      plcol0(C_PLAT_LO);
      rect(c->lo.x0 - 0.5, c->lo.x1 + 0.5, 0.0, ytop);
    }
  }
  /* The rotation's split plane. */
  plcol0(C_SPLIT);
  pllsty(2);
  const PLFLT sx[2] = {nx / 2 - 0.5, nx / 2 - 0.5}, sy[2] = {0.0, ytop};
  plline(2, sx, sy);
  pllsty(1);
  plcol0(C_BLUE);
  plwidth(2.5);
  plline(nx, c->xs, run->profile);
  plwidth(1.0);
  plssym(0.0, 1.3);
  plpoin(nx, c->xs, run->profile, 17);
  plcol0(C_FG);
  plbox("bcnst", 1.0, 0, "bcnstv", 0.0, 0);
  char sub[400];
  snprintf(sub, sizeof sub,
           "averaged over y and over the samples with t ≥ %ld; shaded: the "
           "upper and the lower plateau",
           run->average_from);
  titles("x (across the drum; downhill →)", "mean height h(x)",
         "Mean surface profile h(x) (paper Fig. 3)", run->params, sub);
  char l0[96], l1[160], l2[160], l3[64];
  snprintf(l0, sizeof l0, "h(x)");
  if (c->nplateaus > 0)
    snprintf(l1, sizeof l1, "upper plateau x = %d..%d: width %d columns",
             c->up.x0, c->up.x1, c->up.x1 - c->up.x0 + 1);
  else
    snprintf(l1, sizeof l1, "no plateau (|Δh| < %.2f nowhere)", c->tau);
  if (c->nplateaus > 1)
    snprintf(l2, sizeof l2, "lower plateau x = %d..%d: width %d columns",
             c->lo.x0, c->lo.x1, c->lo.x1 - c->lo.x0 + 1);
  else
    snprintf(l2, sizeof l2, "no second plateau");
  snprintf(l3, sizeof l3, "plateau: |h(x+1) − h(x)| < %.2f", c->tau);
  PLINT opt[5] = {PL_LEGEND_LINE | PL_LEGEND_SYMBOL,
                  c->nplateaus > 0 ? PL_LEGEND_COLOR_BOX : PL_LEGEND_NONE,
                  c->nplateaus > 1 ? PL_LEGEND_COLOR_BOX : PL_LEGEND_NONE,
                  PL_LEGEND_NONE, PL_LEGEND_LINE};
  PLCHAR_VECTOR text[5] = {l0, l1, l2, l3, "split plane x = nx/2 (rotation)"};
  PLINT tcol[5] = {C_FG, C_FG, C_FG, C_FG, C_FG};
  PLINT bcol[5] = {C_BG, C_PLAT_UP, C_PLAT_LO, C_BG, C_BG};
  PLINT pat[5] = {0, 0, 0, 0, 0};
  PLFLT bscale[5] = {1, 1, 1, 1, 1}, bw[5] = {1, 1, 1, 1, 1};
  PLINT lcol[5] = {C_BLUE, C_BG, C_BG, C_BG, C_SPLIT};
  PLINT lsty[5] = {1, 1, 1, 1, 2};
  PLFLT lw[5] = {2.5, 1, 1, 1, 1.0};
  PLINT scol[5] = {C_BLUE, C_BLUE, C_BLUE, C_BLUE, C_BLUE};
  PLFLT ss[5] = {0.7, 1, 1, 1, 1};
  PLINT snum[5] = {2, 1, 1, 1, 1};
  PLCHAR_VECTOR sym[5] = {"●", "", "", "", ""};
  PLFLT w, h;
  plschr(0.0, 0.95 * CH);
  pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
           PL_POSITION_LEFT | PL_POSITION_BOTTOM | PL_POSITION_INSIDE, 0.02,
           0.02, 0.08, C_BG, C_FG, 1, 5, 1, 5, opt, 1.0, 0.95 * CH, 2.0, 0.0,
           tcol, text, bcol, pat, bscale, bw, lcol, lsty, lw, scol, ss, snum,
           sym);
}

static drumca_status fig_profile(const drumca_plot_run *run,
                                 const figure_dest *dest,
                                 drumca_plot_report report, void *rctx,
                                 drumca_error *err) {
  if (run->profile == NULL) {
    skip(report, rctx, "fig3_profile: %s", run->profile_note);
    return DRUMCA_OK;
  }
  for (int x = 0; x < run->nx; x++)
    if (isnan(run->profile[x])) {
      skip(report, rctx,
           "fig3_profile: profile_h.csv holds no averaged "
           "sample (NaN)");
      return DRUMCA_OK;
    }
  profile_ctx c;
  c.run = run;
  c.tau = drumca_plateau_threshold(run->profile, run->nx);
  c.nplateaus =
      drumca_find_plateaus(run->profile, run->nx, c.tau, &c.up, &c.lo);
  c.xs = malloc((size_t)run->nx * sizeof *c.xs);
  if (c.xs == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  for (int x = 0; x < run->nx; x++)
    c.xs[x] = x;
  const drumca_status st = figure_file(dest, "fig3_profile.png", 1100, 760,
                                       draw_profile, &c, report, rctx, err);
  free(c.xs);
  return st;
}

/* ------------------------------------------------------------- fig. 4 -- */

/* Axial (y) components of the arrows are multiplied by this, as the paper
 * magnifies its axial components. */
#define AXIAL_MAGNIFY 20.0

typedef struct field_ctx {
  const drumca_plot_run *run;
  const char *what; /* "grad h", "A flux", "B flux" */
  mat rho;          /* ny+2 x nx+2, rho_xy padded with its border */
  PLFLT *rx, *ry;   /* ny+2, nx+2 node positions of rho */
  mat u, v;         /* nb x nx arrow components (plot x = y, plot y = x) */
  PLFLT *xg, *yg;   /* nb, nx arrow positions */
  int nb, block;
  double max_x, max_y; /* largest |x|, |y| components (unmagnified) */
  double scale;
  bool per_step; /* fluxes: cells per step */
  int width, height;
} field_ctx;

static void draw_field(const void *p) {
  const field_ctx *c = p;
  const drumca_plot_run *run = c->run;
  const int nx = run->nx, ny = run->ny;
  plvpor(0.06, 0.90, 0.16, 0.84);
  plwind(0.0, ny, nx, 0.0);
  cmap1_rho();
  /* 20 shades over [0, 1], the outer levels just outside so that 0 and 1
   * are filled too. The inner levels are nudged off the multiples of 0.05,
   * values a mixing ratio of few grains often takes exactly: plshades
   * leaves holes where the data touch a level at a saddle. */
  PLFLT clevel[21];
  for (int i = 0; i <= 20; i++)
    clevel[i] = i / 20.0 + 1.234567e-6;
  clevel[0] = -1e-6;
  clevel[20] = 1.0 + 1e-6;
  /* Under the shading, each column's own colour: plshades leaves small
   * holes where neighbouring columns differ strongly (a saddle between
   * levels), and these then show the exact value rather than the white
   * page. */
  PLFLT px, py;
  half_pixel(c->width, c->height, &px, &py);
  for (int x = 0; x < nx; x++)
    for (int y = 0; y < ny; y++) {
      plcol1(fmin(fmax(c->rho.rows[y + 1][x + 1], 0.0), 1.0));
      rect(y, y + 1 + px, x, x + 1 + py);
    }
  /* rho at the column centres (y + 0.5, x + 0.5), and repeated on the box's
   * edges so that the shading fills the box. */
  PLcGrid rgrid;
  rgrid.xg = c->rx;
  rgrid.yg = c->ry;
  rgrid.zg = NULL;
  rgrid.nx = ny + 2;
  rgrid.ny = nx + 2;
  rgrid.nz = 0;
  plshades(MAT(c->rho), ny + 2, nx + 2, NULL, 0.0, ny, 0.0, nx, clevel, 21, 1.0,
           0, 0.0, plfill, 1, pltr1, &rgrid);
  PLcGrid grid;
  grid.xg = c->xg;
  grid.yg = c->yg;
  grid.zg = NULL;
  grid.nx = c->nb;
  grid.ny = nx;
  grid.nz = 0;
  plcol0(C_FG);
  plwidth(1.3);
  plvect(MAT(c->u), MAT(c->v), c->nb, nx, c->scale, pltr1, &grid);
  plwidth(1.0);
  plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
  char title[200], sub[400];
  snprintf(title, sizeof title,
           "%s over ρ(x, y); the axial (y) component of the arrows is "
           "magnified ×%g",
           c->what, AXIAL_MAGNIFY);
  snprintf(sub, sizeof sub,
           "paper Fig. 4; time average from t = %ld; arrows: means over %d "
           "y-cells, largest |x component| %.3g, |y component| %.3g%s",
           run->average_from, c->block, c->max_x, c->max_y,
           c->per_step ? " cells per step" : "");
  titles("y (along the drum axis)", "x (across; downhill ↓)", title,
         run->params, sub);
  colour_bar(0.0, 1.0, "ρ(x,y)");
}

static void field_free(field_ctx *c) {
  mat_free(&c->rho);
  free(c->rx);
  free(c->ry);
  mat_free(&c->u);
  mat_free(&c->v);
  free(c->xg);
  free(c->yg);
}

static bool all_finite(const double *v, size_t n) {
  for (size_t i = 0; i < n; i++)
    if (!isfinite(v[i]))
      return false;
  return true;
}

static drumca_status fig_field(const drumca_plot_run *run, drumca_figure fig,
                               const figure_dest *dest,
                               drumca_plot_report report, void *rctx,
                               drumca_error *err) {
  const char *fname = fig == DRUMCA_FIG4_GRAD     ? "grad_h.npy"
                      : fig == DRUMCA_FIG4_FLUX_A ? "flux_a.npy"
                                                  : "flux_b.npy";
  const char *name = drumca_figure_name(fig);
  const int nx = run->nx, ny = run->ny;
  const size_t cols = (size_t)nx * (size_t)ny;
  char path[PLOT_PATH_MAX];
  double *rho = NULL, *vec = NULL;
  bool absent = false;
  drumca_status st = plot_path(path, sizeof path, run->dir, "rho_xy.npy", err);
  const size_t map_shape[2] = {(size_t)nx, (size_t)ny};
  if (st == DRUMCA_OK)
    st = plot_read_npy(path, 2, map_shape, &rho, &absent, err);
  if (st != DRUMCA_OK)
    return st;
  if (absent) {
    skip(report, rctx, "%s: rho_xy.npy not found in %s", name, run->dir);
    return DRUMCA_OK;
  }
  const size_t vec_shape[3] = {2, (size_t)nx, (size_t)ny};
  st = plot_path(path, sizeof path, run->dir, fname, err);
  if (st == DRUMCA_OK)
    st = plot_read_npy(path, 3, vec_shape, &vec, &absent, err);
  if (st != DRUMCA_OK) {
    free(rho);
    return st;
  }
  if (absent || !all_finite(rho, cols) || !all_finite(vec, 2 * cols)) {
    skip(report, rctx,
         absent ? "%s: %s not found"
                : "%s: %s or rho_xy.npy holds no time average (NaN)",
         name, fname);
    free(rho);
    free(vec);
    return DRUMCA_OK;
  }

  field_ctx c;
  memset(&c, 0, sizeof c);
  c.run = run;
  c.what = fig == DRUMCA_FIG4_GRAD     ? "Gradient ∇h"
           : fig == DRUMCA_FIG4_FLUX_A ? "Mean flux of A grains"
                                       : "Mean flux of B grains";
  c.per_step = fig != DRUMCA_FIG4_GRAD;
  c.block = (ny + 63) / 64;
  c.nb = (ny + c.block - 1) / c.block;
  c.rx = malloc((size_t)(ny + 2) * sizeof *c.rx);
  c.ry = malloc((size_t)(nx + 2) * sizeof *c.ry);
  if (c.rx == NULL || c.ry == NULL || !mat_alloc(&c.rho, ny + 2, nx + 2) ||
      !mat_alloc(&c.u, c.nb, nx) || !mat_alloc(&c.v, c.nb, nx) ||
      (c.xg = malloc((size_t)c.nb * sizeof *c.xg)) == NULL ||
      (c.yg = malloc((size_t)nx * sizeof *c.yg)) == NULL) {
    field_free(&c);
    free(rho);
    free(vec);
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  }
  for (int x = 0; x < nx; x++)
    c.yg[x] = x + 0.5;
  /* Node i of the padded grid: the box edge, the ny (nx) centres, the
   * other edge; values from the nearest column. */
  for (int i = 0; i < ny + 2; i++)
    c.rx[i] = i == 0 ? 0.0 : i == ny + 1 ? ny : i - 0.5;
  for (int j = 0; j < nx + 2; j++)
    c.ry[j] = j == 0 ? 0.0 : j == nx + 1 ? nx : j - 0.5;
  for (int i = 0; i < ny + 2; i++) {
    const int y = i == 0 ? 0 : i == ny + 1 ? ny - 1 : i - 1;
    for (int j = 0; j < nx + 2; j++) {
      const int x = j == 0 ? 0 : j == nx + 1 ? nx - 1 : j - 1;
      c.rho.rows[i][j] = rho[(size_t)x * (size_t)ny + (size_t)y];
    }
  }
  /* Block means along y; [0] is the x component, [1] the y component. */
  for (int b = 0; b < c.nb; b++) {
    const int y0 = b * c.block;
    const int y1 = y0 + c.block < ny ? y0 + c.block : ny;
    c.xg[b] = 0.5 * (y0 + y1);
    for (int x = 0; x < nx; x++) {
      double sx = 0.0, sy = 0.0;
      for (int y = y0; y < y1; y++) {
        sx += vec[(size_t)x * (size_t)ny + (size_t)y];
        sy += vec[cols + (size_t)x * (size_t)ny + (size_t)y];
      }
      sx /= (y1 - y0);
      sy /= (y1 - y0);
      c.max_x = fabs(sx) > c.max_x ? fabs(sx) : c.max_x;
      c.max_y = fabs(sy) > c.max_y ? fabs(sy) : c.max_y;
      c.u.rows[b][x] = AXIAL_MAGNIFY * sy; /* along the plot's x: y */
      c.v.rows[b][x] = sx;                 /* along the plot's y: x */
    }
  }
  /* The longest arrow spans 0.9 of its grid cell (block wide, 1 tall). */
  double m = 0.0;
  for (int b = 0; b < c.nb; b++)
    for (int x = 0; x < nx; x++) {
      const double a = hypot(c.u.rows[b][x] / c.block, c.v.rows[b][x]);
      m = a > m ? a : m;
    }
  c.scale = m > 0 ? 0.9 / m : 1.0;
  free(rho);
  free(vec);
  char file[64];
  snprintf(file, sizeof file, "%s.png", name);
  c.width = 1500;
  c.height = 700;
  st = figure_file(dest, file, c.width, c.height, draw_field, &c, report, rctx,
                   err);
  field_free(&c);
  return st;
}

/* ------------------------------------------------------------- fig. 5 -- */

typedef struct rho_ctx {
  const drumca_plot_run *run;
  size_t i1, i2;
  PLFLT *y;           /* ny positions */
  PLFLT *r1, *r2;     /* rho(y) at the two samples */
  PLFLT *k, *p1, *p2; /* spectrum: nk wavenumbers, log10 power */
  int nk;
  double k1, k2;     /* k* of each */
  double pmin, pmax; /* log10 range */
  /* fig5_kstar / bands / indices (ww: the axial index) */
  PLFLT *tt, *vv, *ww;
  int nv;
  bool loglog;
} rho_ctx;

static void draw_rho(const void *p) {
  const rho_ctx *c = p;
  const drumca_plot_run *run = c->run;
  const int ny = run->ny;
  plvpor(0.09, 0.97, 0.12, 0.85);
  plwind(0.0, ny > 1 ? ny - 1 : 1, 0.0, 1.0);
  double mean = 0.0;
  for (int y = 0; y < ny; y++)
    mean += c->r2[y];
  mean /= ny;
  plcol0(C_GREY);
  pllsty(2);
  const PLFLT mx[2] = {0.0, ny - 1.0}, my[2] = {mean, mean};
  plline(2, mx, my);
  pllsty(1);
  plwidth(1.5);
  plcol0(C_ORANGE);
  plline(ny, c->y, c->r1);
  plwidth(2.0);
  plcol0(C_BLUE);
  plline(ny, c->y, c->r2);
  plwidth(1.0);
  plcol0(C_FG);
  plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
  titles("y (along the drum axis)", "ρ(y) (B fraction of the slice)",
         "Axial mixing ratio ρ(y) at two times (paper Fig. 5)", run->params,
         NULL);
  char l1[64], l2[64], l3[64];
  snprintf(l1, sizeof l1, "t = %ld", (long)run->t[c->i1]);
  snprintf(l2, sizeof l2, "t = %ld", (long)run->t[c->i2]);
  snprintf(l3, sizeof l3, "mean at t = %ld: %.3f", (long)run->t[c->i2], mean);
  const PLINT colors[3] = {C_ORANGE, C_BLUE, C_GREY};
  const PLINT styles[3] = {1, 1, 2};
  PLCHAR_VECTOR text[3] = {l1, l2, l3};
  line_legend(3, colors, styles, text,
              PL_POSITION_RIGHT | PL_POSITION_TOP | PL_POSITION_INSIDE);
}

static void draw_spectrum(const void *p) {
  const rho_ctx *c = p;
  const drumca_plot_run *run = c->run;
  plvpor(0.10, 0.97, 0.12, 0.84);
  const PLFLT kmax = c->k[c->nk - 1];
  plwind(0.0, kmax, c->pmin, c->pmax);
  /* k* markers. */
  pllsty(2);
  plcol0(C_ORANGE);
  const PLFLT ly[2] = {c->pmin, c->pmax};
  PLFLT lx[2] = {c->k1, c->k1};
  if (c->k1 > 0)
    plline(2, lx, ly);
  plcol0(C_BLUE);
  lx[0] = lx[1] = c->k2;
  if (c->k2 > 0)
    plline(2, lx, ly);
  pllsty(1);
  plwidth(1.5);
  plcol0(C_ORANGE);
  plline(c->nk, c->k, c->p1);
  plwidth(2.0);
  plcol0(C_BLUE);
  plline(c->nk, c->k, c->p2);
  plwidth(1.0);
  plcol0(C_FG);
  plbox("bcnst", 0.0, 0, "bcnstvl", 0.0, 0);
  titles("wavenumber k = 2πm / n#dy#u (radians per cell)",
         "power P(k) of ρ(y) − mean",
         "Power spectrum of ρ(y) − mean; k* at its maximum (paper Fig. 5)",
         run->params,
         "P(m) = |Σ (ρ(y) − mean) exp(−2πimy/n#dy#u)|#u2#d / n#dy#u, m ≥ 1");
  char l1[96], l2[96], l3[96], l4[96];
  snprintf(l1, sizeof l1, "t = %ld", (long)run->t[c->i1]);
  snprintf(l2, sizeof l2, "t = %ld", (long)run->t[c->i2]);
  if (c->k1 > 0)
    snprintf(l3, sizeof l3, "k* = %.4f (wavelength %.1f cells)", c->k1,
             2 * PLOT_PI / c->k1);
  else
    snprintf(l3, sizeof l3, "k* = 0 (flat ρ)");
  if (c->k2 > 0)
    snprintf(l4, sizeof l4, "k* = %.4f (wavelength %.1f cells)", c->k2,
             2 * PLOT_PI / c->k2);
  else
    snprintf(l4, sizeof l4, "k* = 0 (flat ρ)");
  const PLINT colors[4] = {C_ORANGE, C_BLUE, C_ORANGE, C_BLUE};
  const PLINT styles[4] = {1, 1, 2, 2};
  PLCHAR_VECTOR text[4] = {l1, l2, l3, l4};
  line_legend(4, colors, styles, text,
              PL_POSITION_RIGHT | PL_POSITION_TOP | PL_POSITION_INSIDE);
}

/* Nice bounds for a log10 axis. */
static void log_range(const PLFLT *v, int n, PLFLT *lo, PLFLT *hi) {
  double a = INFINITY, b = -INFINITY;
  for (int i = 0; i < n; i++) {
    a = v[i] < a ? v[i] : a;
    b = v[i] > b ? v[i] : b;
  }
  if (!isfinite(a) || !isfinite(b)) {
    a = 0.0;
    b = 1.0;
  }
  *lo = floor(a);
  *hi = ceil(b);
  if (*hi - *lo < 1.0)
    *hi = *lo + 1.0;
}

static void draw_series(const void *p, const char *ylab, const char *title,
                        const char *sub2, bool log_y, PLINT colour) {
  const rho_ctx *c = p;
  const drumca_plot_run *run = c->run;
  plvpor(0.10, 0.97, 0.12, 0.80);
  PLFLT y0, y1;
  /* The t axis spans the samples (log or not), not whole decades: a
   * 2000-step run's axis ends at 2000. */
  const PLFLT x0 = c->tt[0],
              x1 = c->tt[c->nv - 1] > x0 ? c->tt[c->nv - 1] : x0 + 1;
  if (log_y) {
    log_range(c->vv, c->nv, &y0, &y1);
  } else {
    y0 = 0.0;
    y1 = 1.0;
    for (int i = 0; i < c->nv; i++)
      y1 = c->vv[i] + 1 > y1 ? c->vv[i] + 1 : y1;
  }
  plwind(x0, x1, y0, y1);
  plcol0(colour);
  plwidth(2.0);
  plline(c->nv, c->tt, c->vv);
  plwidth(1.0);
  plssym(0.0, 0.8);
  plpoin(c->nv, c->tt, c->vv, 17);
  plcol0(C_FG);
  plbox(c->loglog ? "bcnstl" : "bcnst", 0.0, 0, log_y ? "bcnstvl" : "bcnstv",
        0.0, 0);
  titles(c->loglog ? "t (steps, log scale)" : "t (steps)", ylab, title,
         run->params, sub2);
}

static void draw_kstar(const void *p) {
  const rho_ctx *c = p;
  draw_series(p, "k* (radians per cell)",
              c->loglog ? "Characteristic wavenumber k*(t), log-log"
                        : "Characteristic wavenumber k*(t)",
              "k* = 2πm*/n#dy#u at the spectrum's maximum (paper Fig. 5)",
              c->loglog, C_BLUE);
}

/* The radial index (top) and the axial index (bottom) against log t. */
static void draw_indices(const void *p) {
  const rho_ctx *c = p;
  const drumca_plot_run *run = c->run;
  /* The axis spans the data, not whole decades. */
  const PLFLT x0 = c->tt[0],
              x1 = c->tt[c->nv - 1] > x0 ? c->tt[c->nv - 1] : x0 + 1.0;
  PLFLT r0 = 0.0, r1 = 0.0, a1 = 0.0;
  for (int i = 0; i < c->nv; i++) {
    r0 = c->vv[i] < r0 ? c->vv[i] : r0;
    r1 = c->vv[i] > r1 ? c->vv[i] : r1;
    a1 = c->ww[i] > a1 ? c->ww[i] : a1;
  }
  const PLFLT rpad = 0.05 * (r1 - r0 > 0 ? r1 - r0 : 1.0);
  plvpor(0.12, 0.97, 0.50, 0.84);
  plwind(x0, x1, r0 - rpad, r1 + rpad);
  plcol0(C_BLUE);
  plwidth(2.0);
  plline(c->nv, c->tt, c->vv);
  plwidth(1.0);
  plcol0(C_FG);
  plbox("bcstl", 0.0, 0, "bcnstv", 0.0, 0);
  titles(NULL, "radial index", "Radial and axial segregation against t",
         run->params, NULL);
  plvpor(0.12, 0.97, 0.12, 0.46);
  plwind(x0, x1, 0.0, a1 > 0 ? 1.05 * a1 : 1.0);
  plcol0(C_RED);
  plwidth(2.0);
  plline(c->nv, c->tt, c->ww);
  plwidth(1.0);
  plcol0(C_FG);
  /* Plain decimals (0.004, not 4 with an "x10^-3" that would sit on the
   * panel above). */
  plsyax(6, 0);
  plbox("bcnstl", 0.0, 0, "bcnstv", 0.0, 0);
  plsyax(0, 0);
  titles("t (steps, log scale)", NULL, "", "", NULL);
  plschr(0.0, 1.05 * CH);
  plmtex("l", 5.5, 0.5, 0.5, "axial index");
  plschr(0.0, CH);
}

static void draw_bands(const void *p) {
  draw_series(p, "number of bands", "Number of axial bands n#dbands#u(t)",
              "runs of ρ(y) above or below the mean, hysteresis ±0.1", false,
              C_RED);
}

static void rho_free(rho_ctx *c) {
  free(c->y);
  free(c->r1);
  free(c->r2);
  free(c->k);
  free(c->p1);
  free(c->p2);
  free(c->tt);
  free(c->vv);
  free(c->ww);
}

/* Power spectrum of row i of rho_y: log10 P(m), m = 1..ny/2, into lp; the
 * k* of the row. */
static double spectrum_row(drumca_spectrum *spec, const drumca_plot_run *run,
                           size_t i, double *buf, PLFLT *lp, int nk) {
  const int ny = run->ny;
  for (int y = 0; y < ny; y++)
    buf[y] = run->rho_y[i * (size_t)ny + (size_t)y];
  const double kstar = drumca_spectrum_compute(spec, buf);
  size_t n = 0;
  const double *pw = drumca_spectrum_power(spec, &n);
  double pos_min = INFINITY;
  for (int m = 1; m <= nk && (size_t)m < n; m++)
    if (pw[m] > 0 && pw[m] < pos_min)
      pos_min = pw[m];
  if (!isfinite(pos_min))
    pos_min = 1e-12;
  for (int m = 1; m <= nk; m++) {
    const double v = (size_t)m < n ? pw[m] : 0.0;
    /* Zero power is drawn at a tenth of the smallest positive one. */
    lp[m - 1] = log10(v > 0 ? v : pos_min / 10.0);
  }
  return kstar;
}

static drumca_status fig_rho(const drumca_plot_run *run, drumca_figure fig,
                             const figure_dest *dest,
                             const drumca_plot_opts *opts,
                             drumca_plot_report report, void *rctx,
                             drumca_error *err) {
  const char *name = drumca_figure_name(fig);
  if (run->rho_y == NULL) {
    skip(report, rctx, "%s: %s", name, run->rho_note);
    return DRUMCA_OK;
  }
  rho_ctx c;
  memset(&c, 0, sizeof c);
  c.run = run;
  drumca_status st = drumca_plot_pick_samples(run, opts, &c.i1, &c.i2, err);
  if (st != DRUMCA_OK)
    return st;
  const int ny = run->ny;
  c.y = malloc((size_t)ny * sizeof *c.y);
  c.r1 = malloc((size_t)ny * sizeof *c.r1);
  c.r2 = malloc((size_t)ny * sizeof *c.r2);
  if (c.y == NULL || c.r1 == NULL || c.r2 == NULL) {
    rho_free(&c);
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  }
  for (int y = 0; y < ny; y++) {
    c.y[y] = y;
    c.r1[y] = run->rho_y[c.i1 * (size_t)ny + (size_t)y];
    c.r2[y] = run->rho_y[c.i2 * (size_t)ny + (size_t)y];
  }
  if (fig == DRUMCA_FIG5_RHO) {
    st = figure_file(dest, "fig5_rho.png", 1200, 700, draw_rho, &c, report,
                     rctx, err);
    rho_free(&c);
    return st;
  }
  /* The spectrum. */
  c.nk = ny / 2;
  if (c.nk < 1) {
    rho_free(&c);
    skip(report, rctx, "%s: ny = %d is too short for a spectrum", name, ny);
    return DRUMCA_OK;
  }
  c.k = malloc((size_t)c.nk * sizeof *c.k);
  c.p1 = malloc((size_t)c.nk * sizeof *c.p1);
  c.p2 = malloc((size_t)c.nk * sizeof *c.p2);
  double *buf = malloc((size_t)ny * sizeof *buf);
  drumca_spectrum *spec = NULL;
  if (c.k == NULL || c.p1 == NULL || c.p2 == NULL || buf == NULL) {
    st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  } else if ((st = drumca_spectrum_alloc(ny, &spec, err)) == DRUMCA_OK) {
    for (int m = 1; m <= c.nk; m++)
      c.k[m - 1] = 2.0 * PLOT_PI * m / ny;
    c.k1 = spectrum_row(spec, run, c.i1, buf, c.p1, c.nk);
    c.k2 = spectrum_row(spec, run, c.i2, buf, c.p2, c.nk);
    PLFLT lo1, hi1, lo2, hi2;
    log_range(c.p1, c.nk, &lo1, &hi1);
    log_range(c.p2, c.nk, &lo2, &hi2);
    c.pmin = lo1 < lo2 ? lo1 : lo2;
    c.pmax = hi1 > hi2 ? hi1 : hi2;
    st = figure_file(dest, "fig5_spectrum.png", 1200, 700, draw_spectrum, &c,
                     report, rctx, err);
  }
  drumca_spectrum_free(spec);
  free(buf);
  rho_free(&c);
  return st;
}

/* A time-series context of run with room for n samples: t and one value
 * (vv), and a second (ww) when `second`. False (nothing held) when out of
 * memory. */
static bool series_alloc(rho_ctx *c, const drumca_plot_run *run, size_t n,
                         bool second) {
  memset(c, 0, sizeof *c);
  c->run = run;
  const size_t m = n > 0 ? n : 1;
  c->tt = malloc(m * sizeof *c->tt);
  c->vv = malloc(m * sizeof *c->vv);
  c->ww = second ? malloc(m * sizeof *c->ww) : NULL;
  if (c->tt == NULL || c->vv == NULL || (second && c->ww == NULL)) {
    rho_free(c);
    return false;
  }
  return true;
}

/* fig5_kstar and bands: a column of the time series against t. */
static drumca_status fig_series(const drumca_plot_run *run, drumca_figure fig,
                                const figure_dest *dest,
                                drumca_plot_report report, void *rctx,
                                drumca_error *err) {
  const char *name = drumca_figure_name(fig);
  const char *col = fig == DRUMCA_FIG5_KSTAR ? "k_star" : "n_bands";
  const double *v = drumca_table_column(&run->ts, col);
  if (v == NULL) {
    skip(report, rctx, "%s: timeseries.csv has no column %s", name, col);
    return DRUMCA_OK;
  }
  const size_t n = run->ts.nrows;
  rho_ctx c;
  if (!series_alloc(&c, run, n, false))
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  /* k*: log-log over the samples with t > 0 and k* > 0 when there are two;
   * bands: log t over t > 0. */
  int npos = 0;
  for (size_t i = 0; i < n; i++)
    npos += run->t[i] > 0 && isfinite(v[i]) &&
            (fig == DRUMCA_FIG_BANDS || v[i] > 0);
  c.loglog = npos >= 2;
  for (size_t i = 0; i < n && c.nv < (int)(n < 0x7fffffff ? n : 0x7fffffff);
       i++) {
    if (!isfinite(v[i]))
      continue;
    if (c.loglog && (run->t[i] <= 0 || (fig == DRUMCA_FIG5_KSTAR && v[i] <= 0)))
      continue;
    c.tt[c.nv] = c.loglog ? log10(run->t[i]) : run->t[i];
    c.vv[c.nv] = fig == DRUMCA_FIG5_KSTAR && c.loglog ? log10(v[i]) : v[i];
    c.nv++;
  }
  drumca_status st = DRUMCA_OK;
  if (fig == DRUMCA_FIG_BANDS && !c.loglog) {
    skip(report, rctx, "%s: fewer than two samples with t > 0", name);
  } else if (c.nv < 1) {
    skip(report, rctx, "%s: no finite %s in timeseries.csv", name, col);
  } else {
    char file[64];
    snprintf(file, sizeof file, "%s.png", name);
    st = figure_file(dest, file, 1100, 700,
                     fig == DRUMCA_FIG5_KSTAR ? draw_kstar : draw_bands, &c,
                     report, rctx, err);
  }
  rho_free(&c);
  return st;
}

/* indices.png: the radial and the axial index of timeseries.csv against
 * log t, over the samples with t > 0. */
static drumca_status fig_indices(const drumca_plot_run *run,
                                 const figure_dest *dest,
                                 drumca_plot_report report, void *rctx,
                                 drumca_error *err) {
  const char *name = drumca_figure_name(DRUMCA_FIG_INDICES);
  const double *radial = drumca_table_column(&run->ts, "radial_index");
  const double *axial = drumca_table_column(&run->ts, "axial_index");
  if (radial == NULL || axial == NULL) {
    skip(report, rctx,
         "%s: timeseries.csv has no radial_index or "
         "axial_index",
         name);
    return DRUMCA_OK;
  }
  const size_t n = run->ts.nrows;
  rho_ctx c;
  if (!series_alloc(&c, run, n, true))
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  for (size_t i = 0; i < n && c.nv < 0x7fffffff; i++) {
    if (run->t[i] <= 0 || !isfinite(radial[i]) || !isfinite(axial[i]))
      continue;
    c.tt[c.nv] = log10(run->t[i]);
    c.vv[c.nv] = radial[i];
    c.ww[c.nv] = axial[i];
    c.nv++;
  }
  drumca_status st = DRUMCA_OK;
  if (c.nv < 2)
    skip(report, rctx, "%s: fewer than two samples with t > 0", name);
  else
    st = figure_file(dest, "indices.png", 1100, 800, draw_indices, &c, report,
                     rctx, err);
  rho_free(&c);
  return st;
}

/* ---------------------------------------------------------- spacetime -- */

typedef struct st_ctx {
  const drumca_plot_run *run;
  size_t *rows; /* the samples drawn, increasing */
  size_t nrows;
  PLFLT t_end;   /* top edge of the last row */
  double lo, hi; /* the colour range */
  int width, height;
} st_ctx;

static void draw_spacetime(const void *p) {
  const st_ctx *c = p;
  const drumca_plot_run *run = c->run;
  const int ny = run->ny;
  const PLFLT t0 = run->t[c->rows[0]];
  plvpor(0.10, 0.88, 0.10, 0.88);
  plwind(0.0, ny, t0, c->t_end);
  cmap1_rho();
  PLFLT px, py;
  half_pixel(c->width, c->height, &px, &py);
  /* Rows of rectangles; runs of one colour level along y are merged. */
  for (size_t r = 0; r < c->nrows; r++) {
    const size_t i = c->rows[r];
    const PLFLT ta = run->t[i];
    const PLFLT tb = r + 1 < c->nrows ? run->t[c->rows[r + 1]] : c->t_end;
    const double *row = run->rho_y + i * (size_t)ny;
    const double span = c->hi - c->lo;
#define LEVEL(v) lround(fmin(fmax(((v)-c->lo) / span, 0.0), 1.0) * 255.0)
    int y0 = 0;
    long lev0 = LEVEL(row[0]);
    for (int y = 1; y <= ny; y++) {
      const long lev = y < ny ? LEVEL(row[y]) : -1;
      if (lev == lev0)
        continue;
      plcol1((PLFLT)lev0 / 255.0);
      rect(y0, y + px, ta, tb + py);
      y0 = y;
      lev0 = lev;
    }
#undef LEVEL
  }
  plcol0(C_FG);
  plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
  char sub2[160];
  snprintf(sub2, sizeof sub2,
           "colour range %.2f .. %.2f (the data's, for contrast); %zu of %zu "
           "samples drawn",
           c->lo, c->hi, c->nrows, run->ns);
  titles("y (along the drum axis)", NULL,
         "Space-time diagram of the axial mixing ratio ρ(y, t)", run->params,
         sub2);
  colour_bar(c->lo, c->hi, "ρ(y)");
  /* Beyond the widest tick label ("10000"), not on it. */
  plschr(0.0, 1.05 * CH);
  plmtex("l", 5.0, 0.5, 0.5, "t (steps)");
  plschr(0.0, CH);
}

static drumca_status fig_spacetime(const drumca_plot_run *run,
                                   const figure_dest *dest,
                                   drumca_plot_report report, void *rctx,
                                   drumca_error *err) {
  if (run->rho_y == NULL || run->ns == 0) {
    skip(report, rctx, "spacetime: %s", run->rho_note);
    return DRUMCA_OK;
  }
  st_ctx c;
  memset(&c, 0, sizeof c);
  c.run = run;
  c.width = 1200;
  c.height = 900;
  /* At most 1000 rows: every stride-th sample, and the last. */
  const size_t stride = (run->ns + 999) / 1000;
  c.rows = malloc((run->ns / stride + 2) * sizeof *c.rows);
  if (c.rows == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  for (size_t i = 0; i < run->ns; i += stride)
    c.rows[c.nrows++] = i;
  if (c.nrows == 0 || c.rows[c.nrows - 1] != run->ns - 1)
    c.rows[c.nrows++] = run->ns - 1;
  /* Drop repeated times (a sample can share its step with the last one). */
  size_t k = 0;
  for (size_t r = 0; r < c.nrows; r++)
    if (k == 0 || run->t[c.rows[r]] > run->t[c.rows[k - 1]])
      c.rows[k++] = c.rows[r];
  c.nrows = k;
  /* The colour range: the data's, widened to multiples of 0.05. */
  c.lo = 1.0;
  c.hi = 0.0;
  for (size_t r = 0; r < c.nrows; r++)
    for (int y = 0; y < run->ny; y++) {
      const double v = run->rho_y[c.rows[r] * (size_t)run->ny + (size_t)y];
      c.lo = v < c.lo ? v : c.lo;
      c.hi = v > c.hi ? v : c.hi;
    }
  c.lo = floor(c.lo * 20.0) / 20.0;
  c.hi = ceil(c.hi * 20.0) / 20.0;
  if (c.hi - c.lo < 0.05) {
    c.lo = fmax(0.0, c.lo - 0.05);
    c.hi = fmin(1.0, c.lo + 0.1);
  }
  const double tl = run->t[c.rows[c.nrows - 1]];
  const double dt = c.nrows > 1 ? tl - run->t[c.rows[c.nrows - 2]] : 1.0;
  c.t_end = tl + dt;
  const drumca_status st = figure_file(dest, "spacetime.png", c.width, c.height,
                                       draw_spacetime, &c, report, rctx, err);
  free(c.rows);
  return st;
}

/* ------------------------------------------------------ phase diagram -- */

/* cmap1 for an index: viridis (dark violet .. yellow), unlike the mixing
 * ratio's straw .. brown, since an index is not a colour of grains. */
static void cmap1_index(void) {
  const PLFLT pos[5] = {0.0, 0.25, 0.5, 0.75, 1.0};
  const PLFLT r[5] = {0.267, 0.229, 0.128, 0.369, 0.993};
  const PLFLT g[5] = {0.005, 0.322, 0.567, 0.789, 0.906};
  const PLFLT b[5] = {0.329, 0.546, 0.551, 0.383, 0.144};
  plscmap1n(256);
  plscmap1l(1, 5, pos, r, g, b, NULL);
}

#define PHASE_MAX_CELLS 64 /* grid values per axis */

typedef struct phase_ctx {
  const drumca_phase_map *m;
  PLFLT ex[PHASE_MAX_CELLS + 1], ey[PHASE_MAX_CELLS + 1]; /* cell edges */
  double lo[2], hi[2]; /* colour ranges of the two panels */
} phase_ctx;

/* The edges of the cells around n increasing values: halfway between
 * neighbours, and as far out at the ends (0.05 each side of a lone value). */
static void cell_edges(const double *v, int n, PLFLT *e) {
  if (n == 1) {
    e[0] = v[0] - 0.05;
    e[1] = v[0] + 0.05;
    return;
  }
  e[0] = v[0] - 0.5 * (v[1] - v[0]);
  for (int i = 1; i < n; i++)
    e[i] = 0.5 * (v[i - 1] + v[i]);
  e[n] = v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]);
}

static void draw_phase_panel(const phase_ctx *c, int k) {
  const drumca_phase_map *m = c->m;
  const double *val = k == 0 ? m->radial : m->axial;
  const PLFLT x0 = k == 0 ? 0.07 : 0.57;
  plvpor(x0, x0 + 0.34, 0.12, 0.74);
  plwind(c->ex[0], c->ex[m->nfab], c->ey[0], c->ey[m->nfbb]);
  cmap1_index();
  const double span = c->hi[k] - c->lo[k];
  const bool labels = m->nfab <= 10 && m->nfbb <= 14;
  for (int i = 0; i < m->nfab; i++)
    for (int j = 0; j < m->nfbb; j++) {
      const double v = val[i * m->nfbb + j];
      const double t =
          isfinite(v) ? fmin(fmax((v - c->lo[k]) / span, 0.0), 1.0) : 0.0;
      if (isfinite(v))
        plcol1(t);
      else
        plcol0(C_LGREY);
      rect(c->ex[i], c->ex[i + 1], c->ey[j], c->ey[j + 1]);
      if (!labels)
        continue;
      char text[32];
      if (isfinite(v))
        snprintf(text, sizeof text, k == 0 ? "%.2f" : "%.3f", v);
      else
        snprintf(text, sizeof text, "none");
      /* Light text on the dark end of viridis, dark on the light end. */
      plcol0(isfinite(v) && t < 0.6 ? C_BG : C_FG);
      plschr(0.0, 0.85 * CH);
      plptex(m->fab[i], m->fbb[j], 1.0, 0.0, 0.5, text);
      plschr(0.0, CH);
    }
  /* The diagonal f_AB = f_BB, across the part of the box it crosses. */
  const PLFLT d0 = fmax(c->ex[0], c->ey[0]);
  const PLFLT d1 = fmin(c->ex[m->nfab], c->ey[m->nfbb]);
  plwidth(2.0);
  if (d1 > d0) {
    const PLFLT dx[2] = {d0, d1}, dy[2] = {d0, d1};
    plcol0(C_RED);
    pllsty(2);
    plline(2, dx, dy);
  }
  if (isfinite(m->faa) && m->faa > c->ex[0] && m->faa < c->ex[m->nfab]) {
    const PLFLT fx[2] = {m->faa, m->faa};
    const PLFLT fy[2] = {c->ey[0], c->ey[m->nfbb]};
    plcol0(C_ORANGE);
    pllsty(3);
    plline(2, fx, fy);
  }
  pllsty(1);
  plwidth(1.0);
  plcol0(C_FG);
  plbox("bc", 0.0, 0, "bc", 0.0, 0);
  /* Ticks and labels at the grid's own values, which a sweep need not
   * space evenly (0.2, 0.44, 0.7 ...), so that each cell's column and row
   * is read off its axis. */
  const PLFLT wx = c->ex[m->nfab] - c->ex[0], wy = c->ey[m->nfbb] - c->ey[0];
  for (int i = 0; i < m->nfab; i++) {
    char v[32];
    snprintf(v, sizeof v, "%g", m->fab[i]);
    const PLFLT tx[2] = {m->fab[i], m->fab[i]};
    const PLFLT ty[2] = {c->ey[0], c->ey[0] + 0.02 * wy};
    plline(2, tx, ty);
    plmtex("b", 1.4, (m->fab[i] - c->ex[0]) / wx, 0.5, v);
  }
  for (int j = 0; j < m->nfbb; j++) {
    char v[32];
    snprintf(v, sizeof v, "%g", m->fbb[j]);
    const PLFLT tx[2] = {c->ex[0], c->ex[0] + 0.02 * wx};
    const PLFLT ty[2] = {m->fbb[j], m->fbb[j]};
    plline(2, tx, ty);
    plmtex("lv", 0.6, (m->fbb[j] - c->ey[0]) / wy, 1.0, v);
  }
  char sub[160];
  snprintf(sub, sizeof sub,
           "red line: f#dAB#u = f#dBB#u%s; grey: no "
           "finished run",
           isfinite(m->faa) ? "; orange line: f#dAB#u = f#dAA#u" : "");
  titles("f#dAB#u (A–B friction)", "f#dBB#u (B–B friction)",
         k == 0 ? "Radial index (the B core)" : "Axial index (the bands)", sub,
         NULL);
  /* The bar of colour_bar, with fixed-point labels: an exponent label
   * ("x10^-2") would collide with the panel's titles. */
  PLINT label_opts[1] = {PL_COLORBAR_LABEL_TOP};
  PLCHAR_VECTOR no_label[1] = {""};
  PLCHAR_VECTOR axis_opts[1] = {"bcvtmf"};
  PLFLT ticks[1] = {0.0};
  PLINT sub_ticks[1] = {0};
  PLINT n_values[1] = {2};
  PLFLT range[2] = {c->lo[k], c->hi[k]};
  const PLFLT *values[1] = {range};
  PLFLT w, h;
  plschr(0.0, 0.95 * CH);
  plcolorbar(&w, &h, PL_COLORBAR_IMAGE,
             PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | PL_POSITION_VIEWPORT,
             0.015, 0.0, 0.025, 0.9, C_BG, C_FG, 1, 0.0, 0.0, 0, 0.0, 1,
             label_opts, no_label, 1, axis_opts, ticks, sub_ticks, n_values,
             (PLFLT_MATRIX)values);
  plschr(0.0, CH);
}

static void draw_phase(const void *p) {
  const phase_ctx *c = p;
  draw_phase_panel(c, 0);
  draw_phase_panel(c, 1);
  plvpor(0.07, 0.91, 0.12, 0.74);
  plwind(0.0, 1.0, 0.0, 1.0);
  plcol0(C_FG);
  plschr(0.0, 1.45 * CH);
  plmtex("t", 6.4, 0.5, 0.5, c->m->title);
  plschr(0.0, 1.0 * CH);
  plmtex("t", 4.6, 0.5, 0.5, c->m->subtitle);
  plschr(0.0, CH);
}

/* A colour range for the values v[0..n-1] that are finite: from min(0,
 * lowest) to the highest, widened to multiples of step; [0, 1] when none. */
static void phase_range(const double *v, int n, double step, double *lo,
                        double *hi) {
  double a = 0.0, b = 0.0;
  bool any = false;
  for (int i = 0; i < n; i++)
    if (isfinite(v[i])) {
      a = any ? fmin(a, v[i]) : fmin(0.0, v[i]);
      b = any ? fmax(b, v[i]) : v[i];
      any = true;
    }
  if (!any) {
    *lo = 0.0;
    *hi = 1.0;
    return;
  }
  *lo = floor(a / step) * step;
  *hi = ceil(b / step) * step;
  if (*hi - *lo < step)
    *hi = *lo + step;
}

drumca_status drumca_plot_phase(const drumca_phase_map *m, const char *out_dir,
                                const char *name, drumca_error *err) {
  if (m == NULL || m->nfab < 1 || m->nfbb < 1 || m->nfab > PHASE_MAX_CELLS ||
      m->nfbb > PHASE_MAX_CELLS)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "a phase diagram needs 1 to %d values on each axis",
                       PHASE_MAX_CELLS);
  for (int i = 1; i < m->nfab; i++)
    if (!(m->fab[i] > m->fab[i - 1]))
      return drumca_fail(err, DRUMCA_EINVAL, "the f_AB values do not increase");
  for (int j = 1; j < m->nfbb; j++)
    if (!(m->fbb[j] > m->fbb[j - 1]))
      return drumca_fail(err, DRUMCA_EINVAL, "the f_BB values do not increase");
  phase_ctx c;
  memset(&c, 0, sizeof c);
  c.m = m;
  cell_edges(m->fab, m->nfab, c.ex);
  cell_edges(m->fbb, m->nfbb, c.ey);
  const int n = m->nfab * m->nfbb;
  phase_range(m->radial, n, 0.1, &c.lo[0], &c.hi[0]);
  phase_range(m->axial, n, 0.01, &c.lo[1], &c.hi[1]);
  const figure_dest dest = {out_dir, DRUMCA_PLOT_PNG};
  return figure_file(&dest, name, 1500, 720, draw_phase, &c, NULL, NULL, err);
}

/* ------------------------------------------------------------- public -- */

static const char *const fig_names[DRUMCA_FIG_COUNT] = {
    "fig1_core",   "fig1_top",    "fig1_front", "fig3_profile",  "fig4_grad",
    "fig4_flux_a", "fig4_flux_b", "fig5_rho",   "fig5_spectrum", "fig5_kstar",
    "spacetime",   "bands",       "indices"};

const char *drumca_figure_name(drumca_figure fig) {
  return (unsigned)fig < DRUMCA_FIG_COUNT ? fig_names[fig] : "?";
}

drumca_status drumca_figure_select(const char *list,
                                   bool selected[DRUMCA_FIG_COUNT],
                                   drumca_error *err) {
  for (int f = 0; f < DRUMCA_FIG_COUNT; f++)
    selected[f] = false;
  if (list == NULL || *list == '\0')
    return drumca_fail(err, DRUMCA_EINVAL, "--only needs figure names");
  const char *s = list;
  for (;;) {
    const char *comma = strchr(s, ',');
    const size_t len = comma ? (size_t)(comma - s) : strlen(s);
    char name[64];
    if (len == 0 || len >= sizeof name)
      return drumca_fail(err, DRUMCA_EINVAL,
                         "--only: empty or overlong figure name in '%s'", list);
    memcpy(name, s, len);
    name[len] = '\0';
    /* Allow "fig3_profile.png". */
    if (len > 4 && strcmp(name + len - 4, ".png") == 0)
      name[len - 4] = '\0';
    bool any = false;
    const size_t nl = strlen(name);
    for (int f = 0; f < DRUMCA_FIG_COUNT; f++) {
      const char *fn = fig_names[f];
      if (strcmp(fn, name) == 0 ||
          (strncmp(fn, name, nl) == 0 && fn[nl] == '_' &&
           strncmp(name, "fig", 3) == 0 && strchr(name, '_') == NULL)) {
        selected[f] = true;
        any = true;
      }
    }
    if (!any)
      return drumca_fail(err, DRUMCA_EINVAL,
                         "--only: unknown figure '%s' (known: fig1_core, "
                         "fig1_top, fig1_front, fig3_profile, fig4_grad, "
                         "fig4_flux_a, fig4_flux_b, fig5_rho, fig5_spectrum, "
                         "fig5_kstar, spacetime, bands, or fig1, fig4, fig5)",
                         name);
    if (comma == NULL)
      break;
    s = comma + 1;
  }
  return DRUMCA_OK;
}

drumca_status drumca_plot_pick_samples(const drumca_plot_run *run,
                                       const drumca_plot_opts *opts, size_t *i1,
                                       size_t *i2, drumca_error *err) {
  if (run->ns == 0)
    return drumca_fail(err, DRUMCA_EINVAL, "the run has no sample");
  const long last = (long)run->t[run->ns - 1];
  const long want[2] = {opts != NULL ? opts->t1 : -1,
                        opts != NULL ? opts->t2 : -1};
  size_t got[2];
  for (int k = 0; k < 2; k++) {
    if (want[k] < 0) {
      got[k] = k == 1 ? run->ns - 1 : 0;
      if (k == 0)
        for (size_t i = 0; i < run->ns; i++)
          if (run->t[i] >= 2500) {
            got[k] = i;
            break;
          }
      continue;
    }
    if (want[k] > last)
      return drumca_fail(err, DRUMCA_EINVAL,
                         "--t%d %ld is past the last sample (t = %ld)", k + 1,
                         want[k], last);
    got[k] = run->ns - 1;
    for (size_t i = 0; i < run->ns; i++)
      if (run->t[i] >= (double)want[k]) {
        got[k] = i;
        break;
      }
  }
  *i1 = got[0];
  *i2 = got[1];
  return DRUMCA_OK;
}

drumca_status drumca_plot_figure(const drumca_plot_run *run, drumca_figure fig,
                                 const char *out_dir,
                                 const drumca_plot_opts *opts,
                                 drumca_plot_report report, void *ctx,
                                 drumca_error *err) {
  if (run == NULL || out_dir == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "drumca_plot_figure: no run");
  const figure_dest where = {out_dir,
                             opts != NULL ? opts->format : DRUMCA_PLOT_PNG};
  const figure_dest *dest = &where;
  switch (fig) {
  case DRUMCA_FIG1_CORE:
  case DRUMCA_FIG1_TOP:
  case DRUMCA_FIG1_FRONT:
    return fig_snapshots(run, fig, dest, report, ctx, err);
  case DRUMCA_FIG3_PROFILE:
    return fig_profile(run, dest, report, ctx, err);
  case DRUMCA_FIG4_GRAD:
  case DRUMCA_FIG4_FLUX_A:
  case DRUMCA_FIG4_FLUX_B:
    return fig_field(run, fig, dest, report, ctx, err);
  case DRUMCA_FIG5_RHO:
  case DRUMCA_FIG5_SPECTRUM:
    return fig_rho(run, fig, dest, opts, report, ctx, err);
  case DRUMCA_FIG5_KSTAR:
  case DRUMCA_FIG_BANDS:
    return fig_series(run, fig, dest, report, ctx, err);
  case DRUMCA_FIG_SPACETIME:
    return fig_spacetime(run, dest, report, ctx, err);
  case DRUMCA_FIG_INDICES:
    return fig_indices(run, dest, report, ctx, err);
  case DRUMCA_FIG_COUNT:
    break;
  }
  return drumca_fail(err, DRUMCA_EINVAL, "unknown figure %d", (int)fig);
}

void drumca_plot_shutdown(void) {
  if (!g_poisoned)
    plend();
}
