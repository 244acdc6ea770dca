/*
 * status.h: how every drumca library call reports failure.
 *
 * The library never prints and never exits. A call that can fail returns a
 * drumca_status and, when given a non-NULL drumca_error, writes one line of
 * text into it naming the problem (no trailing newline). The caller (the CLI,
 * a test, another program) decides what to print and how to exit.
 */
#ifndef DRUMCA_STATUS_H
#define DRUMCA_STATUS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum drumca_status {
  DRUMCA_OK = 0,
  DRUMCA_EINVAL, /* a parameter or input value is out of range or malformed */
  DRUMCA_ENOMEM, /* an allocation failed */
  DRUMCA_EIO,    /* a file could not be read or written */
  DRUMCA_EOVERFLOW, /* the rotation would push a column past Nz */
  DRUMCA_EFORMAT /* a file exists but its contents are not what was expected */
} drumca_status;

#define DRUMCA_ERROR_LEN 512

typedef struct drumca_error {
  char msg[DRUMCA_ERROR_LEN];
} drumca_error;

/* Formats a message into err (if err is non-NULL) and returns code, so that a
 * failing call can `return drumca_fail(err, DRUMCA_EINVAL, "...", ...)`.
 * The message passes through drumca_escape, so whatever user input it
 * quotes, it is one printable line. */
drumca_status drumca_fail(drumca_error *err, drumca_status code,
                          const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Copies text into dst (size bytes, NUL-terminated) so that it prints as
 * itself on one terminal line: a byte that is a control character (below
 * 0x20, DEL, a C1 control) or not part of valid UTF-8 becomes \xNN (two
 * hex digits); printable ASCII and valid UTF-8 pass. Quoted user input (a
 * binary file's bytes, an escape sequence given as a flag) can then
 * neither move the cursor nor break the "one line" of a message. The
 * output is all printable, so escaping it again changes nothing. A text
 * that does not fit is cut before a whole character or \xNN. Returns dst. */
char *drumca_escape(char *dst, size_t size, const char *text);

#ifdef __cplusplus
}
#endif

#endif
