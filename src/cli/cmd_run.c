/*
 * cmd_run.c: `drumca run`: settings from --config and flags, the time loop,
 * and every output file of a run (README.md "Outputs").
 *
 * Invariant: a flag overrides the config file, whatever their order; every
 * user mistake ends in one "drumca: error:" line and exit code 2 before any
 * file is written.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <omp.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "drumca/averages.h"
#include "drumca/config.h"
#include "drumca/npy.h"
#include "drumca/observe.h"
#include "drumca/runinfo.h"
#include "drumca/sim.h"
#include "drumca/timeseries.h"
#include "drumca/vti.h"

/* ------------------------------------------------------------ arguments -- */

static void run_usage(FILE *out) {
  fputs("usage: drumca run [--config FILE] [options]\n"
        "\n"
        "Runs the automaton from a homogeneous mixture and writes run.json,\n"
        "timeseries.csv, rho_y.npy, profile_h.csv and snapshots into --out.\n"
        "Every option can also be a 'name = value' line of the --config file;\n"
        "a flag overrides the file. With no options: a short demonstration\n"
        "with the paper's parameters.\n"
        "\n"
        "options:\n"
        "  --config FILE        read settings from an INI file\n",
        out);
  const drumca_setting_info *s;
  for (size_t i = 0; (s = drumca_config_setting(i)) != NULL; i++) {
    char left[64];
    snprintf(left, sizeof left, "--%s%s%s", s->name, s->arg ? " " : "",
             s->arg ? s->arg : "");
    fprintf(out, "  %-20s %s\n", left, s->help);
  }
  fputs("  --help               show this help\n"
        "\n"
        "exit codes: 0 done, 1 I/O or memory failure, 2 bad usage or input,\n"
        "3 the rotation overflowed nz (raise --nz or lower --fill)\n",
        out);
}

/* Splits "--name=value" or "--name value"; returns the index of the next
 * argument, or -1 after printing an error. */
static int next_flag(int argc, char **argv, int i, char *name, size_t size,
                     const char **value) {
  const char *arg = argv[i];
  if (strncmp(arg, "--", 2) != 0 || arg[2] == '\0') {
    cli_error("unexpected argument '%s' (options start with --; see "
              "'drumca run --help')",
              arg);
    return -1;
  }
  const char *eq = strchr(arg + 2, '=');
  const size_t len = eq ? (size_t)(eq - (arg + 2)) : strlen(arg + 2);
  if (len >= size) {
    cli_error("unknown option '%.40s...'", arg);
    return -1;
  }
  memcpy(name, arg + 2, len);
  name[len] = '\0';
  if (eq != NULL) {
    *value = eq + 1;
    return i + 1;
  }
  if (drumca_config_is_switch(name)) {
    *value = "on";
    return i + 1;
  }
  if (strcmp(name, "help") == 0) {
    *value = NULL;
    return i + 1;
  }
  if (i + 1 >= argc) {
    cli_error("option '--%s' needs a value", name);
    return -1;
  }
  *value = argv[i + 1];
  return i + 2;
}

/* Fills cfg from argv. Returns -1 to go on, or the exit code to stop with. */
static int parse_args(int argc, char **argv, drumca_config *cfg) {
  char name[64];
  const char *value = NULL;
  /* First pass: --help and --config, so that flags override the file. */
  for (int i = 1; i < argc;) {
    const int next = next_flag(argc, argv, i, name, sizeof name, &value);
    if (next < 0)
      return CLI_EXIT_USAGE;
    if (strcmp(name, "help") == 0) {
      run_usage(stdout);
      return CLI_EXIT_OK;
    }
    if (strcmp(name, "config") == 0) {
      drumca_error err;
      if (drumca_config_load_ini(cfg, value, &err) != DRUMCA_OK) {
        cli_error("%s", err.msg);
        return CLI_EXIT_USAGE;
      }
    }
    i = next;
  }
  bool h0_flag = false, fill_flag = false;
  for (int i = 1; i < argc;) {
    const int next = next_flag(argc, argv, i, name, sizeof name, &value);
    if (strcmp(name, "config") != 0) {
      drumca_error err;
      if (drumca_config_set(cfg, name, value, &err) != DRUMCA_OK) {
        if (strncmp(err.msg, "unknown setting", 15) == 0)
          cli_error("unknown option '--%s' (see 'drumca run --help')", name);
        else
          cli_error("--%s", err.msg);
        return CLI_EXIT_USAGE;
      }
      h0_flag |= strcmp(name, "h0") == 0;
      fill_flag |= strcmp(name, "fill") == 0;
    }
    i = next;
  }
  if (h0_flag && fill_flag) {
    cli_error("give --h0 or --fill, not both");
    return CLI_EXIT_USAGE;
  }
  drumca_error err;
  if (drumca_config_validate(cfg, &err) != DRUMCA_OK) {
    cli_error("%s", err.msg);
    return CLI_EXIT_USAGE;
  }
  return -1;
}

