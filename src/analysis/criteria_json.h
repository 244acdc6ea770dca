/*
 * criteria_json.h: one run's criteria (criteria.h) as a JSON text, the one
 * form that `drumca criteria --json` prints and `drumca reproduce` keeps in
 * its criteria/ files, so the two are the same bytes up to the "version2"
 * object (criteria_v2.h) that only the former carries.
 */
#ifndef DRUMCA_ANALYSIS_CRITERIA_JSON_H
#define DRUMCA_ANALYSIS_CRITERIA_JSON_H

struct drumca_criteria;
struct drumca_v2;

/* The criteria of the run labelled `dir` as a JSON text (cJSON_Print's
 * form); malloc'd, the caller frees; NULL when out of memory. */
char *drumca_criteria_json(const char *dir, const struct drumca_criteria *c);

/* The same with criteria version 2's single-run values of the same run as
 * a last object "version2" (none when v2 is NULL: then it is
 * drumca_criteria_json's text), the form `drumca criteria --json` prints. */
char *drumca_criteria_json_v2(const char *dir, const struct drumca_criteria *c,
                              const struct drumca_v2 *v2);

#endif
