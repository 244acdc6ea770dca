/*
 * config.c: a run's settings by name, from flags or an INI file (inih).
 *
 * Invariant: the table below is the one list of settings, each with its
 * setter (flags and INI files) and its getter (the text that sets the same
 * value again: the help's defaults and a run's config.ini), so a setting
 * cannot be read in one place and missing from another.
 */
#include "drumca/config.h"

#include <errno.h>
#include <ini.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void drumca_config_init(drumca_config *cfg) {
  memset(cfg, 0, sizeof *cfg);
  cfg->model = drumca_params_default();
  cfg->engine = DRUMCA_ENGINE_FAST;
  cfg->steps = 1000;
  cfg->sample_every = 10;
  cfg->average_from = -1;
  snprintf(cfg->out_dir, sizeof cfg->out_dir, "%s", "drumca-out");
  cfg->progress = DRUMCA_PROGRESS_AUTO;
}

void drumca_config_free(drumca_config *cfg) {
  free(cfg->snapshot_at);
  cfg->snapshot_at = NULL;
  cfg->n_snapshots = 0;
}

long drumca_config_average_from(const drumca_config *cfg) {
  return cfg->average_from >= 0 ? cfg->average_from : cfg->steps / 2;
}

/* --------------------------------------------------------- value parsers -- */

/* The one rule for numbers, flags and files alike (README, "Running"):
 * decimal digits with an optional sign and nothing else around them; a
 * real may also have a decimal point and an exponent. strtol and strtod
 * alone would also take leading spaces, hex (0x10) and, for reals, inf,
 * nan and hex floats, so a text is checked against the rule first. */

static bool is_digit(char c) { return c >= '0' && c <= '9'; }

/* An optional sign, then decimal digits, all of text: *negative and the
 * magnitude, *big when it passes UINT64_MAX. False for anything else. */
static bool scan_integer(const char *text, bool *negative, uint64_t *mag,
                         bool *big) {
  const char *p = text;
  *negative = *p == '-';
  if (*p == '-' || *p == '+')
    p++;
  if (!is_digit(*p))
    return false;
  *mag = 0;
  *big = false;
  for (; is_digit(*p); p++) {
    const uint64_t d = (uint64_t)(*p - '0');
    if (*mag > (UINT64_MAX - d) / 10)
      *big = true;
    else
      *mag = *mag * 10 + d;
  }
  return *p == '\0';
}

/* [+-] digits [. digits] [e|E [+-] digits], at least one digit before the
 * exponent ("5.", ".5" and "1e3" are numbers; "e3", "." and "1e" not). */
static bool is_decimal_real(const char *text) {
  const char *p = text;
  if (*p == '-' || *p == '+')
    p++;
  size_t digits = 0;
  for (; is_digit(*p); p++)
    digits++;
  if (*p == '.')
    for (p++; is_digit(*p); p++)
      digits++;
  if (digits == 0)
    return false;
  if (*p == 'e' || *p == 'E') {
    p++;
    if (*p == '-' || *p == '+')
      p++;
    if (!is_digit(*p))
      return false;
    while (is_digit(*p))
      p++;
  }
  return *p == '\0';
}

static drumca_status parse_long(const char *name, const char *text, long lo,
                                long hi, long *out, drumca_error *err) {
  bool negative = false, big = false;
  uint64_t mag = 0;
  if (!scan_integer(text, &negative, &mag, &big))
    return drumca_fail(err, DRUMCA_EINVAL,
                       "%s: '%s' is not an integer (decimal digits, no spaces)",
                       name, text);
  const uint64_t most = negative ? (uint64_t)LONG_MAX + 1 : (uint64_t)LONG_MAX;
  long v = 0;
  if (!big && mag <= most)
    v = negative ? (mag == most ? LONG_MIN : -(long)mag) : (long)mag;
  if (big || mag > most || v < lo || v > hi)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "%s = %s is out of range [%ld, %ld]", name, text, lo, hi);
  *out = v;
  return DRUMCA_OK;
}