/* ------------------------------------------------------------ directory -- */

static int make_dirs(const char *path) {
  char buf[DRUMCA_PATH_MAX];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *p = buf + 1; *p; p++) {
    if (*p != '/')
      continue;
    *p = '\0';
    if (mkdir(buf, 0777) != 0 && errno != EEXIST)
      return -1;
    *p = '/';
  }
  if (mkdir(buf, 0777) != 0 && errno != EEXIST)
    return -1;
  return 0;
}

/* Creates cfg->out_dir, refusing a non-empty one without --force. */
static int prepare_out_dir(const drumca_config *cfg) {
  const char *dir = cfg->out_dir;
  struct stat st;
  if (stat(dir, &st) == 0) {
    if (!S_ISDIR(st.st_mode)) {
      cli_error("--out '%s' exists and is not a directory", dir);
      return CLI_EXIT_USAGE;
    }
    DIR *d = opendir(dir);
    if (d == NULL) {
      cli_error("cannot open --out '%s': %s", dir, strerror(errno));
      return CLI_EXIT_USAGE;
    }
    bool empty = true;
    for (struct dirent *e; (e = readdir(d)) != NULL;)
      if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
        empty = false;
    closedir(d);
    if (!empty && !cfg->force) {
      cli_error("--out '%s' is not empty; choose another directory or add "
                "--force to write into it",
                dir);
      return CLI_EXIT_USAGE;
    }
  } else if (make_dirs(dir) != 0) {
    cli_error("cannot create --out '%s': %s", dir, strerror(errno));
    return CLI_EXIT_FAILURE;
  }
  if (access(dir, W_OK) != 0) {
    cli_error("cannot write into --out '%s': %s", dir, strerror(errno));
    return CLI_EXIT_FAILURE;
  }
  return -1;
}

/* ------------------------------------------------------------ the run -- */

typedef struct run_state {
  const drumca_config *cfg;
  drumca_sim *sim;
  drumca_observer *obs;
  drumca_averages *avg;
  drumca_timeseries ts;
  drumca_npy_stream *rho;
  uint64_t accepted_at_last_sample;
  size_t next_snapshot;
  drumca_runinfo info;
  char path[DRUMCA_PATH_MAX + 64];
} run_state;

static const char *out_path(run_state *rs, const char *name) {
  snprintf(rs->path, sizeof rs->path, "%s/%s", rs->cfg->out_dir, name);
  return rs->path;
}

static drumca_status take_sample(run_state *rs, drumca_error *err) {
  drumca_sample s;
  drumca_observe(rs->obs, rs->sim->lat, &s);
  s.t = rs->sim->t;
  s.accepted = rs->sim->accepted - rs->accepted_at_last_sample;
  rs->accepted_at_last_sample = rs->sim->accepted;
  drumca_status st = DRUMCA_OK;
  if (rs->sim->t >= drumca_config_average_from(rs->cfg)) {
    drumca_observer_add_profile(rs->obs, rs->sim->lat);
    st = drumca_averages_add(rs->avg, rs->sim->lat, err);
  }
  if (st == DRUMCA_OK)
    st = drumca_timeseries_append(&rs->ts, &s, err);
  if (st == DRUMCA_OK)
    st = drumca_npy_stream_append(rs->rho, drumca_observer_rho_y(rs->obs), err);
  return st;
}

static drumca_status write_snapshot(run_state *rs, drumca_error *err) {
  const drumca_lattice *lat = rs->sim->lat;
  char name[64];
  snprintf(name, sizeof name, "sigma_%ld.npy", rs->sim->t);
  const size_t shape[3] = {(size_t)lat->nx, (size_t)lat->ny, (size_t)lat->nz};
  drumca_status st = drumca_npy_write(out_path(rs, name), DRUMCA_NPY_U8,
                                      lat->sigma, shape, 3, err);
  if (st != DRUMCA_OK)
    return st;
  snprintf(name, sizeof name, "sigma_%ld.vti", rs->sim->t);
  return drumca_vti_write(out_path(rs, name), lat, err);
}

