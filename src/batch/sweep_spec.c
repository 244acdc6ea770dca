/*
 * sweep_spec.c: the spec file of `drumca sweep` (docs/sweep.md), an INI
 * file read with inih: [sweep] (the sweep's out and jobs, and settings
 * every job shares), [grid] (a comma-separated list per key, crossed) and
 * [run NAME] sections (explicit parameter sets, crossed with the grid).
 *
 * Invariant: every value is checked by the run setting's own parser
 * (drumca_config_set) as it is read, and every job's whole config by
 * drumca_config_validate, so a spec that loads gives jobs `drumca run`
 * accepts; a mistake is one message naming the file and line (or the job),
 * and nothing here prints or touches any file but the spec.
 */
#include "sweep_spec.h"

#include <errno.h>
#include <ini.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "drumca/runinfo.h"
#include "io/suggest.h"
#include "io/text_file.h"

/* ------------------------------------------------------------ helpers -- */

static char *dup_str(const char *s) {
  const size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d != NULL)
    memcpy(d, s, n);
  return d;
}

/* arr (n elements of size bytes) reallocated with one more, zeroed,
 * element at the end; NULL when out of memory (arr is then unchanged). */
static void *grown(void *arr, size_t n, size_t size) {
  char *bigger = realloc(arr, (n + 1) * size);
  if (bigger != NULL)
    memset(bigger + n * size, 0, size);
  return bigger;
}

/* h0 and fill are one choice (config.h): either replaces the other. */
static bool same_choice(const char *a, const char *b) {
  const bool ha = strcmp(a, "h0") == 0 || strcmp(a, "fill") == 0;
  const bool hb = strcmp(b, "h0") == 0 || strcmp(b, "fill") == 0;
  return strcmp(a, b) == 0 || (ha && hb);
}

/* A directory-name part: letters, digits and . + - kept, anything else
 * (the separators _ and =, '/', spaces) becomes '-'. */
static void sanitise(char *s) {
  for (; *s; s++) {
    const char c = *s;
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                      (c >= '0' && c <= '9') || c == '.' || c == '+' ||
                      c == '-';
    if (!keep)
      *s = '-';
  }
}

/* The entries of the sweep's own directory: a job named so would write
 * into one of them, or the sweep over a job (docs/sweep.md). */
static const char *const sweep_entries[] = {"logs",
                                            "sweep.ini",
                                            "sweep.ini.tmp",
                                            "sweep.lock",
                                            "summary.csv",
                                            "summary.csv.tmp",
                                            "summary_mean.csv",
                                            "summary_mean.csv.tmp",
                                            "phase.png",
                                            "phase.png.tmp"};

const char *sweep_unsafe_name(const char *name) {
  if (name[0] == '\0')
    return "it is empty";
  if (strcmp(name, ".") == 0 || strcmp(name, "..") == 0)
    return "'.' and '..' name a directory that is not the job's own";
  for (const char *p = name; *p; p++) {
    const char c = *p;
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                      (c >= '0' && c <= '9') || c == '.' || c == '_' ||
                      c == '=' || c == '+' || c == '-';
    if (!safe)
      return "it holds a character other than letters, digits and . _ = + -";
  }
  for (size_t i = 0; i < sizeof sweep_entries / sizeof sweep_entries[0]; i++)
    if (strcmp(name, sweep_entries[i]) == 0)
      return "it is the name of one of the sweep's own files or folders";
  return NULL;
}

/* ------------------------------------------------------------ reading -- */

typedef struct spec_ctx {
  sweep_spec *s;
  FILE *f;
  drumca_error *err;
  drumca_status status;
  int lines_read;
  drumca_config scratch; /* the run parsers' target when checking a value */
  char **raw_runs;       /* each run's section name as inih reports it */
} spec_ctx;

