/*
 * criteria_json.c: one run's criteria as JSON (criteria_json.h), the output
 * of `drumca criteria --json` and of reproduce's criteria files.
 */
#include "criteria_json.h"

#include <cjson/cJSON.h>
#include <math.h>

#include "criteria.h"
#include "criteria_v2.h"

/* A number for JSON: NaN and infinities become null. */
static void add_num(cJSON *o, const char *name, double v) {
  if (isfinite(v))
    cJSON_AddNumberToObject(o, name, v);
  else
    cJSON_AddNullToObject(o, name);
}

static cJSON *sandwich_json(const drumca_sandwich *s) {
  cJSON *o = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "x_mid", s->x_mid);
  add_num(o, "phi_mid", s->phi_mid);
  add_num(o, "phi_high", s->phi_high);
  add_num(o, "phi_low", s->phi_low);
  add_num(o, "margin", s->margin);
  cJSON_AddBoolToObject(o, "holds", s->holds);
  return o;
}

static cJSON *banding_json(const drumca_banding *b) {
  cJSON *o = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "t", (double)b->t);
  add_num(o, "axial_index", b->axial_index);
  add_num(o, "clean_fraction", b->clean_fraction);
  cJSON_AddNumberToObject(o, "n_bands", b->n_bands);
  cJSON_AddBoolToObject(o, "complete", b->complete);
  cJSON_AddBoolToObject(o, "undulations", b->undulations);
  return o;
}

static cJSON *align_json(const drumca_v2_align *a) {
  cJSON *o = cJSON_CreateObject();
  add_num(o, "pooled", a->pooled);
  add_num(o, "per_row", a->per_row);
  cJSON_AddNumberToObject(o, "rows", a->rows);
  add_num(o, "cosine", a->cosine);
  add_num(o, "slope", a->slope);
  return o;
}

static cJSON *face_json(const drumca_v2_face *f) {
  cJSON *o = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "slices", f->slices);
  add_num(o, "face_h", f->face_h);
  add_num(o, "face_b", f->face_b);
  add_num(o, "foot_h", f->foot_h);
  add_num(o, "foot_empty", f->foot_empty);
  add_num(o, "foot_b", f->foot_b);
  add_num(o, "foot_bottom_b", f->foot_bottom_b);
  return o;
}

static cJSON *snapshot_json(const drumca_v2_snapshot *s) {
  cJSON *o = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "t", (double)s->t);
  add_num(o, "band_fraction", s->band_fraction);
  add_num(o, "sandwich_margin", s->sandwich_margin);
  cJSON_AddItemToObject(o, "b_rich", face_json(&s->b_rich));
  cJSON_AddItemToObject(o, "a_rich", face_json(&s->a_rich));
  return o;
}

/* Version 2's single-run values but the onset, which needs the controls'
 * U. */
static void add_v2(cJSON *root, const drumca_v2 *v) {
  cJSON *o = cJSON_AddObjectToObject(root, "version2");
  cJSON *noise = cJSON_AddObjectToObject(o, "window_noise");
  add_num(noise, "kmean", drumca_v2_window_noise(v, v->kmean));
  add_num(noise, "kstar", drumca_v2_window_noise(v, v->kstar));
  cJSON *al = cJSON_AddObjectToObject(o, "alignment");
  cJSON_AddBoolToObject(al, "measured", v->maps_measured);
  cJSON_AddItemToObject(al, "a", align_json(&v->align_a));
  cJSON_AddItemToObject(al, "b", align_json(&v->align_b));
  cJSON *ob = cJSON_AddObjectToObject(o, "obstruction");
  cJSON_AddItemToObject(ob, "at100", snapshot_json(&v->at100));
  cJSON_AddItemToObject(ob, "last", snapshot_json(&v->last));
}

char *drumca_criteria_json(const char *dir, const drumca_criteria *c) {
  return drumca_criteria_json_v2(dir, c, NULL);
}