static drumca_status parse_int(const char *name, const char *text, int lo,
                               int *out, drumca_error *err) {
  long v = 0;
  const drumca_status st = parse_long(name, text, lo, INT_MAX, &v, err);
  if (st == DRUMCA_OK)
    *out = (int)v;
  return st;
}

static drumca_status parse_double(const char *name, const char *text,
                                  double lo, double hi, double *out,
                                  drumca_error *err) {
  if (!is_decimal_real(text))
    return drumca_fail(err, DRUMCA_EINVAL,
                       "%s: '%s' is not a finite number (decimal, such as "
                       "0.44 or 1e-3; no spaces)",
                       name, text);
  /* The text is a decimal number, so strtod reads all of it; only its
   * size can fail (1e999). */
  const double v = strtod(text, NULL);
  if (!isfinite(v) || v < lo || v > hi)
    return drumca_fail(err, DRUMCA_EINVAL, "%s = %s is out of range [%g, %g]",
                       name, text, lo, hi);
  *out = v;
  return DRUMCA_OK;
}

drumca_status drumca_parse_integer(const char *name, const char *text, long lo,
                                   long hi, long *out, drumca_error *err) {
  return parse_long(name, text, lo, hi, out, err);
}

drumca_status drumca_parse_real(const char *name, const char *text, double lo,
                                double hi, double *out, drumca_error *err) {
  return parse_double(name, text, lo, hi, out, err);
}

static drumca_status parse_seed(const char *text, uint64_t *out,
                                drumca_error *err) {
  bool negative = false, big = false;
  uint64_t mag = 0;
  if (!scan_integer(text, &negative, &mag, &big))
    return drumca_fail(err, DRUMCA_EINVAL,
                       "seed: '%s' is not an integer (decimal digits, no "
                       "spaces)",
                       text);
  if (big || (negative && mag != 0))
    return drumca_fail(err, DRUMCA_EINVAL,
                       "seed = %s is out of range [0, %" PRIu64 "]", text,
                       UINT64_MAX);
  *out = mag;
  return DRUMCA_OK;
}

static drumca_status parse_bool(const char *name, const char *text, bool *out,
                                drumca_error *err) {
  static const char *const yes[] = {"on", "true", "yes", "1"};
  static const char *const no[] = {"off", "false", "no", "0"};
  for (size_t i = 0; i < 4; i++) {
    if (strcmp(text, yes[i]) == 0) {
      *out = true;
      return DRUMCA_OK;
    }
    if (strcmp(text, no[i]) == 0) {
      *out = false;
      return DRUMCA_OK;
    }
  }
  return drumca_fail(err, DRUMCA_EINVAL, "%s: '%s' is not one of: on, off",
                     name, text);
}

static int compare_long(const void *a, const void *b) {
  const long x = *(const long *)a, y = *(const long *)b;
  return (x > y) - (x < y);
}

/* "t1,t2,..." into a sorted list without duplicates; "" or "none" clears. */
static drumca_status parse_snapshots(drumca_config *cfg, const char *text,
                                     drumca_error *err) {
  size_t cap = 1;
  for (const char *c = text; *c; c++)
    cap += *c == ',';
  long *times = calloc(cap, sizeof *times);
  char *copy = malloc(strlen(text) + 1);
  if (times == NULL || copy == NULL) {
    free(times);
    free(copy);
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory reading snapshot-at");
  }
  strcpy(copy, text);
  size_t n = 0;
  drumca_status st = DRUMCA_OK;
  if (strcmp(copy, "") != 0 && strcmp(copy, "none") != 0) {
    char *item = copy;
    for (;;) {
      char *comma = strchr(item, ',');
      if (comma != NULL)
        *comma = '\0';
      /* Blanks around a comma belong to the list, as in a sweep's [grid]
       * ("0, 100"); each item itself is a number by the one rule. */
      item += strspn(item, " \t");
      for (size_t len = strlen(item);
           len > 0 && (item[len - 1] == ' ' || item[len - 1] == '\t');)
        item[--len] = '\0';
      st = parse_long("snapshot-at", item, 0, LONG_MAX, &times[n], err);
      if (st != DRUMCA_OK)
        break;
      n++;
      if (comma == NULL)
        break;
      item = comma + 1;
    }
  }
  free(copy);
  if (st != DRUMCA_OK) {
    free(times);
    return st;
  }
  qsort(times, n, sizeof *times, compare_long);
  size_t unique = 0;
  for (size_t i = 0; i < n; i++)
    if (unique == 0 || times[i] != times[unique - 1])
      times[unique++] = times[i];
  free(cfg->snapshot_at);
  cfg->snapshot_at = times;
  cfg->n_snapshots = unique;
  return DRUMCA_OK;
}

