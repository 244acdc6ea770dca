/* status.c: error reporting for the library (see status.h). */
#include "drumca/status.h"

#include <stdarg.h>
#include <stdio.h>

drumca_status drumca_fail(drumca_error *err, drumca_status code,
                          const char *fmt, ...) {
  if (err != NULL) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
  }
  return code;
}

const char *drumca_status_name(drumca_status code) {
  switch (code) {
  case DRUMCA_OK: return "ok";
  case DRUMCA_EINVAL: return "invalid input";
  case DRUMCA_ENOMEM: return "out of memory";
  case DRUMCA_EIO: return "I/O error";
  case DRUMCA_EOVERFLOW: return "column overflow";
  case DRUMCA_EFORMAT: return "bad file format";
  }
  return "unknown error";
}
