/*
 * event.c: the event-driven engine (event.h, docs/engines.md). It builds
 * on the fast engine's workspace (fast.h): the padded heights with their
 * ghosts, the cached thresholds and the move with its upkeep, all of it
 * kept known here, so that a pair (c, d) is in S exactly when
 * h(c) - h(target) >= thr(c) in the padded array (a ghost target gives
 * dh < 0; an empty column's threshold, nz + 1, exceeds every dh).
 *
 * The random stream is the sim's stream 0. A move draws the geometric
 * skip as G - 1 = floor(E / lambda), E ~ Exp(1) by the ziggurat (one
 * 64-bit draw nearly always) and lambda = -log(1 - p), p = |S| / P (exact
 * but for the rounding of the tables, a logarithm and a reciprocal;
 * 1 / lambda is cached by |S|; no draw when p = 1), then the move by
 * rejection within the columns that have a pair in S: drumca_rng_below of
 * 5 times their number picks one of them and one of the five directions
 * that can move (direction 1, the column itself, never does), kept when
 * the pair is in S, so uniform over S.
 */
#include "event.h"
#include "fast.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "drumca/slide.h"

enum {
  MOVING_DIRS = 5, /* those that can be in S: all but direction 1 */
  LOG_CACHE = 1024,
  ZIG_LAYERS = 256
};

struct drumca_event {
  drumca_fast_cell *cells; /* sim->fast's padded array */
  int nx, ny;
  size_t stride;  /* ny + 2 */
  uint8_t *mask;  /* by column (x ny + y): bit d set when (c, d) in S */
  uint32_t *live; /* the columns whose mask is not 0, n_live of them */
  uint32_t *pos;  /* index in live of each such column */
  uint32_t n_live;
  uint64_t total; /* |S| */
  uint64_t all;   /* P = 6 nx ny */
  /* Where rejections are cheaper than the set's upkeep: while |S| / P
   * exceeds this, the attempts are made as the fast engine makes them,
   * S is not kept (rejecting), and it is rebuilt once a sweep of them
   * moves fewer than this fraction (docs/engines.md). */
  double switch_rate;
  bool rejecting;
  /* -1 / log(1 - |S| / P) by |S|, direct-mapped: |S| moves by a few a
   * move, so nearly every skip finds its logarithm here (a total of 0 is
   * never asked for, so the zeroed cache holds nothing wrong). */
  uint64_t log_total[LOG_CACHE];
  double log_q[LOG_CACHE];
  /* The exponential ziggurat (Marsaglia and Tsang 2000), scaled for a
   * 56-bit uniform: layer i's rectangle is [0, zig_w[i] 2^56), the part
   * below zig_k[i] lies under the density, zig_f[i] = exp(-x_i). */
  uint64_t zig_k[ZIG_LAYERS];
  double zig_w[ZIG_LAYERS], zig_f[ZIG_LAYERS];
};

void drumca_event_free(drumca_event *e) {
  if (e == NULL)
    return;
  free(e->mask);
  free(e->live);
  free(e->pos);
  free(e);
}

/* Pairs in S of a mask: a table, since the target may lack a popcount
 * instruction (the library's call costs more than the whole table). */
static const uint8_t pairs_in[64] = {
    0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4, 1, 2, 2, 3, 2, 3,
    3, 4, 2, 3, 3, 4, 3, 4, 4, 5, 1, 2, 2, 3, 2, 3, 3, 4, 2, 3, 3, 4,
    3, 4, 4, 5, 2, 3, 3, 4, 3, 4, 4, 5, 3, 4, 4, 5, 4, 5, 5, 6};

static size_t padded(const drumca_event *e, int x, int y) {
  return (size_t)(x + 1) * e->stride + (size_t)(y + 1);
}

/* The pairs in S of the column at padded index p, from the padded array c
 * of the given stride. Direction 1 (dx = dy = 0) is its own column, dh = 0,
 * never in S. */
