// slider: the paper's toy model (Peyneau & Roux 2008, Sec. III.E; docs/slider.md). Options in
// cli_options.cpp, the model in the slider library, reports in report.cpp.
#include "common/interrupt.hpp"
#include "common/io.hpp"
#include "common/option_scope.hpp"
#include "common/provenance.hpp"
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "cli_options.hpp"
#include "common/number_list.hpp"
#include "report.hpp"

using namespace fl;
using namespace fl::slider;

int main(int argc, char** argv) {
  fl::set_command_line(argc, argv);
  CLI::App app{"slider: an object pushed over a periodic bumpy profile (Peyneau & Roux 2008, Sec. III.E).\n"
               "Static friction mu_S = max slope; dynamic friction mu_D -> H/lambda in the slow limit; no net dilatancy.\n"
               "Units: any consistent set (defaults: lambda = M = W = 1). Docs: docs/slider.md"};
  app.option_defaults()->always_capture_default();
  // the slider has no run-time dispatch: its loops run with the instruction set the build targets
#if defined(__AVX512F__)
  app.set_version_flag("--version", fl::version_text("slider", "avx512 (compile-time)"));
#elif defined(__AVX2__)
  app.set_version_flag("--version", fl::version_text("slider", "avx2 (compile-time)"));
#elif defined(__x86_64__)
  app.set_version_flag("--version", fl::version_text("slider", "x86-64 baseline (compile-time)"));
#else
  app.set_version_flag("--version", fl::version_text("slider", "the compiler's default target"));
#endif
  app.footer("An option the chosen profile, drive, method or integrator does not use is an error, not ignored\n"
             "(the scope of each is in its help line; docs/slider.md lists them).");
  SliderArgs a;
  add_options(app, a);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  fl::install_interrupt_handlers();  // SIGINT / SIGTERM: stop cleanly, exit 128 + signal
  try {
    fl::refuse_non_finite(app);
    resolve(app, a);
    // the outputs are checked before the run: a bad path fails now, not after the sweep
    if (!a.sweep_out.empty()) fl::check_writable(a.sweep_out, "--sweep-out");
    if (!a.c.timeseries.empty()) fl::check_writable(a.c.timeseries, "--timeseries");
    fl::check_distinct_files({{a.sweep_out, "--sweep-out"}, {a.c.timeseries, "--timeseries"}});
    if (!a.sweep.empty()) {
      const std::vector<double> Is = parse_number_list(a.sweep, "--sweep-I");
      const auto points = sweep_I(a.c, Is, a.threads, [](const std::string& m) { std::fprintf(stderr, "%s\n", m.c_str()); });
      const int failed = report_sweep(points, a.json_out, a.sweep_out);
      if (const int sig = fl::interrupt_signal()) {
        std::fprintf(stderr, "slider: interrupted by %s: the points finished before it are reported above%s\n",
                     fl::signal_name(sig).c_str(), a.sweep_out.empty() ? "" : " and in the table");
        return 128 + sig;
      }
      return failed > 0 ? 1 : 0;
    }
    const RunSummary s = run_experiment(a.c);
    if (a.json_out) std::cout << json_text(to_json(s));
    else print_human(s);
    if (!s.output_error.empty()) {
      std::fprintf(stderr, "slider: error: %s\n", s.output_error.c_str());
      return 1;
    }
  } catch (const fl::Interrupted& e) {
    std::fprintf(stderr, "slider: interrupted by %s: %s\n", fl::signal_name(e.signal).c_str(), e.what());
    return e.exit_status();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slider: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
