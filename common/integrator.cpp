#include "integrator.hpp"

#include <algorithm>
#include <stdexcept>

#include "fixed_step.hpp"
#include "sundials_integrator.hpp"

namespace fl {

const std::vector<std::string>& integrator_names() {
  static const std::vector<std::string> names{"verlet", "rk4", "cvode-adams", "cvode-bdf", "arkode-erk"};
  return names;
}

bool is_fixed_step(const std::string& m) { return m == "verlet" || m == "rk4"; }

std::unique_ptr<Integrator> make_integrator(const IntegratorOptions& opt) {
  using K = SundialsIntegrator::Kind;
  if (opt.method == "verlet") return std::make_unique<VelocityVerlet>(opt);
  if (opt.method == "rk4") return std::make_unique<RungeKutta4>(opt);
  if (opt.method == "cvode-adams") return std::make_unique<SundialsIntegrator>(K::CvodeAdams, opt);
  if (opt.method == "cvode-bdf") return std::make_unique<SundialsIntegrator>(K::CvodeBdf, opt);
  if (opt.method == "arkode-erk") return std::make_unique<SundialsIntegrator>(K::ArkodeErk, opt);
  std::string list;
  for (auto& n : integrator_names()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown integrator '" + opt.method + "' (choose one of: " + list + ")");
}

}  // namespace fl