/* Samples and snapshots due at the current step. */
static drumca_status observe_step(run_state *rs, bool last, drumca_error *err) {
  const long t = rs->sim->t;
  drumca_status st = DRUMCA_OK;
  if (t % rs->cfg->sample_every == 0 || last)
    st = take_sample(rs, err);
  while (st == DRUMCA_OK && rs->next_snapshot < rs->cfg->n_snapshots &&
         rs->cfg->snapshot_at[rs->next_snapshot] <= t) {
    if (rs->cfg->snapshot_at[rs->next_snapshot] == t)
      st = write_snapshot(rs, err);
    rs->next_snapshot++;
  }
  return st;
}

static drumca_status write_runinfo(run_state *rs, double started,
                                   drumca_error *err) {
  rs->info.steps_done = rs->sim->t;
  rs->info.attempts = rs->sim->attempts;
  rs->info.accepted = rs->sim->accepted;
  rs->info.wall_seconds = cli_now() - started;
  drumca_observer_profile(rs->obs, &rs->info.profile_samples);
  return drumca_runinfo_write(out_path(rs, "run.json"), rs->cfg, &rs->info,
                              err);
}

/* Writes the time-averaged maps (rho_xy, h_xy, grad_h) and the mean slide
 * fluxes per step (flux_a, flux_b) as float64 .npy; NaN where nothing was
 * averaged. */
