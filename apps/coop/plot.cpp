// coop plot and coop view: the Python figures, report and interactive view of a folder.

#include <memory>
#include <string>
#include <vector>

#include "cli.hpp"

namespace coop::cli {

Command add_plot(CLI::App& app) {
  struct Args {
    std::string dir, metrics;
    bool no_animation = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* plot =
      app.add_subcommand("plot", "figures, animation and report.html for existing results");
  plot->add_option("dir", a->dir, "results folder written by coop run")->required();
  plot->add_flag("--no-animation", a->no_animation, "skip the GIF/MP4");
  plot->add_option("--metrics", a->metrics,
                   "a sweep folder: the metrics to draw, comma-separated shell-style "
                   "patterns, e.g. 'h_r_f*_T,tracking_max' (default: all)");
  return {plot, [a] { return python_exit(plot_command(a->dir, !a->no_animation, a->metrics)); }};
}

Command add_view(CLI::App& app) {
  struct Args {
    std::string dir, out, runs;
  };
  auto a = std::make_shared<Args>();
  CLI::App* view = app.add_subcommand(
      "view", "interactive 3D view of existing results: one HTML page that opens offline");
  view->add_option("dir", a->dir, "results folder written by coop run")->required();
  view->add_option("--out", a->out, "output page (default: DIR/view.html)");
  view->add_option("--runs", a->runs, "comma-separated run names (default: all)");
  return {view, [a] {
            std::vector<std::string> options;
            if (!a->out.empty()) options.insert(options.end(), {"--out", a->out});
            if (!a->runs.empty()) options.insert(options.end(), {"--runs", a->runs});
            return python_exit(python_command("view", a->dir, options));
          }};
}

}  // namespace coop::cli
