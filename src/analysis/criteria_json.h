/*
 * criteria_json.h: one run's criteria (criteria.h) as a JSON text, the one
 * form that `drumca criteria --json` prints and `drumca reproduce` keeps in
 * its criteria/ files, so the two are the same bytes.
 */
#ifndef DRUMCA_ANALYSIS_CRITERIA_JSON_H
#define DRUMCA_ANALYSIS_CRITERIA_JSON_H

struct drumca_criteria;

/* The criteria of the run labelled `dir` as a JSON text (cJSON_Print's
 * form); malloc'd, the caller frees; NULL when out of memory. */
char *drumca_criteria_json(const char *dir, const struct drumca_criteria *c);

#endif