/* ----------------------------------------------------------- the table -- */

typedef drumca_status (*setter_fn)(drumca_config *, const char *,
                                   drumca_error *);

#define SETTER(fname) \
  static drumca_status fname(drumca_config *c, const char *v, drumca_error *e)

SETTER(set_nx) { return parse_int("nx", v, 1, &c->model.nx, e); }
SETTER(set_ny) { return parse_int("ny", v, 1, &c->model.ny, e); }
SETTER(set_nz) { return parse_int("nz", v, 1, &c->model.nz, e); }
SETTER(set_h0) {
  const drumca_status st = parse_int("h0", v, 0, &c->model.h0, e);
  if (st == DRUMCA_OK)
    c->model.fill = NAN;
  return st;
}
SETTER(set_fill) {
  const drumca_status st = parse_double("fill", v, 0.0, 1.0, &c->model.fill, e);
  if (st == DRUMCA_OK)
    c->model.h0 = -1;
  return st;
}
SETTER(set_faa) {
  return parse_double("faa", v, 0.0, DRUMCA_FRICTION_MAX, &c->model.faa, e);
}
SETTER(set_fab) {
  return parse_double("fab", v, 0.0, DRUMCA_FRICTION_MAX, &c->model.fab, e);
}
SETTER(set_fbb) {
  return parse_double("fbb", v, 0.0, DRUMCA_FRICTION_MAX, &c->model.fbb, e);
}
SETTER(set_r) { return parse_long("r", v, 1, LONG_MAX, &c->model.r, e); }
SETTER(set_lambda) {
  return parse_double("lambda", v, 0.0, 1.0, &c->model.lambda, e);
}
SETTER(set_steps) { return parse_long("steps", v, 0, LONG_MAX, &c->steps, e); }
SETTER(set_seed) { return parse_seed(v, &c->model.seed, e); }
SETTER(set_end_wall) {
  return drumca_wall_parse(v, true, &c->model.end_wall, e) == DRUMCA_OK
             ? DRUMCA_OK
             : drumca_fail(e, DRUMCA_EINVAL,
                           "end-wall: '%s' is not one of: B, A, empty, periodic",
                           v);
}
SETTER(set_x_wall) {
  return drumca_wall_parse(v, false, &c->model.x_wall, e) == DRUMCA_OK
             ? DRUMCA_OK
             : drumca_fail(e, DRUMCA_EINVAL,
                           "x-wall: '%s' is not one of: empty, A, B", v);
}
SETTER(set_floor) {
  return drumca_wall_parse(v, false, &c->model.floor, e) == DRUMCA_OK
             ? DRUMCA_OK
             : drumca_fail(e, DRUMCA_EINVAL,
                           "floor: '%s' is not one of: empty, A, B", v);
}
SETTER(set_slide_unit) {
  return drumca_slide_unit_parse(v, &c->model.slide_unit, e) == DRUMCA_OK
             ? DRUMCA_OK
             : drumca_fail(e, DRUMCA_EINVAL,
                           "slide-unit: '%s' is not one of: sweep, attempt, "
                           "relax",
                           v);
}
SETTER(set_relax_cap) {
  return parse_int("relax-cap", v, 1, &c->model.relax_cap, e);
}
SETTER(set_friction_side) {
  return drumca_friction_side_parse(v, &c->model.friction_side, e) == DRUMCA_OK
             ? DRUMCA_OK
             : drumca_fail(e, DRUMCA_EINVAL,
                           "friction-side: '%s' is not one of: uphill, "
                           "downhill",
                           v);
}
SETTER(set_self_term) {
  return parse_bool("self-term", v, &c->model.self_term, e);
}
SETTER(set_preset) { return drumca_params_preset(&c->model, v, e); }
SETTER(set_engine) { return drumca_engine_parse(v, &c->engine, e); }
SETTER(set_sectors) { return parse_int("sectors", v, 0, &c->sectors, e); }
SETTER(set_threads) { return parse_int("threads", v, 0, &c->threads, e); }
SETTER(set_sample_every) {
  return parse_long("sample-every", v, 1, LONG_MAX, &c->sample_every, e);
}
SETTER(set_snapshot_at) { return parse_snapshots(c, v, e); }
SETTER(set_average_from) {
  return parse_long("average-from", v, 0, LONG_MAX, &c->average_from, e);
}
SETTER(set_checkpoint_every) {
  return parse_long("checkpoint-every", v, 0, LONG_MAX, &c->checkpoint_every,
                    e);
}
SETTER(set_out) {
  if (v[0] == '\0')
    return drumca_fail(e, DRUMCA_EINVAL, "out: the directory name is empty");
  if (strlen(v) >= sizeof c->out_dir - 64)
    return drumca_fail(e, DRUMCA_EINVAL, "out: the directory name is too long");
  snprintf(c->out_dir, sizeof c->out_dir, "%s", v);
  return DRUMCA_OK;
}
SETTER(set_force) { return parse_bool("force", v, &c->force, e); }
SETTER(set_quiet) { return parse_bool("quiet", v, &c->quiet, e); }
SETTER(set_progress) {
  bool on = false;
  const drumca_status st = parse_bool("progress", v, &on, e);
  if (st == DRUMCA_OK)
    c->progress = on ? DRUMCA_PROGRESS_ON : DRUMCA_PROGRESS_OFF;
  return st;
}

