#include "app/run/figure_catalog.h"

#include "app/run/tick_sinks.h"

namespace teleop::app {

const std::vector<std::string>& FigureCatalog() {
  static const std::vector<std::string> catalog = [] {
    std::vector<std::string> names;
    for (const std::vector<std::string>* sink :
         {&ClockSink::FigureNames(), &MetricsSink::FigureNames(), &SeikoSink::FigureNames(),
          &VideoSink::FigureNames(), &DeviceSink::FigureNames(), &TelemetrySink::FigureNames()}) {
      names.insert(names.end(), sink->begin(), sink->end());
    }
    return names;
  }();
  return catalog;
}

}  // namespace teleop::app
