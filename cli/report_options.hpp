// What the commands that write an HTML report share (cli/report_cmd.cpp): this program's path
// (the report's workers run it) and the spelling of --render.
#pragma once

#include <string>

#include "gate/report.hpp"

namespace rasterproof::cli {

std::string self_program();
// "failing", "all" or "none"; false for anything else.
bool parse_render(const std::string& s, gate::ReportRender& r);

}  // namespace rasterproof::cli
