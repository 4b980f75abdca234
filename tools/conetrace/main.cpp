// conetrace: the command line. `conetrace render SCENE ...` renders one image with one
// cone per pixel (or N rays per pixel), `conetrace compare A B` measures image errors.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/scene_io/scene_io_text.h"
#include "core/source_loc.h"
#include "tools/conetrace/commands.h"
#include "tools/conetrace/interrupt.h"

int main(int argc, char** argv) {
  CLI::App app{
      "conetrace: ray tracing with cones (Amanatides 1984). One cone per pixel gives "
      "anti-aliasing from exact fractional coverage; ray mode is the baseline."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("conetrace ") + CONETRACE_VERSION);
  ct::cli::RenderArgs render;
  ct::cli::CompareArgs compare;
  ct::cli::add_render_command(app, render);
  ct::cli::add_compare_command(app, compare);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    // `conetrace rendr x.nff` meant a command; `conetrace scene.nff`, the commonest slip,
    // meant render.
    const std::string first = argc > 1 ? argv[1] : "";
    if (!first.empty() && first[0] != '-' && first != "render" && first != "compare") {
      const std::string command = ct::io::closest_name(first, {"render", "compare"});
      if (!command.empty() && !std::filesystem::exists(first))
        std::fprintf(stderr, "conetrace: unknown command '%s': did you mean '%s'?\n", first.c_str(), command.c_str());
      else
        std::fprintf(stderr, "Did you mean: %s render %s ...?\n", argv[0], first.c_str());
    }
    return 2;  // every bad input exits 2
  }
  ct::cli::install_interrupt_handlers();
  try {
    if (app.got_subcommand("render")) return ct::cli::run_render(render, argv[0]);
    if (app.got_subcommand("compare")) return ct::cli::run_compare(compare);
  } catch (const ct::SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const ct::cli::UsageError& e) {
    std::fprintf(stderr, "conetrace: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conetrace: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
