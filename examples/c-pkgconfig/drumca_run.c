/*
 * drumca_run: a whole run on libdrumca's run driver (run.h), as `drumca
 * run --ny 40 --steps 200 --snapshot-at 200 --out DIR` makes it: the same
 * files, byte for byte. Ctrl-C is not caught here (no stop hook), so it
 * ends the program at once; `drumca run` passes a hook that stops the run
 * at a checkpoint.
 */
#include <stdio.h>

#include "drumca/config.h"
#include "drumca/run.h"

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: drumca_run DIR\n");
    return 2;
  }
  drumca_config cfg;
  drumca_config_init(&cfg);
  drumca_error err;
  const char *settings[][2] = {
      {"ny", "40"}, {"steps", "200"}, {"snapshot-at", "200"}, {"out", argv[1]}};
  for (size_t i = 0; i < sizeof settings / sizeof settings[0]; i++)
    if (drumca_config_set(&cfg, settings[i][0], settings[i][1], &err) !=
        DRUMCA_OK) {
      fprintf(stderr, "drumca_run: %s\n", err.msg);
      drumca_config_free(&cfg);
      return 2;
    }
  drumca_run *run = NULL;
  drumca_status st = drumca_run_open(&cfg, &run, &err);
  drumca_config_free(&cfg); /* the run keeps its own copy */
  if (st != DRUMCA_OK) {
    fprintf(stderr, "drumca_run: %s\n", err.msg);
    return 1;
  }
  st = drumca_run_step(run, drumca_run_steps(run), NULL, &err);
  st = drumca_run_finish(run, st, &err, &err);
  if (st == DRUMCA_OK)
    printf("%ld steps into %s\n", drumca_run_t(run), argv[1]);
  else
    fprintf(stderr, "drumca_run: %s\n", err.msg);
  drumca_run_free(run);
  return st == DRUMCA_OK ? 0 : 1;
}