/* -------------------------------------------------------------- getters -- */

/* A setting's value as the text its setter reads back to the same value:
 * true and written into buf (NUL-terminated) when the setting has one,
 * false when it is unset (h0 while fill is used, no snapshots, the
 * average-from of steps / 2) or not a value (preset). */
typedef bool (*getter_fn)(const drumca_config *c, char *buf, size_t size);
#define GETTER(name) \
  static bool name(const drumca_config *c, char *buf, size_t size)

/* The shortest %g text that reads back to v exactly. */
static bool put_real(char *buf, size_t size, double v) {
  for (int digits = 1; digits <= 17; digits++) {
    snprintf(buf, size, "%.*g", digits, v);
    if (strtod(buf, NULL) == v)
      return true;
  }
  return true;
}
static bool put_long(char *buf, size_t size, long v) {
  snprintf(buf, size, "%ld", v);
  return true;
}
static bool put_text(char *buf, size_t size, const char *text) {
  snprintf(buf, size, "%s", text);
  return true;
}

GETTER(get_none) {
  (void)c;
  (void)buf;
  (void)size;
  return false;
}
GETTER(get_nx) { return put_long(buf, size, c->model.nx); }
GETTER(get_ny) { return put_long(buf, size, c->model.ny); }
GETTER(get_nz) { return put_long(buf, size, c->model.nz); }
GETTER(get_h0) { return c->model.h0 >= 0 && put_long(buf, size, c->model.h0); }
GETTER(get_fill) {
  return c->model.h0 < 0 && put_real(buf, size, c->model.fill);
}
GETTER(get_faa) { return put_real(buf, size, c->model.faa); }
GETTER(get_fab) { return put_real(buf, size, c->model.fab); }
GETTER(get_fbb) { return put_real(buf, size, c->model.fbb); }
GETTER(get_r) { return put_long(buf, size, c->model.r); }
GETTER(get_lambda) { return put_real(buf, size, c->model.lambda); }
GETTER(get_steps) { return put_long(buf, size, c->steps); }
GETTER(get_seed) {
  snprintf(buf, size, "%" PRIu64, c->model.seed);
  return true;
}
GETTER(get_end_wall) {
  return put_text(buf, size, drumca_wall_name(c->model.end_wall));
}
GETTER(get_x_wall) {
  return put_text(buf, size, drumca_wall_name(c->model.x_wall));
}
GETTER(get_floor) {
  return put_text(buf, size, drumca_wall_name(c->model.floor));
}
GETTER(get_slide_unit) {
  return put_text(buf, size, drumca_slide_unit_name(c->model.slide_unit));
}
GETTER(get_relax_cap) { return put_long(buf, size, c->model.relax_cap); }
GETTER(get_friction_side) {
  return put_text(buf, size,
                  drumca_friction_side_name(c->model.friction_side));
}
GETTER(get_self_term) {
  return put_text(buf, size, c->model.self_term ? "on" : "off");
}
GETTER(get_engine) { return put_text(buf, size, drumca_engine_name(c->engine)); }
GETTER(get_sectors) { return put_long(buf, size, c->sectors); }
GETTER(get_threads) { return put_long(buf, size, c->threads); }
GETTER(get_sample_every) { return put_long(buf, size, c->sample_every); }
GETTER(get_snapshot_at) {
  if (c->n_snapshots == 0 || size == 0)
    return false;
  size_t used = 0;
  buf[0] = '\0';
  for (size_t i = 0; i < c->n_snapshots && used < size; i++) {
    const int n = snprintf(buf + used, size - used, "%s%ld", i ? "," : "",
                           c->snapshot_at[i]);
    used += n > 0 ? (size_t)n : 0;
  }
  return used < size;
}
GETTER(get_average_from) {
  return c->average_from >= 0 && put_long(buf, size, c->average_from);
}
GETTER(get_checkpoint_every) {
  return put_long(buf, size, c->checkpoint_every);
}
GETTER(get_out) { return put_text(buf, size, c->out_dir); }
GETTER(get_force) { return put_text(buf, size, c->force ? "on" : "off"); }
GETTER(get_progress) {
  return c->progress != DRUMCA_PROGRESS_AUTO &&
         put_text(buf, size, c->progress == DRUMCA_PROGRESS_ON ? "on" : "off");
}
GETTER(get_quiet) { return put_text(buf, size, c->quiet ? "on" : "off"); }