static int fail(spec_ctx *c, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Records the first mistake, "FILE:LINE: what"; returns 0 for inih. */
static int fail(spec_ctx *c, int line, const char *fmt, ...) {
  if (c->status != DRUMCA_OK)
    return 0;
  char what[DRUMCA_ERROR_LEN];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(what, sizeof what, fmt, ap);
  va_end(ap);
  c->status =
      drumca_fail(c->err, DRUMCA_EINVAL, "%s:%d: %s", c->s->path, line, what);
  return 0;
}

static int out_of_memory(spec_ctx *c) {
  if (c->status == DRUMCA_OK)
    c->status = drumca_fail(c->err, DRUMCA_ENOMEM, "out of memory reading %s",
                            c->s->path);
  return 0;
}

/* A [section] line, seen by the line reader before inih parses it, so that
 * a [run NAME] with no keys (which inih never reports) still makes a job.
 * inih takes the text between '[' and the first ']' as the section. */
static void note_section(spec_ctx *c, const char *line) {
  const char *p = line;
  if (c->lines_read == 1 && strncmp(p, "\xEF\xBB\xBF", 3) == 0)
    p += 3; /* inih skips a UTF-8 byte order mark */
  const char *start = p + strspn(p, " \t");
  if (*start != '[')
    return;
  const int line_no = c->lines_read;
  if (start != p) {
    fail(c, line_no, "a [section] line must start in the first column");
    return;
  }
  const char *end = strchr(start, ']');
  if (end == NULL)
    return; /* inih reports the line */
  const size_t len = (size_t)(end - start - 1);
  char name[256];
  if (len >= sizeof name) {
    fail(c, line_no, "the section name is too long");
    return;
  }
  memcpy(name, start + 1, len);
  name[len] = '\0';
  if (strcmp(name, "sweep") == 0 || strcmp(name, "grid") == 0)
    return;
  if (strcmp(name, "run") == 0) {
    fail(c, line_no, "a [run NAME] section needs a NAME");
    return;
  }
  if (strncmp(name, "run ", 4) != 0) {
    fail(c, line_no,
         "unknown section [%s] (the sections are [sweep], [grid] and "
         "[run NAME])",
         name);
    return;
  }
  const char *label = name + 4 + strspn(name + 4, " \t");
  if (*label == '\0') {
    fail(c, line_no, "a [run NAME] section needs a NAME");
    return;
  }
  if (strlen(label) > SWEEP_RUN_NAME_MAX) {
    fail(c, line_no, "the run name '%s' is longer than %d characters", label,
         SWEEP_RUN_NAME_MAX);
    return;
  }
  sweep_spec *s = c->s;
  char clean[SWEEP_RUN_NAME_MAX + 1];
  snprintf(clean, sizeof clean, "%s", label);
  size_t cl = strlen(clean);
  while (cl > 0 && (clean[cl - 1] == ' ' || clean[cl - 1] == '\t'))
    clean[--cl] = '\0';
  sanitise(clean);
  for (size_t i = 0; i < s->nruns; i++)
    if (strcmp(s->runs[i].name, clean) == 0) {
      fail(c, line_no, "[run %s] is given twice (the first on line %d)", clean,
           s->runs[i].line);
      return;
    }
  /* The name is a directory under the sweep's: never '..' (a sweep's
   * cleanup would then reach the folder above) nor one of its own. */
  const char *unsafe = sweep_unsafe_name(clean);
  if (unsafe != NULL) {
    fail(c, line_no,
         "[run %s] cannot name a job directory: %s; name the "
         "run otherwise",
         clean, unsafe);
    return;
  }
  size_t nraw = s->nruns;
  char **raw = realloc(c->raw_runs, (nraw + 1) * sizeof *raw);
  if (raw == NULL) {
    out_of_memory(c);
    return;
  }
  c->raw_runs = raw;
  raw[nraw] = dup_str(name);
  sweep_run *runs = grown(s->runs, s->nruns, sizeof *runs);
  if (raw[nraw] == NULL || runs == NULL) {
    free(raw[nraw]);
    if (runs != NULL)
      s->runs = runs;
    out_of_memory(c);
    return;
  }
  s->runs = runs;
  sweep_run *r = &runs[s->nruns++];
  r->line = line_no;
  if ((r->name = dup_str(clean)) == NULL)
    out_of_memory(c);
}

/* inih's line reader: counts lines (inih does not tell its handler the
 * line), notes sections, and refuses a NUL byte or a line inih would cut. */
static char *read_line(char *str, int num, void *stream) {
  spec_ctx *c = stream;
  if (c->status != DRUMCA_OK)
    return NULL;
  int n = 0, ch = EOF;
  while (n < num - 1 && (ch = fgetc(c->f)) != EOF) {
    if (ch == '\0') {
      fail(c, c->lines_read + 1, "holds a NUL byte: not a text file");
      return NULL;
    }
    str[n++] = (char)ch;
    if (ch == '\n')
      break;
  }
  if (n == 0)
    return NULL;
  str[n] = '\0';
  c->lines_read++;
  if (str[n - 1] != '\n' && n == num - 1) {
    const int next = fgetc(c->f);
    if (next != EOF) {
      fail(c, c->lines_read,
           "the line is longer than %d characters (continue a [grid] list "
           "on an indented line)",
           num - 2);
      return NULL;
    }
  }
  note_section(c, str);
  return c->status == DRUMCA_OK ? str : NULL;
}

/* Why a key may not appear in a job's section, or NULL when it may. */
static const char *refused_key(const char *key) {
  if (strcmp(key, "config") == 0)
    return "a sweep spec cannot name a config file; put its settings in "
           "[sweep]";
  if (strcmp(key, "out") == 0)
    return "each job runs into OUT/<job name>; the sweep's out belongs in "
           "[sweep]";
  if (strcmp(key, "force") == 0 || strcmp(key, "progress") == 0)
    return "the sweep sets it for every job";
  /* Nothing would show it, and a job name that differs by it alone would
   * name the same run (run.json does not record it). */
  if (strcmp(key, "thermo") == 0)
    return "a sweep's jobs show no progress line";
  if (strcmp(key, "jobs") == 0)
    return "jobs belongs in [sweep]";
  return NULL;
}

/* The parameters of a default config with key set to value, as run.json
 * records them: two spellings of one setting value (0.1 and 0.10, 7 and
 * 07) give the same text, two different values different texts. NULL when
 * out of memory. */
static char *setting_text(const char *key, const char *value) {
  drumca_config cfg;
  drumca_config_init(&cfg);
  drumca_error e;
  char *text = drumca_config_set(&cfg, key, value, &e) == DRUMCA_OK
                   ? drumca_runinfo_parameters_text(&cfg)
                   : dup_str(value); /* checked already: not reached */
  drumca_config_free(&cfg);
  return text;
}

/* FNV-1a: the duplicate check compares texts only where these agree. */
static uint64_t text_hash(const char *s) {
  uint64_t h = 14695981039346656037u;
  for (; *s; s++)
    h = (h ^ (uint8_t)*s) * 1099511628211u;
  return h;
}

/* Whether value is the setting of one of axis a's values already listed;
 * *same is then that value's spelling. -1 when out of memory. */
static int same_setting(const sweep_axis *a, const char *value, uint64_t *hash,
                        const char **same) {
  char *text = setting_text(a->key, value);
  if (text == NULL)
    return -1;
  *hash = text_hash(text);
  int found = 0;
  for (size_t i = 0; i < a->n && found == 0; i++) {
    if (a->hash[i] != *hash)
      continue;
    char *other = setting_text(a->key, a->values[i]);
    if (other == NULL)
      found = -1;
    else if (strcmp(other, text) == 0) {
      found = 1;
      *same = a->values[i];
    }
    free(other);
  }
  free(text);
  return found;
}

/* A key that is no setting, and the setting it may have meant. */
static int unknown_setting(spec_ctx *c, int line, const char *key) {
  const char *names[80];
  size_t n = 0;
  const drumca_setting_info *s;
  for (; n < 80 && (s = drumca_config_setting(n)) != NULL; n++)
    names[n] = s->name;
  const char *near = drumca_suggest(key, names, n);
  if (near != NULL)
    return fail(c, line, "unknown setting '%s' (did you mean '%s'?)", key,
                near);
  return fail(c, line, "unknown setting '%s' (see 'drumca run --help')", key);
}

/* Checks one value with the run setting's own parser. */
static int check_value(spec_ctx *c, int line, const char *key,
                       const char *value) {
  if (!drumca_config_has_setting(key))
    return unknown_setting(c, line, key);
  drumca_error e;
  if (drumca_config_set(&c->scratch, key, value, &e) != DRUMCA_OK)
    return fail(c, line, "%s", e.msg);
  return 1;
}

/* Adds key = value to a section's list, refusing a repeated key and h0
 * with fill. */
static int add_setting(spec_ctx *c, sweep_setting **set, size_t *n, int line,
                       const char *key, const char *value) {
  for (size_t i = 0; i < *n; i++)
    if (same_choice((*set)[i].key, key))
      return strcmp((*set)[i].key, key) == 0
                 ? fail(c, line,
                        "%s is given twice in one section (first "
                        "on line %d)",
                        key, (*set)[i].line)
                 : fail(c, line,
                        "give h0 or fill, not both (%s is on line "
                        "%d)",
                        (*set)[i].key, (*set)[i].line);
  if (!check_value(c, line, key, value))
    return 0;
  sweep_setting *more = grown(*set, *n, sizeof *more);
  if (more == NULL)
    return out_of_memory(c);
  *set = more;
  sweep_setting *s = &more[(*n)++];
  s->line = line;
  s->key = dup_str(key);
  s->value = dup_str(value);
  return s->key != NULL && s->value != NULL ? 1 : out_of_memory(c);
}

static int on_sweep(spec_ctx *c, int line, const char *key, const char *value) {
  sweep_spec *s = c->s;
  if (strcmp(key, "out") == 0) {
    drumca_error e;
    if (sweep_spec_set_out(s, value, &e) != DRUMCA_OK)
      return fail(c, line, "%s", e.msg);
    return 1;
  }
  if (strcmp(key, "jobs") == 0) {
    long v = 0;
    drumca_error e;
    if (drumca_parse_integer("jobs", value, 1, SWEEP_MAX_CONCURRENT, &v, &e) !=
        DRUMCA_OK)
      return fail(c, line, "%s", e.msg);
    s->jobs = (int)v;
    return 1;
  }
  const char *why = refused_key(key);
  if (why != NULL)
    return fail(c, line, "%s: %s", key, why);
  return add_setting(c, &s->base, &s->nbase, line, key, value);
}

/* A [grid] key: the comma-separated values, each checked; a key given
 * again (an indented continuation line is one) adds to its list. */
static int on_grid(spec_ctx *c, int line, const char *key, const char *value) {
  sweep_spec *s = c->s;
  const char *why = refused_key(key);
  if (why == NULL && strcmp(key, "snapshot-at") == 0)
    why = "its value is itself a list; set it in [sweep] or [run NAME]";
  if (why != NULL)
    return fail(c, line, "%s: %s", key, why);
  if (!drumca_config_has_setting(key))
    return unknown_setting(c, line, key);
  sweep_axis *a = NULL;
  for (size_t i = 0; i < s->naxes; i++) {
    if (strcmp(s->axes[i].key, key) == 0)
      a = &s->axes[i];
    else if (same_choice(s->axes[i].key, key))
      return fail(c, line, "give h0 or fill, not both (%s is on line %d)",
                  s->axes[i].key, s->axes[i].line);
  }
  if (a == NULL) {
    sweep_axis *axes = grown(s->axes, s->naxes, sizeof *axes);
    if (axes == NULL)
      return out_of_memory(c);
    s->axes = axes;
    a = &axes[s->naxes++];
    a->line = line;
    if ((a->key = dup_str(key)) == NULL)
      return out_of_memory(c);
  }
  char *copy = dup_str(value);
  if (copy == NULL)
    return out_of_memory(c);
  int ok = 1;
  for (char *item = copy; ok;) {
    char *comma = strchr(item, ',');
    if (comma != NULL)
      *comma = '\0';
    item += strspn(item, " \t");
    size_t len = strlen(item);
    while (len > 0 && (item[len - 1] == ' ' || item[len - 1] == '\t'))
      item[--len] = '\0';
    if (len == 0) {
      ok = fail(c, line, "%s: an empty value in the list '%s'", key, value);
      break;
    }
    for (size_t i = 0; i < a->n && ok; i++)
      if (strcmp(a->values[i], item) == 0)
        ok = fail(c, line, "%s: the value %s is listed twice", key, item);
    if (ok)
      ok = check_value(c, line, key, item);
    /* Two spellings of one value would be two jobs with the same
     * parameters (and names that differ): one mistake, refused. */
    uint64_t hash = 0;
    const char *same = NULL;
    const int dup = ok ? same_setting(a, item, &hash, &same) : 0;
    if (dup < 0) {
      ok = out_of_memory(c);
      break;
    }
    if (dup > 0)
      ok = fail(c, line, "%s: %s and %s are the same value, listed twice", key,
                same, item);
    if (ok) {
      uint64_t *h = realloc(a->hash, (a->n + 1) * sizeof *h);
      if (h == NULL) {
        ok = out_of_memory(c);
        break;
      }
      a->hash = h;
      h[a->n] = hash;
      char **v = realloc(a->values, (a->n + 1) * sizeof *v);
      if (v == NULL || (v[a->n] = dup_str(item)) == NULL) {
        if (v != NULL)
          a->values = v;
        ok = out_of_memory(c);
        break;
      }
      a->values = v;
      a->n++;
    }
    if (comma == NULL)
      break;
    item = comma + 1;
  }
  free(copy);
  return ok;
}

static int on_pair(void *user, const char *section, const char *key,
                   const char *value) {
  spec_ctx *c = user;
  if (c->status != DRUMCA_OK)
    return 0;
  const int line = c->lines_read;
  if (strcmp(section, "sweep") == 0)
    return on_sweep(c, line, key, value);
  if (strcmp(section, "grid") == 0)
    return on_grid(c, line, key, value);
  for (size_t i = 0; i < c->s->nruns; i++)
    if (strcmp(section, c->raw_runs[i]) == 0) {
      const char *why = refused_key(key);
      if (why != NULL)
        return fail(c, line, "%s: %s", key, why);
      sweep_run *r = &c->s->runs[i];
      return add_setting(c, &r->set, &r->n, line, key, value);
    }
  if (section[0] == '\0')
    return fail(c, line,
                "'%s' comes before any section ([sweep], [grid] or "
                "[run NAME])",
                key);
  return fail(c, line, "unknown section [%s]", section);
}

/* --------------------------------------------------------------- jobs -- */

size_t sweep_max_settings(const sweep_spec *s) {
  size_t most = 0;
  for (size_t i = 0; i < s->nruns; i++)
    most = s->runs[i].n > most ? s->runs[i].n : most;
  return s->nbase + most + s->naxes;
}

/* Puts key = value last in the list, replacing the same key (or the other
 * of h0 and fill). */
static void put(const char **keys, const char **values, size_t *n,
                const char *key, const char *value) {
  size_t k = 0;
  for (size_t i = 0; i < *n; i++)
    if (!same_choice(keys[i], key)) {
      keys[k] = keys[i];
      values[k++] = values[i];
    }
  keys[k] = key;
  values[k++] = value;
  *n = k;
}

size_t sweep_job_settings(const sweep_spec *s, const sweep_job *j,
                          const char **keys, const char **values) {
  size_t n = 0;
  for (size_t i = 0; i < s->nbase; i++)
    put(keys, values, &n, s->base[i].key, s->base[i].value);
  if (j->run >= 0) {
    const sweep_run *r = &s->runs[j->run];
    for (size_t i = 0; i < r->n; i++)
      put(keys, values, &n, r->set[i].key, r->set[i].value);
  }
  for (size_t a = 0; a < s->naxes; a++)
    put(keys, values, &n, s->axes[a].key, s->axes[a].values[j->pick[a]]);
  for (size_t i = 0; i < n; i++)
    if (strcmp(keys[i], "preset") == 0) {
      const char *v = values[i];
      memmove(keys + 1, keys, i * sizeof *keys);
      memmove(values + 1, values, i * sizeof *values);
      keys[0] = "preset";
      values[0] = v;
      break;
    }
  return n;
}

drumca_status sweep_job_config(const sweep_spec *s, const sweep_job *j,
                               drumca_config *cfg, drumca_error *err) {
  drumca_config_init(cfg);
  const size_t most = sweep_max_settings(s);
  const char **keys = malloc((most + 1) * sizeof *keys);
  const char **values = malloc((most + 1) * sizeof *values);
  drumca_status st = DRUMCA_OK;
  if (keys == NULL || values == NULL)
    st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  const size_t n = st == DRUMCA_OK ? sweep_job_settings(s, j, keys, values) : 0;
  drumca_error e;
  for (size_t i = 0; i < n && st == DRUMCA_OK; i++)
    if ((st = drumca_config_set(cfg, keys[i], values[i], &e)) != DRUMCA_OK)
      st = drumca_fail(err, st, "%s: job '%s': %s", s->path, j->name, e.msg);
  free(keys);
  free(values);
  char out[DRUMCA_PATH_MAX + SWEEP_NAME_MAX + 2];
  snprintf(out, sizeof out, "%s/%s", s->out, j->name);
  if (st == DRUMCA_OK &&
      (st = drumca_config_set(cfg, "out", out, &e)) != DRUMCA_OK)
    st = drumca_fail(err, st, "%s: job '%s': %s", s->path, j->name, e.msg);
  if (st == DRUMCA_OK && (st = drumca_config_validate(cfg, &e)) != DRUMCA_OK)
    st = drumca_fail(err, st, "%s: job '%s': %s", s->path, j->name, e.msg);
  return st;
}

drumca_status sweep_spec_set_out(sweep_spec *s, const char *out,
                                 drumca_error *err) {
  drumca_config scratch;
  drumca_config_init(&scratch);
  drumca_error e;
  /* A job's directory adds "/<name>" to out, and must still be a valid
   * --out. */
  drumca_status st = drumca_config_set(&scratch, "out", out, &e);
  drumca_config_free(&scratch);
  if (st != DRUMCA_OK)
    return drumca_fail(err, st, "%s", e.msg);
  if (strlen(out) + 1 + SWEEP_NAME_MAX >= sizeof scratch.out_dir - 64)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "out: the directory name is too long for the job "
                       "directories under it");
  snprintf(s->out, sizeof s->out, "%s", out);
  return DRUMCA_OK;
}

