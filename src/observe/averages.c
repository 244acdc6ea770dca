/*
 * averages.c: time averages of h(x,y), rho(x,y) and grad h (see
 * averages.h). Heights and the numerators of the finite differences are
 * integers and are summed as int64; only rho is summed in floating point.
 */
#include "drumca/averages.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

struct drumca_averages {
  int nx, ny;
  bool periodic_y;
  long samples;
  int64_t *h_sum;  /* per column: sum of h */
  int64_t *gx_num; /* per column: sum of the x-difference numerator */
  int64_t *gy_num; /* per column: sum of the y-difference numerator */
  double *rho_sum; /* per column: sum of B / h (0 where empty) */
};

void drumca_averages_free(drumca_averages *avg) {
  if (avg == NULL)
    return;
  free(avg->h_sum);
  free(avg->gx_num);
  free(avg->gy_num);
  free(avg->rho_sum);
  free(avg);
}

drumca_status drumca_averages_new(int nx, int ny, bool periodic_y,
                                  drumca_averages **out, drumca_error *err) {
  *out = NULL;
  if (nx < 1 || ny < 1)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "averages need nx, ny >= 1, not %d x %d", nx, ny);
  drumca_averages *avg = calloc(1, sizeof *avg);
  const size_t cols = (size_t)nx * (size_t)ny;
  if (avg != NULL) {
    avg->nx = nx;
    avg->ny = ny;
    avg->periodic_y = periodic_y;
    avg->h_sum = calloc(cols, sizeof *avg->h_sum);
    avg->gx_num = calloc(cols, sizeof *avg->gx_num);
    avg->gy_num = calloc(cols, sizeof *avg->gy_num);
    avg->rho_sum = calloc(cols, sizeof *avg->rho_sum);
  }
  if (avg == NULL || avg->h_sum == NULL || avg->gx_num == NULL ||
      avg->gy_num == NULL || avg->rho_sum == NULL) {
    drumca_averages_free(avg);
    return drumca_fail(
        err, DRUMCA_ENOMEM,
        "out of memory allocating time averages for %d x %d columns", nx, ny);
  }
  *out = avg;
  return DRUMCA_OK;
}

/* Numerator and divisor of numpy.gradient along an axis of length n at
 * index i, given the values at i-1 (prev), i (here) and i+1 (next). */
static int64_t difference(int i, int n, bool wrap, int32_t prev, int32_t here,
                          int32_t next, int *divisor) {
  if (n == 1) {
    *divisor = 1;
    return 0;
  }
  if (wrap || (i > 0 && i < n - 1)) {
    *divisor = 2;
    return (int64_t)next - prev;
  }
  *divisor = 1;
  return i == 0 ? (int64_t)next - here : (int64_t)here - prev;
}

drumca_status drumca_averages_add(drumca_averages *avg,
                                  const drumca_lattice *lat,
                                  drumca_error *err) {
  if (lat->nx != avg->nx || lat->ny != avg->ny)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "averages are for %d x %d columns, not %d x %d", avg->nx,
                       avg->ny, lat->nx, lat->ny);
  const int nx = avg->nx, ny = avg->ny;
  const bool wrap_y = avg->periodic_y && ny > 2;
  int divisor;
  for (int x = 0; x < nx; x++) {
    for (int y = 0; y < ny; y++) {
      const size_t c = drumca_col(lat, x, y);
      const int32_t h = lat->h[c];
      avg->h_sum[c] += h;
      const int32_t hxm = x > 0 ? lat->h[drumca_col(lat, x - 1, y)] : h;
      const int32_t hxp = x < nx - 1 ? lat->h[drumca_col(lat, x + 1, y)] : h;
      avg->gx_num[c] += difference(x, nx, false, hxm, h, hxp, &divisor);
      const int ym = y > 0 ? y - 1 : (wrap_y ? ny - 1 : y);
      const int yp = y < ny - 1 ? y + 1 : (wrap_y ? 0 : y);
      avg->gy_num[c] +=
          difference(y, ny, wrap_y, lat->h[drumca_col(lat, x, ym)], h,
                     lat->h[drumca_col(lat, x, yp)], &divisor);
      int32_t nb = 0;
      const uint8_t *col = lat->sigma + c * (size_t)lat->nz;
      for (int32_t z = 0; z < h; z++)
        nb += col[z] == DRUMCA_B;
      avg->rho_sum[c] += h > 0 ? (double)nb / (double)h : 0.0;
    }
  }
  avg->samples++;
  return DRUMCA_OK;
}

long drumca_averages_samples(const drumca_averages *avg) {
  return avg->samples;
}

void drumca_averages_h(const drumca_averages *avg, double *h_mean) {
  const size_t cols = (size_t)avg->nx * (size_t)avg->ny;
  const double n = (double)avg->samples;
  for (size_t c = 0; c < cols; c++)
    h_mean[c] = avg->samples > 0 ? (double)avg->h_sum[c] / n : NAN;
}

void drumca_averages_rho(const drumca_averages *avg, double *rho_mean) {
  const size_t cols = (size_t)avg->nx * (size_t)avg->ny;
  const double n = (double)avg->samples;
  for (size_t c = 0; c < cols; c++)
    rho_mean[c] = avg->samples > 0 ? avg->rho_sum[c] / n : NAN;
}

void drumca_averages_grad(const drumca_averages *avg, double *grad) {
  const int nx = avg->nx, ny = avg->ny;
  const size_t cols = (size_t)nx * (size_t)ny;
  const bool wrap_y = avg->periodic_y && ny > 2;
  const double n = (double)avg->samples;
  int divisor;
  for (int x = 0; x < nx; x++) {
    for (int y = 0; y < ny; y++) {
      const size_t c = (size_t)x * (size_t)ny + (size_t)y;
      if (avg->samples == 0) {
        grad[c] = grad[cols + c] = NAN;
        continue;
      }
      difference(x, nx, false, 0, 0, 0, &divisor);
      grad[c] = (double)avg->gx_num[c] / ((double)divisor * n);
      difference(y, ny, wrap_y, 0, 0, 0, &divisor);
      grad[cols + c] = (double)avg->gy_num[c] / ((double)divisor * n);
    }
  }
}

/* ------------------------------------------------------ saved state -- */

void drumca_averages_export(const drumca_averages *avg,
                            drumca_averages_state *out) {
  out->samples = avg->samples;
  out->h_sum = avg->h_sum;
  out->gx_num = avg->gx_num;
  out->gy_num = avg->gy_num;
  out->rho_sum = avg->rho_sum;
}

drumca_status drumca_averages_import(drumca_averages *avg,
                                     const drumca_averages_state *in,
                                     drumca_error *err) {
  if (in->samples < 0)
    return drumca_fail(err, DRUMCA_EINVAL, "averages: %ld samples is negative",
                       in->samples);
  const size_t cols = (size_t)avg->nx * (size_t)avg->ny;
  memcpy(avg->h_sum, in->h_sum, cols * sizeof *avg->h_sum);
  memcpy(avg->gx_num, in->gx_num, cols * sizeof *avg->gx_num);
  memcpy(avg->gy_num, in->gy_num, cols * sizeof *avg->gy_num);
  memcpy(avg->rho_sum, in->rho_sum, cols * sizeof *avg->rho_sum);
  avg->samples = in->samples;
  return DRUMCA_OK;
}
