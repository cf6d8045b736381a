// Uses the installed libraries as another project would: a two-grain collision (granular) and the
// default slider experiment (slider), printed for tests/check_install.cmake to compare.
#include <cstdio>

#include "common/provenance.hpp"
#include "granular/model/hertz_contact.hpp"
#include "slider/slider_run.hpp"

int main() {
  const fl::granular::CollisionResult c = fl::granular::collide(fl::granular::HertzContact{});
  fl::slider::RunConfig cfg;
  cfg.I_s = 1e-3;
  const fl::slider::RunSummary s = fl::slider::run_experiment(cfg);
  std::printf("release %s e_N %.6f mu_D %.4f\n", fl::project_version(), c.e_N, s.mu_D);
  return 0;
}
