/*
 * suggest.h (private to drumca's libraries and program): "did you mean"
 * for a mistyped name (a flag, an INI key, a subcommand, an enumerated
 * value), by edit distance to the names that exist.
 */
#ifndef DRUMCA_IO_SUGGEST_H
#define DRUMCA_IO_SUGGEST_H

#include <stddef.h>

/* The edit distance of a and b: the fewest insertions, deletions,
 * substitutions and swaps of two neighbouring characters (optimal string
 * alignment, a restricted Damerau-Levenshtein) that turn one into the
 * other, ASCII case ignored. A word of more than 63 characters counts as
 * far from every other (returns SIZE_MAX unless the two are equal). */
size_t drumca_edit_distance(const char *a, const char *b);

/* Of the n candidates, the one nearest to word when near enough to be
 * what was meant (distance at most 1 for a word of 3 or 4 characters, 2
 * for a longer one, 0 -- a difference of case alone -- for 1 or 2), the
 * first of the nearest on a tie; NULL when none is. The pointer is one of
 * the candidates (the caller's). Pure: no allocation, no state. */
const char *drumca_suggest(const char *word, const char *const *candidates,
                           size_t n);

#endif
