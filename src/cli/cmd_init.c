/*
 * cmd_init.c: `drumca init`: writes a generated initial state (init.h) as
 * an .npy for `drumca run --init` (docs/init.md).
 *
 * Invariant: every check (the flags, the drum, the kind's parameters, the
 * out file's place) comes before the one write, which goes through the
 * npy writer (a temporary file renamed into place, never through a link);
 * a file already at --out is kept unless --force; mistakes end in one
 * "drumca: error:" line and exit code 2.
 */
#define _POSIX_C_SOURCE 200809L
#include <inttypes.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "drumca/config.h"
#include "drumca/init.h"
#include "drumca/npy.h"
#include "io/out_file.h"

/* The settings of the drum that `drumca init` takes, as `drumca run` does. */
static const char *const drum_settings[] = {"preset", "nx",   "ny",     "nz",
                                            "h0",     "fill", "lambda", "seed"};
#define N_DRUM (sizeof drum_settings / sizeof drum_settings[0])

static void init_usage(FILE *out) {
  fputs("usage: drumca init --kind sine|bands|core --out FILE.npy [options]\n"
        "\n"
        "Writes an initial state for 'drumca run --init FILE.npy': a uint8\n"
        "array of shape (nx, ny, nz) with every column h0 grains high (codes\n"
        "0 empty, 1 A, 2 B), the same bytes for the same options\n"
        "(docs/init.md). Give the run the same --nx --ny --nz.\n"
        "\n"
        "kinds:\n"
        "  sine    a mixture whose B fraction in slice y is\n"
        "          (1 - lambda) + A cos(2 pi M y / ny), at random places\n"
        "  bands   bands of period 2 W along the axis: the first\n"
        "          round(2 W (1 - lambda)) slices of each B, the rest A\n"
        "  core    a B core under an A shell in every slice, as many B\n"
        "          grains as sine puts there (a cylinder when A = 0)\n"
        "\n"
        "options:\n"
        "  --kind K             sine, bands or core\n"
        "  --m M                sine, core: the wavenumber index, k = 2 pi "
        "M/ny\n"
        "                       (default 0)\n"
        "  --amplitude A        sine, core: in [0, min(lambda, 1 - lambda)]\n"
        "                       (default 0)\n"
        "  --band-width W       bands: slices in a band (default 10)\n"
        "  --out FILE           the .npy to write\n"
        "  --force              replace FILE when it exists\n"
        "  --config FILE        read the drum's settings from a run's INI "
        "file\n"
        "  --nx, --ny, --nz, --h0 | --fill, --lambda, --seed, --preset\n"
        "                       the drum, as for drumca run (its defaults)\n"
        "  --help               show this help\n"
        "\n"
        "exit codes: 0 done, 1 I/O failure, 2 bad usage or input\n",
        out);
}

static bool is_drum_setting(const char *name) {
  for (size_t i = 0; i < N_DRUM; i++)
    if (strcmp(name, drum_settings[i]) == 0)
      return true;
  return false;
}

/* What the flags ask for. */
typedef struct init_args {
  drumca_init_spec spec;
  bool kind_given;
  const char *out;
  bool force;
} init_args;

/* Every option, without its dashes (for "did you mean"), and with them
 * (for the note of one given twice), in the same order. */
static const char *const option_names[] = {
    "kind",   "m",    "amplitude", "band-width", "out", "force",
    "config", "help", "preset",    "nx",         "ny",  "nz",
    "h0",     "fill", "lambda",    "seed"};
static const char *const option_flags[] = {
    "--kind",   "--m",    "--amplitude", "--band-width", "--out", "--force",
    "--config", "--help", "--preset",    "--nx",         "--ny",  "--nz",
    "--h0",     "--fill", "--lambda",    "--seed"};
#define N_OPTIONS (sizeof option_names / sizeof option_names[0])

static int option_index(const char *name) {
  for (size_t k = 0; k < N_OPTIONS; k++)
    if (strcmp(name, option_names[k]) == 0)
      return (int)k;
  return -1;
}

/* One option of ours (not a drum setting): -1 to go on, or the exit code.
 */
static int own_option(init_args *a, const char *name, const char *value) {
  drumca_error err;
  long v = 0;
  double x = 0;
  if (strcmp(name, "kind") == 0) {
    if (drumca_init_kind_parse(value, &a->spec.kind, &err) != DRUMCA_OK) {
      cli_error("--%s", err.msg);
      return CLI_EXIT_USAGE;
    }
    a->kind_given = true;
  } else if (strcmp(name, "m") == 0) {
    if (drumca_parse_integer("--m", value, 0, INT_MAX, &v, &err) != DRUMCA_OK) {
      cli_error("%s", err.msg);
      return CLI_EXIT_USAGE;
    }
    a->spec.m = (int)v;
  } else if (strcmp(name, "band-width") == 0) {
    if (drumca_parse_integer("--band-width", value, 1, INT_MAX, &v, &err) !=
        DRUMCA_OK) {
      cli_error("%s", err.msg);
      return CLI_EXIT_USAGE;
    }
    a->spec.band_width = (int)v;
  } else if (strcmp(name, "amplitude") == 0) {
    if (drumca_parse_real("--amplitude", value, 0.0, 1.0, &x, &err) !=
        DRUMCA_OK) {
      cli_error("%s", err.msg);
      return CLI_EXIT_USAGE;
    }
    a->spec.a = x;
  } else if (strcmp(name, "out") == 0) {
    if (value[0] == '\0') {
      cli_error("--out: the file name is empty");
      return CLI_EXIT_USAGE;
    }
    a->out = value;
  }
  return -1;
}

/* The flags into cfg (the drum) and a; --config first, so that a flag
 * overrides the file, and --preset before the single settings, as for
 * drumca run. Returns -1 to go on, or the exit code. */
