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

// the names of the figures each sink reports, defined here (not beside the sinks, which need
// MuJoCo) so that the catalog links without the simulator: the loaders use it, and so do their
// fuzz targets (tests/fuzz/CMakeLists.txt)
const std::vector<std::string>& ClockSink::FigureNames() {
  static const std::vector<std::string> names = {"ticks", "wall_s", "real_time_factor"};
  return names;
}

const std::vector<std::string>& TelemetrySink::FigureNames() {
  static const std::vector<std::string> names = {"telemetry.sent", "telemetry.dropped"};
  return names;
}

const std::vector<std::string>& VideoSink::FigureNames() {
  static const std::vector<std::string> names = {"render.frames", "render.fps"};
  return names;
}

const std::vector<std::string>& ViewerSink::FigureNames() {
  static const std::vector<std::string> names = {"viewer.frames", "viewer.fps", "viewer.paused_s"};
  return names;
}

const std::vector<std::string>& Session::DeviceFigureNames() {
  static const std::vector<std::string> names = {
      "udp.received", "udp.accepted", "udp.malformed", "udp.out_of_order", "udp.stale", "udp.empty",
      "udp.receive_errors", "udp.forces_sent", "udp.send_errors",
      // the real arm's bus (DynamixelRobotCounters, DxlBusCounters)
      "dynamixel.state_reads", "dynamixel.missed_reads", "dynamixel.retries", "dynamixel.bad_crc",
      "dynamixel.timeouts", "dynamixel.wrong_id", "dynamixel.malformed", "dynamixel.away",
      "dynamixel.restarts", "dynamixel.longest_away_s", "pacer.overruns", "pacer.realtime"};
  return names;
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
