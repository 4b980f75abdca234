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

#include "core/source_loc.h"
#include "tools/conetrace/commands.h"
#include "tools/conetrace/interrupt.h"

namespace {

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The command a word within two edits of it meant (a typo), or "".
std::string nearest_command(const std::string& word) {
  std::string best;
  size_t best_distance = 3;
  for (const char* command : {"render", "compare"}) {
    const size_t d = edit_distance(word, command);
    if (d < best_distance) {
      best = command;
      best_distance = d;
    }
  }
  return best;
}

}  // namespace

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
      const std::string command = nearest_command(first);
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
