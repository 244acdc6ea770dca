/*
 * fuzz_ini.c: libFuzzer target for the INI config reader
 * (drumca_config_load_ini_file on an in-memory stream), then validation.
 * Invariant: any bytes end in DRUMCA_OK or an error message, never a crash,
 * a leak or undefined behaviour.
 */
#define _POSIX_C_SOURCE 200809L
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "drumca/config.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size == 0)
    return 0;
  FILE *f = fmemopen((void *)(uintptr_t)data, size, "r");
  if (f == NULL)
    return 0;
  drumca_config cfg;
  drumca_config_init(&cfg);
  drumca_error err;
  if (drumca_config_load_ini_file(&cfg, f, "fuzz.ini", &err) == DRUMCA_OK)
    (void)drumca_config_validate(&cfg, &err);
  fclose(f);
  drumca_config_free(&cfg);
  return 0;
}
