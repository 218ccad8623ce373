// `rasterproof validate SCENE...`: parse and validate scene files; print each scene's name and
// feature set, or every error with its JSON path. Exit 0 when all are valid, 2 otherwise.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "scene/features.hpp"
#include "scene/json.hpp"

namespace rasterproof::cli {

void register_validate(CLI::App& app, int& exit_code) {
  struct Opts {
    std::vector<std::string> files;
    bool quiet = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("validate", "Check scene files; print name and features, or the errors");
  sub->add_option("scenes", o->files, "Scene files (JSON)")->required();
  sub->add_flag("-q,--quiet", o->quiet, "Print only errors");
  sub->callback([o, &exit_code] {
    int bad = 0;
    for (const std::string& f : o->files) {
      scene::LoadResult r = scene::load_scene_file(f);
      if (!r.ok()) {
        ++bad;
        for (const auto& d : r.errors) std::cerr << f << ": " << d.str() << "\n";
        continue;
      }
      if (!o->quiet) {
        const scene::Scene& s = *r.scene;
        std::cout << f << ": ok: " << (s.name.empty() ? "(unnamed)" : s.name) << " (" << s.framebuffer.width << "x"
                  << s.framebuffer.height << ", " << s.draws.size() << " draw" << (s.draws.size() == 1 ? "" : "s")
                  << ")\n"
                  << "  features: " << scene::features(s).to_string() << "\n";
      }
    }
    if (o->files.size() > 1 && !o->quiet) std::cout << (o->files.size() - bad) << " valid, " << bad << " invalid\n";
    exit_code = bad ? 2 : 0;
  });
}

}  // namespace rasterproof::cli