static inline unsigned mask_at(const drumca_fast_cell *c, size_t stride,
                               size_t p) {
  const drumca_fast_cell *q = c + p, *r = q + stride;
  const int32_t h = q->h, t = q->thr;
  return (unsigned)(h - q[-1].h >= t) | (unsigned)(h - q[1].h >= t) << 2 |
         (unsigned)(h - r[-1].h >= t) << 3 | (unsigned)(h - r[0].h >= t) << 4 |
         (unsigned)(h - r[1].h >= t) << 5;
}

#if defined(__GNUC__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
/* Four entries of the padded array as four lanes (height in the low half,
 * threshold in the high), by an unaligned load; up to three past the last
 * column of the last row read the array's slack (DRUMCA_FAST_SLACK). */
typedef int32_t lanes __attribute__((vector_size(16)));

static inline lanes entries(const drumca_fast_cell *c) {
  lanes v;
  memcpy(&v, c, sizeof v);
  return v;
}

/* Heights are never negative (a ghost's is INT16_MAX), nor thresholds
 * above INT16_MAX, so no lane needs a sign extension. */
static inline lanes heights(const drumca_fast_cell *c) {
  return entries(c) & 0xffff;
}

/* The masks of the 4 consecutive columns from q, as mask_at's, in the
 * bytes of the value (column j in bits 8 j ..), four at once: a
 * move's box is 2 or 3 rows of 3 or 4 columns, and comparing lane by lane
 * with h - thr reads each entry once. */
static inline uint32_t row_masks(const drumca_fast_cell *q, size_t stride) {
  const drumca_fast_cell *r = q + stride;
  const lanes here = entries(q), lim = (here & 0xffff) - (here >> 16);
  const lanes v = ((heights(q - 1) <= lim) & 1) |
                  ((heights(q + 1) <= lim) & 4) |
                  ((heights(r - 1) <= lim) & 8) | ((heights(r) <= lim) & 16) |
                  ((heights(r + 1) <= lim) & 32);
  /* Lanes 2 j and 2 j + 1 as one 64-bit word, the second 32 bits up:
   * a shift by 24 brings its 6 bits beside the first's. */
  uint64_t w[2];
  memcpy(w, &v, sizeof w);
  const uint64_t lo = w[0] | w[0] >> 24, hi = w[1] | w[1] >> 24;
  return (uint32_t)(lo & 0xffffu) | (uint32_t)(hi & 0xffffu) << 16;
}
#else
static inline uint32_t row_masks(const drumca_fast_cell *q, size_t stride) {
  uint32_t all = 0;
  for (int j = 0; j < 4; j++)
    all |= mask_at(q, stride, (size_t)j) << 8 * j;
  return all;
}
#endif

/* The masks of the columns from m on, in the bytes of the value, as
 * row_masks gives them; up to 3 past the last column read the mask
 * array's slack. */
static inline uint32_t stored_masks(const uint8_t *m) {
  return (uint32_t)m[0] | (uint32_t)m[1] << 8 | (uint32_t)m[2] << 16 |
         (uint32_t)m[3] << 24;
}

/* Sets column col's mask to m: the list of live columns changes only when
 * the mask becomes or stops being 0 (a swap with the last). Most masks of
 * a move's neighbourhood keep their value: that path stores nothing (the
 * mask's byte store may alias every field). */
static inline void set_mask(drumca_event *e, uint32_t col, unsigned m) {
  const unsigned old = e->mask[col];
  if (m == old)
    return;
  e->mask[col] = (uint8_t)m;
  e->total = e->total + (uint64_t)pairs_in[m] - (uint64_t)pairs_in[old];
  if (old == 0) {
    e->pos[col] = e->n_live;
    e->live[e->n_live++] = col;
  } else if (m == 0) {
    const uint32_t i = e->pos[col], last = e->live[--e->n_live];
    e->live[i] = last;
    e->pos[last] = i;
  }
}

/* Learns every threshold the workspace lacks, computes every mask and
 * lists the live columns in column order: the same workspace for the same
 * lattice, however it was reached. */
