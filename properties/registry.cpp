#include "properties/harness.hpp"
#include "properties/props.hpp"

namespace rasterproof::properties {

const std::vector<Property>& all_properties() {
  static const std::vector<Property> all = [] {
    std::vector<Property> v;
    for (auto group : {coverage_properties, fragment_properties, attribute_properties, differential_properties}) {
      auto g = group();
      v.insert(v.end(), g.begin(), g.end());
    }
    return v;
  }();
  return all;
}

}  // namespace rasterproof::properties
