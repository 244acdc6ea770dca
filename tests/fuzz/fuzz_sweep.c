/*
 * fuzz_sweep.c: libFuzzer target for the sweep spec reader
 * (sweep_spec_load, src/batch/sweep_spec.c), then the job settings of every
 * job. The reader takes a path, so each input goes through one file of
 * this process's own in the temporary directory.
 * Invariant: any bytes end in DRUMCA_OK or an error message, never a crash,
 * a leak or undefined behaviour; a spec that loads names every job by one
 * safe path component (sweep_spec.h), or the target aborts.
 */
#define _POSIX_C_SOURCE 200809L
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "../../src/batch/sweep_spec.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static char path[64];
  if (path[0] == '\0')
    snprintf(path, sizeof path, "/tmp/drumca-fuzz-sweep-%ld.ini",
             (long)getpid());
  FILE *f = fopen(path, "wb");
  if (f == NULL)
    return 0;
  const size_t written = fwrite(data, 1, size, f);
  if (fclose(f) != 0 || written != size)
    return 0;
  sweep_spec spec;
  drumca_error err;
  if (sweep_spec_load(path, &spec, &err) == DRUMCA_OK) {
    for (size_t i = 0; i < spec.njobs; i++)
      if (sweep_unsafe_name(spec.job[i].name) != NULL)
        abort(); /* a job directory outside its own folder */
    (void)sweep_spec_set_out(&spec, "fuzz-out", &err);
  }
  sweep_spec_free(&spec);
  unlink(path);
  return 0;
}
