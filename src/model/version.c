/*
 * version.c: drumca_version (version.h), the version compiled into the
 * library itself, so that a program can compare it with the headers' one.
 */
#include "drumca/version.h"

const char *drumca_version(void) { return DRUMCA_VERSION; }