/* Whether a setting belongs in a run's config.ini: it changes what the run
 * computes or writes, not where it writes, what the terminal shows or how
 * many threads this machine gives it (which never changes a result). */
enum { IN_INI = 1 };

typedef struct setting {
  drumca_setting_info info;
  setter_fn set;
  getter_fn get;
  int flags; /* IN_INI */
} setting;

static const setting settings[] = {
    {{"preset", "NAME", "the reading of the paper: default or literal "
                        "(applied before the other flags)"},
     set_preset, get_none, 0},
    {{"nx", "N", "cells across the drum, even"}, set_nx, get_nx, IN_INI},
    {{"ny", "N", "cells along the axis"}, set_ny, get_ny, IN_INI},
    {{"nz", "N", "cells in height"}, set_nz, get_nz, IN_INI},
    {{"h0", "N", "initial column height in cells (instead of --fill)"}, set_h0, get_h0, IN_INI},
    {{"fill", "F", "initial height as a fraction of nz, h0 = round(F*nz)"},
     set_fill, get_fill, IN_INI},
    {{"faa", "F", "friction between two A grains"}, set_faa, get_faa, IN_INI},
    {{"fab", "F", "friction between an A and a B grain"},
     set_fab, get_fab, IN_INI},
    {{"fbb", "F", "friction between two B grains"}, set_fbb, get_fbb, IN_INI},
    {{"r", "N", "slide sweeps per rotation, omega = 1/r (unused by "
                "relax)"},
     set_r, get_r, IN_INI},
    {{"lambda", "F", "fraction of A grains"}, set_lambda, get_lambda, IN_INI},
    {{"steps", "N", "time steps (rotations) to run"}, set_steps, get_steps, IN_INI},
    {{"seed", "N", "random seed, 0 .. 2^64-1"}, set_seed, get_seed, IN_INI},
    {{"end-wall", "W", "end walls at y=-1, y=ny: B, A, empty, periodic"},
     set_end_wall, get_end_wall, IN_INI},
    {{"x-wall", "W", "cells at x outside the box: empty, A, B"},
     set_x_wall, get_x_wall, IN_INI},
    {{"floor", "W", "cells below z=0: empty, A, B"}, set_floor, get_floor, IN_INI},
    {{"slide-unit", "U", "sweep (r x Nx*Ny attempts), attempt (r), relax "
                         "(sweeps to rest)"},
     set_slide_unit, get_slide_unit, IN_INI},
    {{"relax-cap", "N", "most sweeps of one relax step"},
     set_relax_cap, get_relax_cap, IN_INI},
    {{"friction-side", "S", "stencil side: uphill (ex in 0,-1) or downhill "
                            "(0,+1)"},
     set_friction_side, get_friction_side, IN_INI},
    {{"self-term", "on|off", "the particle's own cell in the friction"},
     set_self_term, get_self_term, IN_INI},
    {{"engine", "E", "fast or reference: the same trajectory"},
     set_engine, get_engine, IN_INI},
    {{"sectors", "K", "update K slabs of the axis in parallel (0: serial)"},
     set_sectors, get_sectors, IN_INI},
    {{"threads", "N", "threads for --sectors (0: one per processor)"},
     set_threads, get_threads, 0},
    {{"sample-every", "N", "steps between samples"},
     set_sample_every, get_sample_every, IN_INI},
    {{"snapshot-at", "T,...", "steps at which to write sigma_<t>.npy/.vti"},
     set_snapshot_at, get_snapshot_at, IN_INI},
    {{"average-from", "T", "first step of the profile average (steps/2 when not given)"},
     set_average_from, get_average_from, IN_INI},
    {{"checkpoint-every", "N", "write DIR/checkpoint.bin every N steps "
                               "(0: only on a signal)"},
     set_checkpoint_every, get_checkpoint_every, IN_INI},
    {{"out", "DIR", "output directory"}, set_out, get_out, 0},
    {{"force", NULL, "write into a non-empty --out directory"}, set_force, get_force, 0},
    {{"progress", NULL, "show the progress line even when not a terminal"},
     set_progress, get_progress, 0},
    {{"quiet", NULL, "print nothing but errors (no progress, no summary)"},
     set_quiet, get_quiet, 0},
};

