// drumca_step.cpp: libdrumca from C++. It makes the paper's drum with the
// default parameters (and drumca_sim_new's default engine, the fast one),
// steps it 50 times and prints the library's version, the engine and the
// radial segregation index (observe.h): the same number as the C example
// examples/c-pkgconfig/drumca_step.c, since the engines agree bit for bit.
// The library's objects are held by std::unique_ptr, so every exit path
// frees them.
#include <iomanip>
#include <iostream>
#include <memory>

#include "drumca/drumca.h"

namespace {

struct sim_free {
  void operator()(drumca_sim *sim) const { drumca_sim_free(sim); }
};
struct observer_free {
  void operator()(drumca_observer *obs) const { drumca_observer_free(obs); }
};
using sim_ptr = std::unique_ptr<drumca_sim, sim_free>;
using observer_ptr = std::unique_ptr<drumca_observer, observer_free>;

int fail(const char *what, const drumca_error &err) {
  std::cerr << "drumca_step: " << what << ": " << err.msg << '\n';
  return 1;
}

} // namespace

int main() {
  const drumca_params p = drumca_params_default();
  drumca_error err;
  drumca_sim *raw_sim = nullptr;
  if (drumca_sim_new(&p, &raw_sim, &err) != DRUMCA_OK)
    return fail("drumca_sim_new", err);
  const sim_ptr sim(raw_sim);
  for (int t = 0; t < 50; t++)
    if (drumca_sim_step(sim.get(), &err) != DRUMCA_OK)
      return fail("drumca_sim_step", err);
  drumca_observer *raw_obs = nullptr;
  if (drumca_observer_new(p.nx, p.ny, &raw_obs, &err) != DRUMCA_OK)
    return fail("drumca_observer_new", err);
  const observer_ptr obs(raw_obs);
  drumca_sample s;
  drumca_observe(obs.get(), drumca_sim_lattice(sim.get()), &s);
  std::cout << "drumca " << drumca_version() << " (headers " << DRUMCA_VERSION
            << ")\n"
            << "engine " << drumca_engine_name(drumca_sim_engine(sim.get()))
            << '\n'
            << std::fixed << std::setprecision(6) << s.radial_index << '\n';
  return 0;
}
