// `rasterproof targets [--json]`: every target this build can render on, with its precision
// profile and supported features: the reference pipeline, each Vulkan physical device the loader
// reports (the default `vulkan` target is the lavapipe one; `vulkan:NAME` picks another), each
// OpenGL driver (`gl:softpipe`, `gl:llvmpipe`, `gl:zink`; `gl` is llvmpipe) with its GL version,
// renderer string and queries, or why it does not start, and how to spell an exec target. Exit
// codes: 0 listed (a machine without Vulkan or EGL lists no devices and says why); 3 internal error.
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "oracles/profile.hpp"
#include "targets/exec_target.hpp"
#include "targets/gl_target.hpp"
#include "targets/target.hpp"
#include "targets/vulkan_target.hpp"

namespace rasterproof::cli {

namespace {

nlohmann::json profile_json(const oracles::PrecisionProfile& p, const scene::FeatureSet& f) {
  // The exec protocol's describe document carries exactly these fields.
  return nlohmann::json::parse(targets::describe_json(p.name, p, f));
}

void print_profile(const oracles::PrecisionProfile& p, const scene::FeatureSet& f) {
  const nlohmann::json j = profile_json(p, f)["profile"];
  std::cout << "  profile:";
  for (auto it = j.begin(); it != j.end(); ++it) std::cout << " " << it.key() << "=" << it.value().dump();
  std::cout << "\n  features (" << f.size() << "): " << f.to_string() << "\n";
}

}  // namespace

void register_targets(CLI::App& app, int& exit_code) {
  auto json = std::make_shared<bool>(false);
  CLI::App* sub =
      app.add_subcommand("targets",
                         "List the targets, Vulkan devices and OpenGL drivers with their precision profiles "
                         "and features");
  sub->add_flag("--json", *json, "Print JSON instead of text");
  sub->callback([json, &exit_code] {
    targets::ReferenceTarget ref;
    std::string verr;
    const auto devices = targets::list_vulkan_devices(verr);
    const auto drivers = targets::list_gl_drivers();
    if (*json) {
      nlohmann::json out;
      out["reference"] = profile_json(ref.profile(), ref.supported_features());
      out["vulkan"] = nlohmann::json::array();
      for (const auto& d : devices) {
        nlohmann::json j = profile_json(d.profile, d.features);
        j["index"] = d.index;
        j["device"] = d.name;
        j["driver"] = d.driver_name;
        j["default"] = d.lavapipe;
        j["spelling"] = d.lavapipe ? "vulkan" : "vulkan:" + std::to_string(d.index);
        for (const auto& [k, v] : d.limits) j["limits"][k] = v;
        out["vulkan"].push_back(j);
      }
      if (!verr.empty()) out["vulkan_error"] = verr;
      out["gl"] = nlohmann::json::array();
      for (const auto& d : drivers) {
        nlohmann::json j;
        if (d.info) {
          j = profile_json(d.info->profile, d.info->features);
          j["version"] = d.info->version;
          j["renderer"] = d.info->renderer;
          for (const auto& [k, v] : d.info->limits) j["limits"][k] = v;
        } else {
          j["error"] = d.error;
        }
        j["driver"] = d.driver;
        j["spelling"] = "gl:" + d.driver;
        j["default"] = d.driver == "llvmpipe";
        out["gl"].push_back(j);
      }
      out["exec"] = "exec:COMMAND (docs/exec-protocol.md)";
      std::cout << out.dump(2) << "\n";
      exit_code = 0;
      return;
    }
    std::cout << "reference\n";
    print_profile(ref.profile(), ref.supported_features());
    std::cout << "  faults: --inject NAME (`rasterproof faults`)\n";
    if (devices.empty()) std::cout << "vulkan: none (" << verr << ")\n";
    for (const auto& d : devices) {
      std::cout << (d.lavapipe ? "vulkan  (default: lavapipe)" : "vulkan:" + std::to_string(d.index)) << "  device "
                << d.index << ": " << d.name << "\n";
      for (const auto& [k, v] : d.limits) std::cout << "  " << k << ": " << v << "\n";
      print_profile(d.profile, d.features);
    }
    for (const auto& d : drivers) {
      std::cout << "gl:" << d.driver << (d.driver == "llvmpipe" ? "  (default: gl)" : "");
      if (!d.info) {
        std::cout << "  unavailable: " << d.error << "\n";
        continue;
      }
      std::cout << "  OpenGL " << d.info->version << ", renderer " << d.info->renderer << "\n";
      for (const auto& [k, v] : d.info->limits) std::cout << "  " << k << ": " << v << "\n";
      print_profile(d.info->profile, d.info->features);
    }
    std::cout << "exec:COMMAND\n  any program speaking docs/exec-protocol.md (`COMMAND describe` "
                 "reports its profile and features)\n";
    exit_code = 0;
  });
}

}  // namespace rasterproof::cli