char *drumca_criteria_json_v2(const char *dir, const drumca_criteria *c,
                              const drumca_v2 *v2) {
  cJSON *root = cJSON_CreateObject();
  if (root == NULL)
    return NULL;
  cJSON_AddStringToObject(root, "run", dir);
  cJSON *run = cJSON_AddObjectToObject(root, "parameters");
  cJSON_AddNumberToObject(run, "nx", c->nx);
  cJSON_AddNumberToObject(run, "ny", c->ny);
  cJSON_AddNumberToObject(run, "nz", c->nz);
  add_num(run, "faa", c->faa);
  add_num(run, "fab", c->fab);
  add_num(run, "fbb", c->fbb);
  cJSON_AddNumberToObject(run, "r", (double)c->r);
  add_num(run, "lambda", c->lambda);
  cJSON_AddNumberToObject(run, "h0", (double)c->h0);
  cJSON_AddStringToObject(root, "status", c->status);
  cJSON_AddNumberToObject(root, "samples", (double)c->n_samples);
  cJSON_AddNumberToObject(root, "t_end", (double)c->t_end);

  cJSON *c1 = cJSON_AddObjectToObject(root, "C1_radial");
  cJSON_AddNumberToObject(c1, "t", (double)c->c1_t);
  add_num(c1, "radial_index", c->c1_radial_index);
  cJSON_AddNumberToObject(c1, "snapshot", (double)c->c1_snapshot);
  cJSON *phi = cJSON_AddArrayToObject(c1, "slab_phi");
  for (int x = 0; x < c->nx && c->c1_snapshot >= 0; x++)
    cJSON_AddItemToArray(phi, cJSON_CreateNumber(c->slab_phi[x]));
  cJSON_AddItemToObject(c1, "sandwich", sandwich_json(&c->sandwich));
  cJSON_AddNumberToObject(c1, "last_snapshot", (double)c->last_snapshot);
  cJSON_AddItemToObject(c1, "sandwich_last", sandwich_json(&c->sandwich_last));
  cJSON_AddStringToObject(c1, "verdict", drumca_verdict_name(c->c1));

  cJSON *c2 = cJSON_AddObjectToObject(root, "C2_axial");
  cJSON_AddItemToObject(c2, "early", banding_json(&c->early));
  cJSON_AddItemToObject(c2, "late", banding_json(&c->late));
  cJSON_AddStringToObject(c2, "verdict", drumca_verdict_name(c->c2));

  cJSON *c3 = cJSON_AddObjectToObject(root, "C3_front");
  cJSON_AddNumberToObject(c3, "snapshot", (double)c->last_snapshot);
  add_num(c3, "front_band_fraction", c->front_band_fraction);
  add_num(c3, "low_face_band_fraction", c->low_face_band_fraction);

  cJSON *c4 = cJSON_AddObjectToObject(root, "C4_profile");
  cJSON_AddBoolToObject(c4, "measured", c->c4_measured);
  if (c->c4_measured) {
    const drumca_profile_shape *s = &c->shape;
    cJSON_AddNumberToObject(c4, "n_plateaus", s->n_plateaus);
    /* A plateau that is not there has no bounds: null, not -1. */
    add_num(c4, "upper_x0", s->upper.x0 >= 0 ? (double)s->upper.x0 : NAN);
    add_num(c4, "upper_x1", s->upper.x0 >= 0 ? (double)s->upper.x1 : NAN);
    cJSON_AddNumberToObject(c4, "upper_width", s->upper_width);
    add_num(c4, "lower_x0", s->lower.x0 >= 0 ? (double)s->lower.x0 : NAN);
    add_num(c4, "lower_x1", s->lower.x0 >= 0 ? (double)s->lower.x1 : NAN);
    cJSON_AddNumberToObject(c4, "lower_width", s->lower_width);
    add_num(c4, "straightness", s->straightness);
    cJSON_AddNumberToObject(c4, "steepest_step_x", s->steepest + 0.5);
    add_num(c4, "bend", s->bend);
    add_num(c4, "slope_offset", s->slope_offset);
    cJSON_AddBoolToObject(c4, "s_shape", s->s_shape);
    cJSON_AddBoolToObject(c4, "upper_wider", s->upper_wider);
  }

  cJSON *c5 = cJSON_AddObjectToObject(root, "C5_fig4");
  cJSON_AddBoolToObject(c5, "measured", c->c5_measured);
  if (c->c5_measured) {
    const drumca_fig4 *f = &c->fig4;
    add_num(c5, "grad_high", f->grad_high);
    add_num(c5, "grad_low", f->grad_low);
    add_num(c5, "asymmetry", f->asymmetry);
    add_num(c5, "corr_b", f->corr_b);
    add_num(c5, "corr_a", f->corr_a);
    cJSON_AddNumberToObject(c5, "columns", (double)f->n_columns);
    cJSON_AddBoolToObject(c5, "asymmetric", f->asymmetric);
    cJSON_AddBoolToObject(c5, "b_follows", f->b_follows);
  }
  cJSON_AddStringToObject(c5, "verdict", drumca_verdict_name(c->c5));

  cJSON *c6 = cJSON_AddObjectToObject(root, "C6_coarsening");
  const drumca_coarsening *k = &c->coarsening;
  cJSON_AddNumberToObject(c6, "t1", (double)k->t1);
  cJSON_AddNumberToObject(c6, "t_early_lo", (double)k->t_early_lo);
  cJSON_AddNumberToObject(c6, "t_early_hi", (double)k->t_early_hi);
  cJSON_AddNumberToObject(c6, "t_late_lo", (double)k->t_late_lo);
  cJSON_AddNumberToObject(c6, "t_late_hi", (double)k->t_late_hi);
  add_num(c6, "k_early", k->k_early);
  add_num(c6, "k_late", k->k_late);
  add_num(c6, "wavelength_early", k->wl_early);
  add_num(c6, "wavelength_late", k->wl_late);
  add_num(c6, "fall", k->fall);
  cJSON_AddBoolToObject(c6, "measurable", k->measurable);
  cJSON_AddStringToObject(c6, "verdict", drumca_verdict_name(c->c6));
  const drumca_growth_fit *g = &c->growth;
  cJSON *fit = cJSON_AddObjectToObject(c6, "wavelength_fit");
  cJSON_AddNumberToObject(fit, "samples", (double)g->n);
  add_num(fit, "t_lo", g->t_lo);
  add_num(fit, "t_hi", g->t_hi);
  add_num(fit, "log_a", g->log_a);
  add_num(fit, "log_b", g->log_b);
  add_num(fit, "log_r2", g->log_r2);
  add_num(fit, "log_aic", g->log_aic);
  add_num(fit, "power_c", g->pow_c);
  add_num(fit, "power_alpha", g->pow_alpha);
  add_num(fit, "power_r2", g->pow_r2);
  add_num(fit, "power_aic", g->pow_aic);
  cJSON_AddStringToObject(fit, "better", drumca_fit_better(g));

  cJSON *end = cJSON_AddObjectToObject(root, "end");
  add_num(end, "radial_index", c->radial_end);
  add_num(end, "axial_index", c->axial_end);
  add_num(end, "clean_fraction", c->clean_end);
  cJSON_AddNumberToObject(end, "n_bands", c->n_bands_end);
  if (v2 != NULL)
    add_v2(root, v2);

  char *text = cJSON_Print(root);
  cJSON_Delete(root);
  return text;
}