static drumca_status write_averages(run_state *rs, drumca_error *err) {
  const size_t nx = (size_t)rs->cfg->model.nx, ny = (size_t)rs->cfg->model.ny;
  const size_t cols = nx * ny;
  double *buf = malloc(4 * cols * sizeof *buf);
  if (buf == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory writing averages");
  const size_t map[2] = {nx, ny}, field[3] = {2, nx, ny};
  drumca_averages_rho(rs->avg, buf);
  drumca_status st = drumca_npy_write(out_path(rs, "rho_xy.npy"), DRUMCA_NPY_F64,
                                      buf, map, 2, err);
  if (st == DRUMCA_OK) {
    drumca_averages_h(rs->avg, buf);
    st = drumca_npy_write(out_path(rs, "h_xy.npy"), DRUMCA_NPY_F64, buf, map, 2,
                          err);
  }
  if (st == DRUMCA_OK) {
    drumca_averages_grad(rs->avg, buf);
    st = drumca_npy_write(out_path(rs, "grad_h.npy"), DRUMCA_NPY_F64, buf,
                          field, 3, err);
  }
  const drumca_sim *sim = rs->sim;
  for (size_t i = 0; i < 4 * cols; i++)
    buf[i] = sim->flux != NULL && sim->flux_steps > 0
                 ? (double)sim->flux[i] / (double)sim->flux_steps
                 : NAN;
  if (st == DRUMCA_OK)
    st = drumca_npy_write(out_path(rs, "flux_a.npy"), DRUMCA_NPY_F64, buf,
                          field, 3, err);
  if (st == DRUMCA_OK)
    st = drumca_npy_write(out_path(rs, "flux_b.npy"), DRUMCA_NPY_F64,
                          buf + 2 * cols, field, 3, err);
  free(buf);
  return st;
}

/* Runs the time loop; returns the library status that ended it. */
static drumca_status run_loop(run_state *rs, drumca_error *err) {
  const drumca_config *cfg = rs->cfg;
  cli_progress progress;
  const bool show = cfg->progress == DRUMCA_PROGRESS_ON ||
                    (cfg->progress == DRUMCA_PROGRESS_AUTO && isatty(2));
  cli_progress_start(&progress, show, cfg->steps);
  drumca_status st = observe_step(rs, cfg->steps == 0, err);
  while (st == DRUMCA_OK && rs->sim->t < cfg->steps) {
    /* The fluxes average the steps after average-from, as the maps average
     * the samples from it on. */
    if (rs->sim->t >= drumca_config_average_from(cfg))
      st = drumca_sim_enable_flux(rs->sim, err);
    if (st == DRUMCA_OK)
      st = drumca_sim_step(rs->sim, err);
    if (st == DRUMCA_OK)
      st = observe_step(rs, rs->sim->t == cfg->steps, err);
    cli_progress_update(&progress, rs->sim->t);
  }
  cli_progress_finish(&progress, rs->sim->t);
  return st;
}

int cli_run(int argc, char **argv) {
  drumca_config cfg;
  drumca_config_init(&cfg);
  int code = parse_args(argc, argv, &cfg);
  if (code < 0)
    code = prepare_out_dir(&cfg);
  if (code >= 0) {
    drumca_config_free(&cfg);
    return code;
  }

  run_state rs;
  memset(&rs, 0, sizeof rs);
  rs.cfg = &cfg;
  drumca_error err = {{0}};
  const double started = cli_now();
  drumca_utc_now(rs.info.start_time, sizeof rs.info.start_time);
  rs.info.status = "running";
  drumca_status st = DRUMCA_OK;
  rs.sim = drumca_sim_alloc(&cfg.model, &err);
  if (rs.sim == NULL)
    st = DRUMCA_ENOMEM;
  if (st == DRUMCA_OK)
    st = drumca_sim_set_engine(rs.sim, cfg.engine, &err);
  if (cfg.threads == 0)
    cfg.threads = omp_get_num_procs();
  if (st == DRUMCA_OK && cfg.sectors > 0)
    st = drumca_sim_set_sectors(rs.sim, cfg.sectors, cfg.threads, &err);
  if (st == DRUMCA_OK &&
      (rs.obs = drumca_observer_alloc(cfg.model.nx, cfg.model.ny, &err)) == NULL)
    st = DRUMCA_ENOMEM;
  if (st == DRUMCA_OK &&
      (rs.avg = drumca_averages_alloc(
           cfg.model.nx, cfg.model.ny,
           cfg.model.end_wall == DRUMCA_WALL_PERIODIC, &err)) == NULL)
    st = DRUMCA_ENOMEM;
  if (st == DRUMCA_OK)
    st = drumca_timeseries_open(&rs.ts, out_path(&rs, "timeseries.csv"), &err);
  if (st == DRUMCA_OK &&
      (rs.rho = drumca_npy_stream_open(out_path(&rs, "rho_y.npy"),
                                       (size_t)cfg.model.ny, &err)) == NULL)
    st = DRUMCA_EIO;
  if (st == DRUMCA_OK)
    st = write_runinfo(&rs, started, &err);
  if (st == DRUMCA_OK)
    st = run_loop(&rs, &err);

  /* Close and write what the run produced, even after a failure, so an
   * overflow leaves every sample taken before it. */
  const drumca_status run_status = st;
  drumca_error close_err = {{0}};
  drumca_status cs = drumca_timeseries_close(&rs.ts, &close_err);
  const drumca_status ns = drumca_npy_stream_close(rs.rho, &close_err);
  if (cs == DRUMCA_OK)
    cs = ns;
  if (rs.sim != NULL && rs.obs != NULL && rs.avg != NULL) {
    long n = 0;
    const double *profile = drumca_observer_profile(rs.obs, &n);
    if (cs == DRUMCA_OK)
      cs = drumca_profile_write(out_path(&rs, "profile_h.csv"), profile,
                                cfg.model.nx, &close_err);
    if (cs == DRUMCA_OK)
      cs = write_averages(&rs, &close_err);
    drumca_utc_now(rs.info.end_time, sizeof rs.info.end_time);
    rs.info.status = run_status == DRUMCA_OK         ? "completed"
                     : run_status == DRUMCA_EOVERFLOW ? "overflow"
                                                      : "error";
    rs.info.message = run_status == DRUMCA_OK ? NULL : err.msg;
    const drumca_status ws = write_runinfo(&rs, started, &close_err);
    if (cs == DRUMCA_OK)
      cs = ws;
  }
  if (run_status != DRUMCA_OK) {
    cli_error("%s", err.msg);
    code = run_status == DRUMCA_EOVERFLOW ? CLI_EXIT_OVERFLOW
                                          : CLI_EXIT_FAILURE;
  } else if (cs != DRUMCA_OK) {
    cli_error("%s", close_err.msg);
    code = CLI_EXIT_FAILURE;
  } else {
    const double secs = rs.info.wall_seconds;
    printf("drumca: %ld steps of %d x %d x %d in %.2f s (%.3g attempts/s); "
           "output in %s/\n",
           rs.sim->t, cfg.model.nx, cfg.model.ny, cfg.model.nz, secs,
           secs > 0 ? (double)rs.sim->attempts / secs : 0.0, cfg.out_dir);
    code = CLI_EXIT_OK;
  }
  drumca_averages_free(rs.avg);
  drumca_observer_free(rs.obs);
  drumca_sim_free(rs.sim);
  drumca_config_free(&cfg);
  return code;
}
