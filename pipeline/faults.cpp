#include "pipeline/faults.hpp"

namespace rasterproof::pipeline {

const std::vector<FaultInfo>& fault_catalogue() {
  static const std::vector<FaultInfo> catalogue = {
#define RP_X(id, name, desc) FaultInfo{Fault::id, name, desc},
      RP_FAULTS(RP_X)
#undef RP_X
  };
  return catalogue;
}

std::optional<Fault> fault_from_name(std::string_view name) {
  for (const FaultInfo& f : fault_catalogue())
    if (f.name == name) return f.fault;
  return std::nullopt;
}

std::string_view fault_name(Fault f) { return fault_catalogue().at(static_cast<std::size_t>(f)).name; }

}  // namespace rasterproof::pipeline
