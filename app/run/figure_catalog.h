#pragma once
/// Every summary figure a run can write: the union of the figures the tick sinks declare
/// (app/run/tick_sinks.h), in summary order. `expect:` accepts exactly these names
/// (app/scenario/scenario_loader.cc).

#include <string>
#include <vector>

namespace teleop::app {

const std::vector<std::string>& FigureCatalog();

}  // namespace teleop::app