static void rebuild(drumca_event *e, drumca_sim *sim) {
  e->rejecting = false;
  uint64_t total = 0;
  for (int x = 0; x < e->nx; x++) {
    const size_t row = padded(e, x, 0);
    for (int y = 0; y < e->ny; y++)
      if (e->cells[row + (size_t)y].thr == 0)
        (void)drumca_fast_learn(sim->fast, sim, x, y);
    uint8_t *mask = e->mask + drumca_col(sim->lat, x, 0);
    for (int y = 0; y < e->ny; y += 4) {
      const int n = e->ny - y < 4 ? e->ny - y : 4;
      const uint32_t m = row_masks(e->cells + row + (size_t)y, e->stride);
      for (int j = 0; j < n; j++) {
        const uint8_t mj = (uint8_t)(m >> 8 * j);
        mask[y + j] = mj;
        total += pairs_in[mj];
      }
    }
  }
  e->total = total;
  uint32_t n_live = 0;
  const uint32_t cols = (uint32_t)e->nx * (uint32_t)e->ny;
  for (uint32_t c = 0; c < cols; c++)
    if (e->mask[c] != 0) {
      e->live[n_live] = c;
      e->pos[c] = n_live++;
    }
  e->n_live = n_live;
}

/* After the move of the top of (x, y) in direction d: the masks that can
 * have changed are those of the columns whose targets include the source
 * or the target (a, b), (a - dx', b - dy'), and of those whose threshold
 * the move stepped, whose stencil holds (a, b): (a, b + ey) and
 * (a - ex, b + ey). One box covers both ends: x - 1 .. x + dx (+ 1 with
 * the uphill stencil), and y - 1 .. y + 1 widened by dy. */
static void refresh_near(drumca_event *e, const drumca_sim *sim, int x, int y,
                         int d) {
  const bool periodic = sim->rules.periodic_y;
  const int dx = d / 3, dy = d % 3 - 1;
  const int x_lo = x > 0 ? x - 1 : 0;
  int x_hi = x + dx + (sim->rules.ex < 0);
  x_hi = x_hi < e->nx ? x_hi : e->nx - 1;
  const int y_lo = y - 1 + (dy < 0 ? dy : 0), y_hi = y + 1 + (dy > 0 ? dy : 0);
  const drumca_fast_cell *cells = e->cells;
  const size_t stride = e->stride;
  const int ny = e->ny;
  const bool inside = y_lo >= 0 && y_hi < ny; /* nearly always */
  for (int xq = x_lo; xq <= x_hi; xq++) {
    const size_t row = padded(e, xq, 0);
    const uint32_t base = (uint32_t)xq * (uint32_t)ny;
    if (inside) {
      /* Only the columns whose mask changed, in column order. */
      const uint32_t col = base + (uint32_t)y_lo;
      const int n = y_hi - y_lo + 1;
      const uint32_t in_box = n == 4 ? UINT32_MAX : (1u << 8 * n) - 1;
      const uint32_t m = row_masks(cells + row + (size_t)y_lo, stride);
      for (uint32_t diff = (m ^ stored_masks(e->mask + col)) & in_box;
           diff != 0;) {
        const int j = __builtin_ctz(diff) / 8;
        set_mask(e, col + (uint32_t)j, m >> 8 * j & 0xffu);
        diff &= ~(0xffu << 8 * j);
      }
      continue;
    }
    for (int yq = y_lo; yq <= y_hi; yq++) {
      int yw = yq;
      if (yw < 0 || yw >= ny) {
        if (!periodic)
          continue;
        yw = (yw % ny + ny) % ny; /* ny may be below the reach */
      }
      set_mask(e, base + (uint32_t)yw,
               mask_at(cells, stride, row + (size_t)yw));
    }
  }
}

/* The start of the exponential's tail, the ziggurat's x_255, and the
 * area of each layer (Marsaglia and Tsang 2000, 256 layers). */
#define ZIG_R 7.697117470131487
#define ZIG_AREA 3.949659822581572e-3

/* Fills the ziggurat's tables (Marsaglia and Tsang's setup, with 2^56 for
 * their 2^32: the draws below carry 56 bits besides the layer's 8). */