static int parse_args(int argc, char **argv, drumca_config *cfg, init_args *a) {
  cli_seen seen = {0};
  for (int pass = 0; pass < 3; pass++)
    for (int i = 1; i < argc;) {
      const char *arg = argv[i];
      if (strncmp(arg, "--", 2) != 0) {
        cli_error("unexpected argument '%s' (see 'drumca init --help')", arg);
        return CLI_EXIT_USAGE;
      }
      char name[32];
      const char *eq = strchr(arg + 2, '=');
      const size_t len = eq ? (size_t)(eq - arg - 2) : strlen(arg + 2);
      snprintf(name, sizeof name, "%.*s", (int)(len < 31 ? len : 31), arg + 2);
      const int k = len < sizeof name ? option_index(name) : -1;
      if (k < 0) {
        cli_unknown_option("init", arg, option_names, N_OPTIONS);
        return CLI_EXIT_USAGE;
      }
      if (strcmp(name, "help") == 0) {
        init_usage(stdout);
        return CLI_EXIT_OK;
      }
      const bool is_switch = strcmp(name, "force") == 0;
      const char *value = eq != NULL ? eq + 1 : is_switch ? "on" : NULL;
      const int next = eq != NULL || is_switch ? i + 1 : i + 2;
      if (value == NULL) {
        if (i + 1 >= argc) {
          cli_error("option '--%s' needs a value", name);
          return CLI_EXIT_USAGE;
        }
        value = argv[i + 1];
      }
      int code = -1;
      drumca_error err;
      const bool config = strcmp(name, "config") == 0;
      const bool preset = strcmp(name, "preset") == 0;
      if (pass == 0 && !cli_once(&seen, option_flags[k]))
        return CLI_EXIT_USAGE;
      if (pass == 0 && config) {
        if (drumca_config_load_ini(cfg, value, &err) != DRUMCA_OK) {
          cli_error("%s", err.msg);
          return CLI_EXIT_USAGE;
        }
      } else if ((pass == 1 && preset) ||
                 (pass == 2 && !preset && is_drum_setting(name))) {
        if (drumca_config_set(cfg, name, value, &err) != DRUMCA_OK) {
          cli_error("--%s", err.msg);
          return CLI_EXIT_USAGE;
        }
      } else if (pass == 2 && is_switch) {
        a->force = true;
      } else if (pass == 2 && !config && !preset) {
        code = own_option(a, name, value);
      }
      if (code >= 0)
        return code;
      i = next;
    }
  return -1;
}

/* Where the state goes: a regular file or nothing (never through a link),
 * an existing file only with --force. */
static int check_out(const init_args *a) {
  drumca_error err;
  if (drumca_out_check(a->out, &err) != DRUMCA_OK) {
    cli_error("--out %s", err.msg);
    return CLI_EXIT_USAGE;
  }
  struct stat sb;
  if (!a->force && lstat(a->out, &sb) == 0) {
    cli_error("--out '%s' exists; add --force to replace it", a->out);
    return CLI_EXIT_USAGE;
  }
  return -1;
}

int cli_init(int argc, char **argv) {
  drumca_config cfg;
  drumca_config_init(&cfg);
  init_args a = {{DRUMCA_INIT_SINE, 0, 0.0, 10}, false, NULL, false};
  int code = parse_args(argc, argv, &cfg, &a);
  if (code < 0 && (!a.kind_given || a.out == NULL)) {
    cli_error("drumca init needs --kind (sine, bands or core) and --out "
              "FILE.npy (see 'drumca init --help')");
    code = CLI_EXIT_USAGE;
  }
  const drumca_params p = cfg.model;
  drumca_config_free(&cfg);
  if (code < 0)
    code = check_out(&a);
  if (code >= 0)
    return code;
  const size_t cells = (size_t)p.nx * (size_t)p.ny * (size_t)p.nz;
  drumca_error err;
  drumca_status st = drumca_params_validate(&p, &err);
  uint8_t *sigma = st == DRUMCA_OK ? malloc(cells > 0 ? cells : 1) : NULL;
  if (st == DRUMCA_OK && sigma == NULL)
    st = drumca_fail(&err, DRUMCA_ENOMEM, "out of memory for %zu cells", cells);
  if (st == DRUMCA_OK)
    st = drumca_init_make(&p, &a.spec, sigma, &err);
  const size_t shape[3] = {(size_t)p.nx, (size_t)p.ny, (size_t)p.nz};
  if (st == DRUMCA_OK)
    st = drumca_npy_write(a.out, DRUMCA_NPY_U8, sigma, shape, 3, &err);
  if (st != DRUMCA_OK) {
    free(sigma);
    cli_error("%s", err.msg);
    return cli_exit_code(st);
  }
  /* The checksum run.json will record: the header's bytes, then the data. */
  char header[DRUMCA_NPY_HEADER_MAX];
  const size_t hlen =
      drumca_npy_header(header, sizeof header, DRUMCA_NPY_U8, shape, 3);
  const uint64_t sum = drumca_fnv1a64(
      sigma, cells, drumca_fnv1a64(header, hlen, DRUMCA_FNV1A64_INIT));
  uint64_t b = 0;
  for (size_t i = 0; i < cells; i++)
    b += sigma[i] == 2;
  free(sigma);
  printf("drumca: wrote %s: %s, %d x %d x %d, h0 = %d, %" PRIu64
         " B grains of %zu; init-checksum %016" PRIx64 "\n",
         a.out, drumca_init_kind_name(a.spec.kind), p.nx, p.ny, p.nz,
         drumca_params_h0(&p), b,
         (size_t)p.nx * (size_t)p.ny * (size_t)drumca_params_h0(&p), sum);
  return CLI_EXIT_OK;
}