#define N_SETTINGS (sizeof settings / sizeof settings[0])

const drumca_setting_info *drumca_config_setting(size_t i) {
  return i < N_SETTINGS ? &settings[i].info : NULL;
}

static const setting *find_setting(const char *name) {
  for (size_t i = 0; i < N_SETTINGS; i++)
    if (strcmp(settings[i].info.name, name) == 0)
      return &settings[i];
  return NULL;
}

bool drumca_config_is_switch(const char *name) {
  const setting *s = find_setting(name);
  return s != NULL && s->info.arg == NULL;
}

bool drumca_config_get(const drumca_config *cfg, const char *name, char *buf,
                       size_t size) {
  const setting *s = find_setting(name);
  return s != NULL && size > 0 && s->get(cfg, buf, size);
}

drumca_status drumca_config_write_ini(const drumca_config *cfg, FILE *f,
                                      drumca_error *err) {
  char value[DRUMCA_PATH_MAX];
  int bad = fputs("# drumca run settings: drumca run --config THIS_FILE "
                  "--out DIR\n# gives the bytes of the run that wrote it.\n"
                  "[run]\n",
                  f) < 0;
  for (size_t i = 0; i < N_SETTINGS && !bad; i++)
    if ((settings[i].flags & IN_INI) &&
        settings[i].get(cfg, value, sizeof value))
      bad = fprintf(f, "%s = %s\n", settings[i].info.name, value) < 0;
  return bad ? drumca_fail(err, DRUMCA_EIO, "cannot write the settings: %s",
                           strerror(errno))
             : DRUMCA_OK;
}

drumca_status drumca_config_set(drumca_config *cfg, const char *name,
                                const char *value, drumca_error *err) {
  const setting *s = find_setting(name);
  if (s == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "unknown setting '%s'", name);
  return s->set(cfg, value, err);
}

/* ------------------------------------------------------------ INI files -- */

/* inih's handler is not told its line, so the reader counts lines and the
 * handler notes the count when it fails. */
