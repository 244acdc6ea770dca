/*
 * slide.c: Rule 1 of docs/model.md, one slide attempt (see slide.h). This
 * is the reference: it follows the rule line by line, with no shortcuts;
 * faster engines are tested against it.
 */
#include "drumca/slide.h"

#include <math.h>

void drumca_rules_init(drumca_rules *rules, const drumca_params *p) {
  const double scale = (double)DRUMCA_FRICTION_SCALE;
  rules->f_nano[0] = 0;
  rules->f_nano[1] = (int64_t)llround(p->faa * scale);
  rules->f_nano[2] = (int64_t)llround(p->fab * scale);
  rules->f_nano[3] = 0;
  rules->f_nano[4] = (int64_t)llround(p->fbb * scale);
  rules->periodic_y = p->end_wall == DRUMCA_WALL_PERIODIC;
  rules->end_wall = rules->periodic_y ? DRUMCA_EMPTY : (uint8_t)p->end_wall;
  rules->x_wall = (uint8_t)p->x_wall;
  rules->floor = (uint8_t)p->floor;
  rules->ex = p->friction_side == DRUMCA_FRICTION_DOWNHILL ? +1 : -1;
  rules->self_term = p->self_term;
}

uint8_t drumca_rules_material(const drumca_lattice *lat,
                              const drumca_rules *rules, int x, int y, int z) {
  if (x < 0 || x >= lat->nx)
    return rules->x_wall;
  if (y < 0 || y >= lat->ny) {
    if (!rules->periodic_y)
      return rules->end_wall;
    y = ((y % lat->ny) + lat->ny) % lat->ny;
  }
  if (z < 0)
    return rules->floor;
  if (z >= lat->h[drumca_col(lat, x, y)])
    return DRUMCA_EMPTY;
  return drumca_cell(lat, x, y, z);
}

int64_t drumca_friction(const drumca_lattice *lat, const drumca_rules *rules,
                        int x, int y, int z, uint8_t s) {
  int64_t sum = 0;
  for (int i = 0; i < 2; i++) {
    const int ex = i * rules->ex; /* 0, then -1 or +1 */
    for (int ey = -1; ey <= 1; ey++) {
      for (int ez = 0; ez >= -1; ez--) {
        if (!rules->self_term && ex == 0 && ey == 0 && ez == 0)
          continue;
        const uint8_t m =
            drumca_rules_material(lat, rules, x + ex, y + ey, z + ez);
        sum += rules->f_nano[s * m];
      }
    }
  }
  return sum;
}

bool drumca_slide(drumca_lattice *lat, const drumca_rules *rules, int x, int y,
                  int dx, int dy, drumca_slide_result *res) {
  drumca_slide_result r = {DRUMCA_SLIDE_EMPTY, 0, x + dx, y + dy, 0, 0};
  const size_t src = drumca_col(lat, x, y);
  const int32_t hs = lat->h[src];
  if (hs > 0) {
    r.species = drumca_cell(lat, x, y, hs - 1);
    if (rules->periodic_y)
      r.ty = ((r.ty % lat->ny) + lat->ny) % lat->ny;
    if (r.tx >= lat->nx || r.ty < 0 || r.ty >= lat->ny) {
      r.outcome = DRUMCA_SLIDE_OUTSIDE;
    } else {
      const size_t dst = drumca_col(lat, r.tx, r.ty);
      const int32_t ht = lat->h[dst];
      r.dh = (int)(hs - ht);
      /* Rule 1.6: frictions are never negative, so dh <= 0 never slides
       * and needs no sum. */
      if (r.dh > 0)
        r.friction = drumca_friction(lat, rules, x, y, hs - 1, r.species);
      if (r.dh > 0 && (int64_t)r.dh * DRUMCA_FRICTION_SCALE > r.friction) {
        lat->sigma[src * (size_t)lat->nz + (size_t)(hs - 1)] = DRUMCA_EMPTY;
        lat->h[src] = hs - 1;
        lat->sigma[dst * (size_t)lat->nz + (size_t)ht] = r.species;
        lat->h[dst] = ht + 1;
        r.outcome = DRUMCA_SLIDE_ACCEPTED;
      } else {
        r.outcome = DRUMCA_SLIDE_REJECTED;
      }
    }
  }
  if (res != NULL)
    *res = r;
  return r.outcome == DRUMCA_SLIDE_ACCEPTED;
}

bool drumca_slide_possible(const drumca_lattice *lat, const drumca_rules *rules,
                           int x, int y) {
  const int32_t hs = lat->h[drumca_col(lat, x, y)];
  if (hs == 0)
    return false;
  /* F does not depend on the direction, so the steepest drop decides:
   * drumca_slide's targets and dh, direction by direction. */
  int dh_max = 0;
  for (int dx = 0; dx <= 1; dx++)
    for (int dy = -1; dy <= 1; dy++) {
      const int tx = x + dx;
      int ty = y + dy;
      if (rules->periodic_y)
        ty = ((ty % lat->ny) + lat->ny) % lat->ny;
      if (tx >= lat->nx || ty < 0 || ty >= lat->ny)
        continue;
      const int dh = (int)(hs - lat->h[drumca_col(lat, tx, ty)]);
      dh_max = dh > dh_max ? dh : dh_max;
    }
  if (dh_max <= 0)
    return false;
  const uint8_t s = drumca_cell(lat, x, y, hs - 1);
  return (int64_t)dh_max * DRUMCA_FRICTION_SCALE >
         drumca_friction(lat, rules, x, y, hs - 1, s);
}
