#include "app/run/figure_catalog.h"

#include "app/run/tick_sinks.h"

namespace teleop::app {
namespace {

std::string Group(const std::string& name) {
  const std::size_t dot = name.find('.');
  return dot == std::string::npos ? std::string() : name.substr(0, dot);
}

const std::string& NameOf(const std::string& name) { return name; }
const std::string& NameOf(const std::pair<std::string, double>& figure) { return figure.first; }

template <typename Item>
void AddGrouped(const std::vector<Item>& items, std::vector<Item>* into) {
  for (const Item& item : items) {
    const std::string group = Group(NameOf(item));
    auto at = into->end();
    if (!group.empty()) {
      for (auto it = into->begin(); it != into->end(); ++it) {
        if (Group(NameOf(*it)) == group) at = it + 1;
      }
    }
    into->insert(at, item);
  }
}

}  // namespace

void AddFigures(const Figures& figures, Figures* into) { AddGrouped(figures, into); }

void AddFigureNames(const std::vector<std::string>& names, std::vector<std::string>* into) {
  AddGrouped(names, into);
}

const std::vector<std::string>& FigureCatalog() {
  static const std::vector<std::string> catalog = [] {
    std::vector<std::string> names;
    for (const std::vector<std::string>* sink :
         {&ClockSink::FigureNames(), &MetricsSink::FigureNames(), &InteractionSink::FigureNames(),
          &SeikoSink::FigureNames(), &VideoSink::FigureNames(), &DeviceSink::FigureNames(),
          &TelemetrySink::FigureNames(), &ViewerSink::FigureNames()}) {
      AddFigureNames(*sink, &names);
    }
    return names;
  }();
  return catalog;
}

}  // namespace teleop::app