/* Appends "_key=value" (without the '_' when at the start) to buf. */
static void name_part(char *buf, size_t size, const char *key,
                      const char *value) {
  char part[SWEEP_NAME_MAX * 2];
  snprintf(part, sizeof part, "%s", value);
  sanitise(part);
  const size_t len = strlen(buf);
  snprintf(buf + len, size - len, "%s%s=%s", len > 0 ? "_" : "", key, part);
}

/* The job's directory name, and its group and figure names: the name
 * without the parts of the axes skip_a .. skip_c (-1: none). */
static void job_name(const sweep_spec *s, const sweep_job *j, long skip_a,
                     long skip_b, long skip_c, char *buf, size_t size) {
  buf[0] = '\0';
  if (j->run >= 0)
    snprintf(buf, size, "%s", s->runs[j->run].name);
  for (size_t a = 0; a < s->naxes; a++)
    if ((long)a != skip_a && (long)a != skip_b && (long)a != skip_c)
      name_part(buf, size, s->axes[a].key, s->axes[a].values[j->pick[a]]);
}

static int compare_names(const void *a, const void *b) {
  const sweep_job *x = *(const sweep_job *const *)a;
  const sweep_job *y = *(const sweep_job *const *)b;
  return strcmp(x->name, y->name);
}

static drumca_status build_jobs(sweep_spec *s, drumca_error *err) {
  size_t n = s->nruns > 0 ? s->nruns : 1;
  for (size_t a = 0; a < s->naxes; a++) {
    if (s->axes[a].n > SWEEP_MAX_JOBS / n)
      return drumca_fail(err, DRUMCA_EINVAL,
                         "%s: more than %d jobs; split the sweep", s->path,
                         SWEEP_MAX_JOBS);
    n *= s->axes[a].n;
  }
  s->job = calloc(n, sizeof *s->job);
  if (s->job == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  s->njobs = n;
  for (size_t a = 0; a < s->naxes; a++) {
    const char *k = s->axes[a].key;
    if (strcmp(k, "fab") == 0)
      s->axis_fab = (long)a;
    else if (strcmp(k, "fbb") == 0)
      s->axis_fbb = (long)a;
    else if (strcmp(k, "seed") == 0)
      s->axis_seed = (long)a;
  }
  char buf[SWEEP_NAME_MAX * 4];
  for (size_t i = 0; i < n; i++) {
    sweep_job *j = &s->job[i];
    /* The runs outermost, then the axes in the file's order, the last one
     * fastest: the nested loops a reader of the file would write. */
    size_t rest = i;
    j->pick = calloc(s->naxes + 1, sizeof *j->pick);
    if (j->pick == NULL)
      return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
    for (size_t a = s->naxes; a-- > 0;) {
      j->pick[a] = rest % s->axes[a].n;
      rest /= s->axes[a].n;
    }
    j->run = s->nruns > 0 ? (long)rest : -1;
    job_name(s, j, -1, -1, -1, buf, sizeof buf);
    if (strlen(buf) > SWEEP_NAME_MAX)
      return drumca_fail(err, DRUMCA_EINVAL,
                         "%s: the job name '%.60s...' is longer than %d "
                         "characters; use shorter values or run names",
                         s->path, buf, SWEEP_NAME_MAX);
    /* Each part is safe already (sanitise, the run name's check); the
     * whole name is checked again, as the one rule for a job directory. */
    const char *unsafe = sweep_unsafe_name(buf);
    if (unsafe != NULL)
      return drumca_fail(err, DRUMCA_EINVAL,
                         "%s:%d: the job name '%s' cannot name a job "
                         "directory: %s",
                         s->path,
                         j->run >= 0 ? s->runs[j->run].line : s->axes[0].line,
                         buf, unsafe);
    if ((j->name = dup_str(buf)) == NULL)
      return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
    job_name(s, j, s->axis_seed, -1, -1, buf, sizeof buf);
    j->group = dup_str(buf[0] != '\0' ? buf : "all");
    job_name(s, j, s->axis_seed, s->axis_fab, s->axis_fbb, buf, sizeof buf);
    j->figure = dup_str(buf);
    if (j->group == NULL || j->figure == NULL)
      return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  }
  /* Distinct values can sanitise to one name ("a b" and "a-b"). */
  const sweep_job **sorted = malloc(n * sizeof *sorted);
  if (sorted == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  for (size_t i = 0; i < n; i++)
    sorted[i] = &s->job[i];
  qsort(sorted, n, sizeof *sorted, compare_names);
  drumca_status st = DRUMCA_OK;
  for (size_t i = 1; i < n && st == DRUMCA_OK; i++)
    if (strcmp(sorted[i]->name, sorted[i - 1]->name) == 0)
      st = drumca_fail(err, DRUMCA_EINVAL,
                       "%s: two jobs would share the directory '%s'; make "
                       "the values differ in letters, digits or . + -",
                       s->path, sorted[i]->name);
  free(sorted);
  return st;
}

/* ---------------------------------------------------------------- load -- */

drumca_status sweep_spec_load(const char *path, sweep_spec *s,
                              drumca_error *err) {
  memset(s, 0, sizeof *s);
  s->axis_fab = s->axis_fbb = s->axis_seed = -1;
  snprintf(s->out, sizeof s->out, "%s", "drumca-sweep");
  if ((s->path = dup_str(path)) == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  FILE *f = NULL;
  const drumca_status opened = drumca_open_regular(path, "sweep spec", &f, err);
  if (opened != DRUMCA_OK)
    return opened;
  spec_ctx c;
  memset(&c, 0, sizeof c);
  c.s = s;
  c.f = f;
  c.err = err;
  c.status = DRUMCA_OK;
  drumca_config_init(&c.scratch);
  errno = 0;
  const int rc = ini_parse_stream(read_line, &c, on_pair, &c);
  const bool read_error = ferror(f) != 0;
  const int read_errno = errno;
  fclose(f);
  drumca_config_free(&c.scratch);
  for (size_t i = 0; i < s->nruns; i++)
    free(c.raw_runs[i]);
  free(c.raw_runs);
  /* A read error ends the lines as EOF would; it must not pass for the end
   * of the spec. */
  if (c.status == DRUMCA_OK && read_error)
    return drumca_fail(err, DRUMCA_EIO, "cannot read sweep spec '%s': %s", path,
                       strerror(read_errno != 0 ? read_errno : EIO));
  if (c.status != DRUMCA_OK)
    return c.status;
  if (rc == -2)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory reading '%s'", path);
  if (rc != 0)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "%s:%d: not a 'name = value' line or [section]", path,
                       rc);
  if (s->naxes == 0 && s->nruns == 0)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "%s: nothing to sweep: no [grid] key and no [run NAME] "
                       "section",
                       path);
  drumca_status st = build_jobs(s, err);
  for (size_t i = 0; i < s->njobs && st == DRUMCA_OK; i++) {
    drumca_config cfg;
    st = sweep_job_config(s, &s->job[i], &cfg, err);
    s->job[i].fab = cfg.model.fab;
    s->job[i].fbb = cfg.model.fbb;
    s->job[i].seed = cfg.model.seed;
    drumca_config_free(&cfg);
  }
  return st;
}

static void free_settings(sweep_setting *set, size_t n) {
  for (size_t i = 0; i < n; i++) {
    free(set[i].key);
    free(set[i].value);
  }
  free(set);
}

void sweep_spec_free(sweep_spec *s) {
  free(s->path);
  free_settings(s->base, s->nbase);
  for (size_t a = 0; a < s->naxes; a++) {
    free(s->axes[a].key);
    for (size_t i = 0; i < s->axes[a].n; i++)
      free(s->axes[a].values[i]);
    free(s->axes[a].values);
    free(s->axes[a].hash);
  }
  free(s->axes);
  for (size_t r = 0; r < s->nruns; r++) {
    free(s->runs[r].name);
    free_settings(s->runs[r].set, s->runs[r].n);
  }
  free(s->runs);
  for (size_t i = 0; i < s->njobs; i++) {
    free(s->job[i].name);
    free(s->job[i].group);
    free(s->job[i].figure);
    free(s->job[i].pick);
  }
  free(s->job);
  memset(s, 0, sizeof *s);
}