static void zig_tables(drumca_event *e) {
  const double m = 0x1.0p56, q = ZIG_AREA / exp(-ZIG_R);
  double de = ZIG_R, te = ZIG_R;
  e->zig_k[0] = (uint64_t)(ZIG_R / q * m);
  e->zig_k[1] = 0;
  e->zig_w[0] = q / m;
  e->zig_w[ZIG_LAYERS - 1] = ZIG_R / m;
  e->zig_f[0] = 1;
  e->zig_f[ZIG_LAYERS - 1] = exp(-ZIG_R);
  for (int i = ZIG_LAYERS - 2; i >= 1; i--) {
    de = -log(ZIG_AREA / de + exp(-de));
    e->zig_k[i + 1] = (uint64_t)(de / te * m);
    te = de;
    e->zig_f[i] = exp(-de);
    e->zig_w[i] = de / m;
  }
}

/* A uniform double in (0, 1]. */
static inline double open_uniform(drumca_rng *rng) {
  return (double)((drumca_rng_next(rng) >> 11) + 1) * 0x1.0p-53;
}

/* E ~ Exp(1) by the ziggurat: the layer from a draw's low 8 bits, the
 * abscissa from its other 56, so the two are independent; nearly every
 * draw lands inside its layer's part under the density and ends here. */
static inline double draw_exponential(const drumca_event *e, drumca_rng *rng) {
  for (;;) {
    const uint64_t v = drumca_rng_next(rng);
    const unsigned i = (unsigned)(v & (ZIG_LAYERS - 1));
    const uint64_t j = v >> 8;
    if (j < e->zig_k[i])
      return (double)j * e->zig_w[i];
    if (i == 0) /* the tail past ZIG_R, memoryless */
      return ZIG_R - log(open_uniform(rng));
    const double x = (double)j * e->zig_w[i];
    const double f_lo = e->zig_f[i], f_hi = e->zig_f[i - 1];
    if (f_lo + drumca_rng_uniform(rng) * (f_hi - f_lo) < exp(-x))
      return x;
  }
}

/* E / lambda, lambda = -log(1 - p), whose floor is the number of rejected
 * attempts before the next move (S not empty): P(floor >= k) =
 * exp(-lambda k) = (1 - p)^k. */
static inline double draw_skip(drumca_event *e, drumca_rng *rng) {
  if (e->total == e->all)
    return 0;
  const size_t i = e->total & (LOG_CACHE - 1);
  if (e->log_total[i] != e->total) {
    e->log_total[i] = e->total;
    e->log_q[i] = -1 / log1p(-(double)e->total / (double)e->all);
  }
  return draw_exponential(e, rng) * e->log_q[i];
}

/* The directions that can be in S, by index. */
static const uint8_t moving_dir[MOVING_DIRS] = {0, 2, 3, 4, 5};

/* The move, uniform over S (S not empty): column col, direction *d. A
 * live column and one of its five directions that can move, uniformly,
 * until the pair is in S: each try succeeds with |S| / (5 n_live), about
 * 0.45 at r = 100. */
static inline uint32_t draw_move(const drumca_event *e, drumca_rng *rng,
                                 int *d) {
  const uint64_t choices = (uint64_t)MOVING_DIRS * e->n_live;
  for (;;) {
    const uint64_t u = drumca_rng_below(rng, choices);
    const uint64_t i = u / MOVING_DIRS;
    const unsigned dir = moving_dir[u - i * MOVING_DIRS];
    const uint32_t col = e->live[i];
    if (e->mask[col] >> dir & 1) {
      *d = (int)dir;
      return col;
    }
  }
}

uint64_t drumca_event_pairs(const drumca_sim *sim) { return sim->event->total; }

bool drumca_event_next(const drumca_sim *sim, drumca_rng *rng, double *failures,
                       int *x, int *y, int *d) {
  drumca_event *e = sim->event;
  if (e->total == 0)
    return false;
  *failures = floor(draw_skip(e, rng));
  const uint32_t col = draw_move(e, rng, d);
  *x = (int)(col / (uint32_t)e->ny);
  *y = (int)(col % (uint32_t)e->ny);
  return true;
}