typedef struct ini_ctx {
  drumca_config *cfg;
  drumca_error *err;
  drumca_status status;
  FILE *f;
  int lines_read;
  int error_line;
  bool had_pair;     /* inih holds a name since the last [section] */
  bool continuation; /* the line read continues that name's value */
  int first_line[N_SETTINGS]; /* where each setting was given; 0: not yet */
} ini_ctx;

/* inih's isspace, in the C locale. */
static bool is_ini_blank(int c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}


/* Hands inih one whole line per call. inih gives a buffer of num bytes
 * (INI_MAX_LINE, 200) and would take the rest of a longer line for the
 * next line, misreading it and misnumbering every line after: so a comment
 * line of any length is passed cut short (inih ignores it anyway), and any
 * other line that does not fit is refused, naming its number. fgets would
 * also end a line silently at a NUL byte; a file holding one is not a text
 * file, and is refused rather than half-read. */
static char *read_ini_line(char *str, int num, void *stream) {
  static const unsigned char bom[] = {0xef, 0xbb, 0xbf};
  ini_ctx *ctx = stream;
  if (ctx->status != DRUMCA_OK || num < 2)
    return NULL;
  const int line = ctx->lines_read + 1;
  const size_t room = (size_t)num - 1;
  size_t n = 0, pos = 0, bom_run = 0;
  int first = 0; /* the first character after blanks (and a BOM), or 0 */
  bool any = false, cut = false;
  for (int c; (c = fgetc(ctx->f)) != EOF; pos++) {
    any = true;
    if (c == '\0') {
      ctx->error_line = line;
      ctx->status = drumca_fail(ctx->err, DRUMCA_EINVAL,
                                "holds a NUL byte: not a text file");
      return NULL;
    }
    if (c == '\n')
      break;
    if (c == '\r') { /* a CRLF line end: not part of the line */
      const int next = fgetc(ctx->f);
      if (next == '\n' || next == EOF)
        break;
      ungetc(next, ctx->f);
    }
    const bool in_bom = line == 1 && pos < 3 && pos == bom_run &&
                        (unsigned char)c == bom[pos];
    bom_run += in_bom;
    if (first == 0 && !in_bom && !is_ini_blank(c))
      first = c;
    if (n < room)
      str[n++] = (char)c;
    else
      cut = true;
  }
  if (!any)
    return NULL;
  str[n] = '\0';
  ctx->lines_read = line;
  const bool comment = first == 0 || first == ';' || first == '#';
  if (cut && !comment) {
    ctx->error_line = line;
    ctx->status = drumca_fail(ctx->err, DRUMCA_EINVAL,
                              "the line is longer than %d characters (only "
                              "a comment line may be longer)",
                              num - 1);
    return NULL;
  }
  /* inih's order: a comment, then an indented line after a name (a
   * continuation of its value), then a [section], then name = value. */
  ctx->continuation = !comment && ctx->had_pair && is_ini_blank(str[0]);
  if (!comment && !ctx->continuation)
    ctx->had_pair = first != '[';
  return str;
}

static int on_ini_pair(void *user, const char *section, const char *name,
                       const char *value) {
  (void)section;
  ini_ctx *ctx = user;
  if (ctx->status != DRUMCA_OK)
    return 0;
  const int line = ctx->lines_read;
  ctx->error_line = line;
  if (ctx->continuation) {
    ctx->status = drumca_fail(ctx->err, DRUMCA_EINVAL,
                              "an indented line would continue the value of "
                              "'%s' above; give each setting on one line, "
                              "not indented",
                              name);
    return 0;
  }
  if (strcmp(name, "config") == 0) {
    ctx->status = drumca_fail(ctx->err, DRUMCA_EINVAL,
                              "a config file cannot name another config file");
    return 0;
  }
  /* The file says one thing per setting: a second value would silently
   * win, so a repeat is a mistake to show (h0 and fill are one choice). */
  const setting *s = find_setting(name);
  if (s != NULL) {
    const size_t i = (size_t)(s - settings);
    const setting *other = strcmp(name, "h0") == 0     ? find_setting("fill")
                           : strcmp(name, "fill") == 0 ? find_setting("h0")
                                                       : NULL;
    const size_t j = other != NULL ? (size_t)(other - settings) : i;
    if (ctx->first_line[i] != 0) {
      ctx->status = drumca_fail(ctx->err, DRUMCA_EINVAL,
                                "%s is given twice (first on line %d)", name,
                                ctx->first_line[i]);
      return 0;
    }
    if (ctx->first_line[j] != 0) {
      ctx->status = drumca_fail(ctx->err, DRUMCA_EINVAL,
                                "give h0 or fill, not both (%s is on line %d)",
                                settings[j].info.name, ctx->first_line[j]);
      return 0;
    }
    ctx->first_line[i] = line;
  }
  ctx->status = drumca_config_set(ctx->cfg, name, value, ctx->err);
  return ctx->status == DRUMCA_OK;
}

