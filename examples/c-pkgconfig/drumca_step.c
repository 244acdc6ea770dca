/*
 * drumca_step: the smallest program on libdrumca. It allocates the paper's
 * drum with the default parameters, steps it 50 times with the fast engine
 * and prints the radial segregation index that the observer measures
 * (observe.h): one number, positive for a buried B core.
 */
#include <stdio.h>

#include "drumca/observe.h"
#include "drumca/params.h"
#include "drumca/sim.h"

int main(void) {
  drumca_params p = drumca_params_default();
  drumca_error err;
  drumca_sim *sim;
  if (drumca_sim_new(&p, &sim, &err) != DRUMCA_OK) {
    fprintf(stderr, "drumca_sim_new: %s\n", err.msg);
    return 1;
  }
  int rc = 1;
  drumca_observer *obs = NULL;
  if (drumca_sim_set_engine(sim, DRUMCA_ENGINE_FAST, &err) != DRUMCA_OK)
    goto done;
  for (int t = 0; t < 50; t++)
    if (drumca_sim_step(sim, &err) != DRUMCA_OK)
      goto done;
  if (drumca_observer_new(p.nx, p.ny, &obs, &err) != DRUMCA_OK)
    goto done;
  drumca_sample s;
  drumca_observe(obs, drumca_sim_lattice(sim), &s);
  printf("%.6f\n", s.radial_index);
  rc = 0;
done:
  if (rc != 0)
    fprintf(stderr, "drumca_step: %s\n", err.msg);
  drumca_observer_free(obs);
  drumca_sim_free(sim);
  return rc;
}