/* n attempts with S kept: skips and moves until a skip passes the budget
 * (or S is empty, when the rest are rejections); counts n attempts. */
static void skip_slides(drumca_sim *sim, uint64_t n) {
  drumca_event *e = sim->event;
  const uint32_t ny = (uint32_t)e->ny;
  drumca_rng rng = sim->rng;
  uint64_t left = n, accepted = 0;
  while (left > 0 && e->total > 0) {
    /* floor(q) >= left exactly when q >= left, an integer; below it the
     * conversion is the floor (q >= 0). */
    const double q = draw_skip(e, &rng);
    if (q >= (double)left)
      break;
    left -= (uint64_t)q + 1;
    int d;
    const uint32_t col = draw_move(e, &rng, &d);
    const int x = (int)(col / ny), y = (int)(col % ny);
    drumca_fast_move(sim->fast, sim, x, y, d);
    refresh_near(e, sim, x, y, d);
    accepted++;
  }
  sim->rng = rng;
  sim->attempts += n;
  sim->accepted += accepted;
}

/* Whether rejections are the cheaper way from this state (S just built). */
static void choose_mode(drumca_event *e) {
  e->rejecting = (double)e->total > e->switch_rate * (double)e->all;
}

/* n attempts: while rejecting, a sweep at a time (or what is left) by the
 * fast engine's rejection loop, the same chain; then with S. Which way
 * makes an attempt depends only on the trajectory so far, so the law is
 * the chain's either way, and the run is a function of the seed. */
static void event_slides(drumca_sim *sim, uint64_t n) {
  drumca_event *e = sim->event;
  const uint64_t sweep = (uint64_t)e->nx * (uint64_t)e->ny;
  while (n > 0 && e->rejecting) {
    const uint64_t chunk = n < sweep ? n : sweep;
    const uint64_t before = sim->accepted;
    drumca_fast_slides(sim->fast, sim, chunk);
    n -= chunk;
    if ((double)(sim->accepted - before) < e->switch_rate * (double)chunk)
      rebuild(e, sim);
  }
  if (n > 0)
    skip_slides(sim, n);
}

void drumca_event_set_switch(drumca_sim *sim, double rate) {
  drumca_event *e = sim->event;
  e->switch_rate = rate;
  if (e->rejecting)
    rebuild(e, sim);
  choose_mode(e);
}

static bool event_can_slide(drumca_sim *sim) {
  return sim->event->rejecting ? drumca_fast_can_slide(sim->fast, sim)
                               : sim->event->total > 0;
}

/* The fast engine's rotation keeps the thresholds it can; rebuild learns
 * the rest. On an overflow nothing moved, and the rebuild gives the same
 * workspace in column order. */
static drumca_status event_rotate(drumca_sim *sim, drumca_error *err) {
  const drumca_status st = drumca_fast_rotate(sim->fast, sim, err);
  rebuild(sim->event, sim);
  choose_mode(sim->event);
  return st;
}

static drumca_status event_prime(drumca_sim *sim, drumca_error *err) {
  const uint64_t cols = (uint64_t)sim->lat->nx * (uint64_t)sim->lat->ny;
  if (cols > UINT32_MAX)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "the event engine supports at most %u columns, not "
                       "%llu; use --engine fast",
                       (unsigned)UINT32_MAX, (unsigned long long)cols);
  if (sim->fast == NULL) {
    const drumca_status st = drumca_fast_alloc(sim, &sim->fast, err);
    if (st != DRUMCA_OK)
      return st;
  }
  drumca_event *e = sim->event;
  if (e == NULL) {
    e = calloc(1, sizeof *e);
    if (e != NULL) {
      e->mask = calloc((size_t)cols + 3, sizeof *e->mask); /* + slack */
      e->live = calloc((size_t)cols, sizeof *e->live);
      e->pos = calloc((size_t)cols, sizeof *e->pos);
    }
    if (e == NULL || e->mask == NULL || e->live == NULL || e->pos == NULL) {
      drumca_event_free(e);
      return drumca_fail(err, DRUMCA_ENOMEM,
                         "out of memory for the event engine's %llu columns",
                         (unsigned long long)cols);
    }
    e->nx = sim->lat->nx;
    e->ny = sim->lat->ny;
    e->stride = (size_t)e->ny + 2;
    e->all = 6 * cols;
    e->switch_rate = DRUMCA_EVENT_SWITCH;
    zig_tables(e);
    sim->event = e;
  }
  /* The lattice may have changed under another engine since. */
  drumca_fast_reload(sim->fast, sim);
  e->cells = drumca_fast_cells(sim->fast);
  rebuild(e, sim);
  choose_mode(e);
  return DRUMCA_OK;
}