drumca_status drumca_config_load_ini_file(drumca_config *cfg, FILE *f,
                                          const char *path, drumca_error *err) {
  drumca_error inner = {{0}};
  ini_ctx ctx;
  memset(&ctx, 0, sizeof ctx);
  ctx.cfg = cfg;
  ctx.err = &inner;
  ctx.status = DRUMCA_OK;
  ctx.f = f;
  /* A run's run.json given for its config.ini: say so, rather than
   * "not a 'name = value' line" at its first brace. */
  const int first = fgetc(f);
  if (first == '{')
    return drumca_fail(err, DRUMCA_EINVAL,
                       "'%s' is JSON (a run.json?), not an INI file; give the "
                       "run's config.ini (drumca run --config DIR/config.ini)",
                       path);
  if (first != EOF)
    ungetc(first, f);
  errno = 0;
  const int rc = ini_parse_stream(read_ini_line, &ctx, on_ini_pair, &ctx);
  /* A read error (a directory given as the file: EISDIR) ends the lines as
   * EOF would; it must not pass for an empty file. */
  if (ctx.status == DRUMCA_OK && ferror(f))
    return drumca_fail(err, DRUMCA_EIO, "cannot read config file '%s': %s",
                       path, strerror(errno != 0 ? errno : EIO));
  if (ctx.status != DRUMCA_OK)
    return drumca_fail(err, ctx.status, "%s:%d: %s", path, ctx.error_line,
                       inner.msg);
  if (rc == -2)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory reading '%s'", path);
  if (rc != 0)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "%s:%d: not a 'name = value' line or [section]", path,
                       rc);
  return DRUMCA_OK;
}

drumca_status drumca_config_load_ini(drumca_config *cfg, const char *path,
                                     drumca_error *err) {
  FILE *f = fopen(path, "r");
  if (f == NULL)
    return drumca_fail(err, DRUMCA_EIO, "cannot read config file '%s': %s",
                       path, strerror(errno));
  const drumca_status st = drumca_config_load_ini_file(cfg, f, path, err);
  fclose(f);
  return st;
}

/* ------------------------------------------------------------ validation -- */

drumca_status drumca_config_validate(const drumca_config *cfg,
                                     drumca_error *err) {
  drumca_status st = drumca_params_validate(&cfg->model, err);
  if (st == DRUMCA_OK)
    st = drumca_sectors_validate(&cfg->model, cfg->sectors, cfg->threads, err);
  if (st != DRUMCA_OK)
    return st;
  if (cfg->steps < 0)
    return drumca_fail(err, DRUMCA_EINVAL, "steps = %ld is negative",
                       cfg->steps);
  if (cfg->sample_every < 1)
    return drumca_fail(err, DRUMCA_EINVAL, "sample-every = %ld must be >= 1",
                       cfg->sample_every);
  for (size_t i = 0; i < cfg->n_snapshots; i++)
    if (cfg->snapshot_at[i] > cfg->steps)
      return drumca_fail(err, DRUMCA_EINVAL,
                         "snapshot-at %ld is after the last step (steps = %ld)",
                         cfg->snapshot_at[i], cfg->steps);
  /* Nothing would be averaged: every map and the profile would be empty. */
  if (cfg->average_from > cfg->steps)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "average-from %ld is after the last step (steps = %ld)",
                       cfg->average_from, cfg->steps);
  return DRUMCA_OK;
}
