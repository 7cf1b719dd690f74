#pragma once
/// Every summary figure a run can write: the union of the figures the tick sinks declare
/// (app/run/tick_sinks.h), in summary order. `expect:` accepts exactly these names
/// (app/scenario/scenario_loader.cc).

#include <string>
#include <vector>

#include "app/run/run_metrics.h"

namespace teleop::app {

const std::vector<std::string>& FigureCatalog();

/// Adds `figures` to *into with their groups kept together (the group: the name up to its first
/// dot): a figure whose group is already in *into goes right after that group's last figure, any
/// other (a new group, or no group) at the end; the order among the added ones is kept. So
/// summary.json, which nests consecutive figures of a group, writes every group once.
void AddFigures(const Figures& figures, Figures* into);
/// The same for names alone (the catalog's order is the summaries').
void AddFigureNames(const std::vector<std::string>& names, std::vector<std::string>* into);

}  // namespace teleop::app
