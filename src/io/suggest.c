/*
 * suggest.c: the nearest known name to a mistyped one (suggest.h).
 */
#include "suggest.h"

#include <stdint.h>
#include <string.h>

enum { LONGEST = 63 };

static char fold(char c) {
  return c >= 'A' && c <= 'Z' ? (char)(c - 'A' + 'a') : c;
}

static size_t min2(size_t x, size_t y) { return x < y ? x : y; }

size_t drumca_edit_distance(const char *a, const char *b) {
  const size_t la = strlen(a), lb = strlen(b);
  if (la > LONGEST || lb > LONGEST)
    return la == lb && strcmp(a, b) == 0 ? 0 : SIZE_MAX;
  /* d[i][j]: the distance of a's first i characters and b's first j. */
  size_t d[LONGEST + 1][LONGEST + 1];
  for (size_t i = 0; i <= la; i++)
    d[i][0] = i;
  for (size_t j = 0; j <= lb; j++)
    d[0][j] = j;
  for (size_t i = 1; i <= la; i++)
    for (size_t j = 1; j <= lb; j++) {
      const size_t cost = fold(a[i - 1]) != fold(b[j - 1]);
      size_t v =
          min2(min2(d[i - 1][j] + 1, d[i][j - 1] + 1), d[i - 1][j - 1] + cost);
      if (i > 1 && j > 1 && fold(a[i - 1]) == fold(b[j - 2]) &&
          fold(a[i - 2]) == fold(b[j - 1]))
        v = min2(v, d[i - 2][j - 2] + 1);
      d[i][j] = v;
    }
  return d[la][lb];
}

const char *drumca_suggest(const char *word, const char *const *candidates,
                           size_t n) {
  /* A short word is mostly its letters: one changed letter of "nx" makes
   * another name, not a typo of it. */
  const size_t len = strlen(word);
  const size_t most = len <= 2 ? 0 : len <= 4 ? 1 : 2;
  const char *best = NULL;
  size_t best_d = SIZE_MAX;
  for (size_t i = 0; i < n; i++) {
    const size_t dist = drumca_edit_distance(word, candidates[i]);
    if (dist <= most && dist < best_d) {
      best = candidates[i];
      best_d = dist;
    }
  }
  return best;
}
