/* status.c: error reporting for the library (see status.h). */
#include "drumca/status.h"

#include <stdarg.h>
#include <stdio.h>

/* The length of the valid UTF-8 sequence at s that prints (2 to 4 bytes),
 * or 0: a lone or stray byte, an overlong form, a surrogate, a code point
 * past U+10FFFF, or a C1 control (U+0080..U+009F), which some terminals
 * obey as they would ESC. */
static size_t utf8_printable(const unsigned char *s) {
  const unsigned c = s[0];
  size_t len;
  unsigned lo = 0x80, hi = 0xbf; /* the range of the second byte */
  if (c >= 0xc2 && c <= 0xdf) {
    len = 2;
    if (c == 0xc2)
      lo = 0xa0;
  } else if (c >= 0xe0 && c <= 0xef) {
    len = 3;
    if (c == 0xe0)
      lo = 0xa0;
    else if (c == 0xed)
      hi = 0x9f;
  } else if (c >= 0xf0 && c <= 0xf4) {
    len = 4;
    if (c == 0xf0)
      lo = 0x90;
    else if (c == 0xf4)
      hi = 0x8f;
  } else {
    return 0;
  }
  if (s[1] < lo || s[1] > hi)
    return 0;
  for (size_t i = 2; i < len; i++)
    if (s[i] < 0x80 || s[i] > 0xbf)
      return 0;
  return len;
}

char *drumca_escape(char *dst, size_t size, const char *text) {
  static const char hex[] = "0123456789abcdef";
  if (size == 0)
    return dst;
  const unsigned char *s = (const unsigned char *)text;
  size_t n = 0;
  while (*s != '\0') {
    size_t len = 1;
    if (*s >= 0x80)
      len = utf8_printable(s);
    if (*s < 0x20 || *s == 0x7f || len == 0) {
      if (n + 4 >= size)
        break;
      dst[n++] = '\\';
      dst[n++] = 'x';
      dst[n++] = hex[*s >> 4];
      dst[n++] = hex[*s & 0xf];
      s++;
      continue;
    }
    if (n + len >= size)
      break;
    for (size_t i = 0; i < len; i++)
      dst[n++] = (char)*s++;
  }
  dst[n] = '\0';
  return dst;
}

drumca_status drumca_fail(drumca_error *err, drumca_status code,
                          const char *fmt, ...) {
  if (err != NULL) {
    /* Formatted apart, then escaped into msg: the arguments may quote raw
     * input, or even err->msg itself (an inner message wrapped). */
    char raw[DRUMCA_ERROR_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(raw, sizeof raw, fmt, ap);
    va_end(ap);
    drumca_escape(err->msg, sizeof err->msg, raw);
  }
  return code;
}