/* --------------------------------------------------------------- check -- */

/* Column (x, y)'s pairs in S by the reference rule (slide.c). */
static unsigned reference_mask(const drumca_sim *sim, int x, int y) {
  const drumca_lattice *lat = sim->lat;
  const int32_t h = lat->h[drumca_col(lat, x, y)];
  if (h == 0)
    return 0;
  const int64_t friction = drumca_friction(lat, &sim->rules, x, y, h - 1,
                                           drumca_cell(lat, x, y, h - 1));
  unsigned m = 0;
  for (int d = 0; d < 6; d++) {
    const int tx = x + d / 3;
    int ty = y + d % 3 - 1;
    if (sim->rules.periodic_y)
      ty = (ty + lat->ny) % lat->ny;
    if (tx >= lat->nx || ty < 0 || ty >= lat->ny)
      continue;
    const int64_t dh = h - lat->h[drumca_col(lat, tx, ty)];
    m |= (unsigned)(dh > 0 && dh * DRUMCA_FRICTION_SCALE > friction) << d;
  }
  return m;
}

drumca_status drumca_event_check(const drumca_sim *sim, drumca_error *err) {
  const drumca_event *e = sim->event;
  drumca_status st = drumca_fast_check(sim->fast, sim, err);
  if (st != DRUMCA_OK || e->rejecting)
    return st;
  uint64_t total = 0;
  uint32_t n_live = 0;
  for (int x = 0; x < e->nx; x++)
    for (int y = 0; y < e->ny; y++) {
      const uint32_t col = (uint32_t)drumca_col(sim->lat, x, y);
      if (e->cells[padded(e, x, y)].thr == 0)
        return drumca_fail(err, DRUMCA_EFORMAT,
                           "event engine: threshold of (%d, %d) not known", x,
                           y);
      const unsigned want = reference_mask(sim, x, y);
      if (e->mask[col] != want)
        return drumca_fail(err, DRUMCA_EFORMAT,
                           "event engine: pairs of (%d, %d) are %#x, the "
                           "rules say %#x",
                           x, y, (unsigned)e->mask[col], want);
      if (want != 0) {
        const uint32_t i = e->pos[col];
        if (i >= e->n_live || e->live[i] != col)
          return drumca_fail(err, DRUMCA_EFORMAT,
                             "event engine: column (%d, %d) is not listed as "
                             "live",
                             x, y);
        n_live++;
      }
      total += pairs_in[want];
    }
  if (n_live != e->n_live)
    return drumca_fail(err, DRUMCA_EFORMAT,
                       "event engine: %u live columns listed, the pairs say "
                       "%u",
                       (unsigned)e->n_live, (unsigned)n_live);
  if (total != e->total)
    return drumca_fail(err, DRUMCA_EFORMAT,
                       "event engine: |S| = %llu, the pairs say %llu",
                       (unsigned long long)e->total, (unsigned long long)total);
  return DRUMCA_OK;
}

/* The sector mode refuses this engine (drumca_engine_validate), so the
 * sector and MPI entries are never called. */
const drumca_engine_ops drumca_event_ops = {
    .engine = DRUMCA_ENGINE_EVENT,
    .name = "event",
    .prime = event_prime,
    .slides = event_slides,
    .sector_slides = NULL,
    .can_slide = event_can_slide,
    .rotate = event_rotate,
    .rotate_forget = NULL,
    .rotate_slices = NULL,
    .reload_columns = NULL,
};
