// `rasterproof goldens check [--suite DIR] [--inject F]...`: render every scene of the suite on
// the reference pipeline and compare with its committed reference images' digests; exit 1 when
// any changed, appeared or went missing (the reference output changed without an update).
// `rasterproof goldens update [--suite DIR]`: the same, then rewrite the changed PNGs and the
// digest file, listing what changed (docs/gate.md, "Updating the goldens").
// Exit codes: 0 unchanged (check) or written (update); 1 changes found (check); 2 bad usage or
// input (a malformed manifest or scene, an unknown fault).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "gate/reference_images.hpp"
#include "gate/suite.hpp"

namespace rasterproof::cli {

namespace {

void print_changes(const gate::ReferenceImagesReport& rep, bool written, std::ostream& out) {
  for (const gate::ImageChange& c : rep.changes) {
    switch (c.kind) {
      case gate::ImageChange::Kind::added: out << "  added    " << c.name << " (" << c.new_digest << ")\n"; break;
      case gate::ImageChange::Kind::removed: out << "  removed  " << c.name << " (was " << c.old_digest << ")\n"; break;
      case gate::ImageChange::Kind::changed:
        out << "  changed  " << c.name << " (" << c.old_digest << " -> " << c.new_digest << "; ";
        if (c.pixels_differ > 0)
          out << c.pixels_differ << " pixel(s) of the colour image differ";
        else if (c.pixels_differ == 0)
          out << "colour image identical: depth, stencil or float bits changed";
        else
          out << "no readable reference PNG to compare";
        out << ")\n";
        break;
    }
  }
  out << rep.scenes << " scene(s), " << rep.changes.size() << " change(s)" << (written ? ", written" : "") << "\n";
}

}  // namespace

void register_goldens(CLI::App& app, int& exit_code) {
  struct Opts {
    std::string suite = "goldens";
    std::vector<std::string> inject;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("goldens", "Check or update the suite's reference images");
  sub->require_subcommand(1);
  for (const bool write : {false, true}) {
    CLI::App* s = sub->add_subcommand(write ? "update" : "check",
                                      write ? "Re-render the reference images and list what changed"
                                            : "Fail when the reference output differs from the reference images");
    s->add_option("--suite", o->suite, "Folder of scenes")->capture_default_str();
    if (!write)
      s->add_option("--inject", o->inject, "Fault of the reference pipeline (shows that check can fail)")
          ->allow_extra_args(false);
    s->callback([o, write, &exit_code] {
      pipeline::FaultSet faults;
      for (const std::string& name : o->inject) {
        const auto f = pipeline::fault_from_name(name);
        if (!f) {
          std::cerr << "rasterproof goldens: unknown fault '" << name << "' (`rasterproof faults` lists them)\n";
          exit_code = 2;
          return;
        }
        faults.add(*f);
      }
      gate::Suite suite;
      std::vector<std::string> errors;
      if (!gate::load_suite(o->suite, suite, errors)) {
        for (const auto& e : errors) std::cerr << "rasterproof goldens: " << e << "\n";
        exit_code = 2;
        return;
      }
      const gate::ReferenceImagesReport rep = gate::compare_reference_images(suite, write, faults);
      for (const auto& e : rep.errors) std::cerr << "rasterproof goldens: " << e << "\n";
      print_changes(rep, write && rep.errors.empty(), std::cout);
      if (!rep.errors.empty())
        exit_code = 2;
      else if (!write && !rep.changes.empty()) {
        std::cout << "the reference output changed: review it and run `rasterproof goldens update` "
                     "(docs/gate.md, \"Updating the goldens\")\n";
        exit_code = 1;
      }
    });
  }
}

}  // namespace rasterproof::cli
