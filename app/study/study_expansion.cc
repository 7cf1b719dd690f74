#include "app/study/study_expansion.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "app/run/figure_catalog.h"
#include "app/run/scenario_inputs_check.h"
#include "app/study/study_loader.h"

namespace teleop::app {
namespace {

// one element of a factor: the values it sets, in order
using Element = std::vector<std::pair<std::string, StudyValue>>;

// the factors of the product, each a non-empty list of elements (absent: one empty element)
struct Factors {
  std::vector<Element> grid, list, random, seeds;
};

std::string KeyOf(const std::string& assignment) {
  return assignment.substr(0, assignment.find('='));
}

// u in [0, 1) from the top 53 bits of one 64-bit word
double Unit(std::mt19937_64& engine) { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }

std::vector<Element> RandomElements(const RandomSpec& random) {
  std::vector<Element> samples;
  std::mt19937_64 engine(random.seed);
  for (int i = 0; i < random.n; ++i) {
    Element sample;
    const std::string where = "random sample " + std::to_string(i) + ": ";
    for (const RandomAxis& axis : random.axes) {
      const double u = Unit(engine);
      StudyValue value{"", axis.prefix + where};
      switch (axis.kind) {
        case RandomKind::kUniform:
          value.text = ShortestDouble(axis.lo + (axis.hi - axis.lo) * u);
          break;
        case RandomKind::kLogUniform:
          value.text = ShortestDouble(
              std::exp(std::log(axis.lo) + (std::log(axis.hi) - std::log(axis.lo)) * u));
          break;
        case RandomKind::kChoice: {
          const std::size_t k = axis.choices.size();
          const std::size_t pick =
              std::min(static_cast<std::size_t>(u * static_cast<double>(k)), k - 1);
          value.text = axis.choices[pick].text;
          break;
        }
      }
      sample.emplace_back(axis.key, value);
    }
    samples.push_back(sample);
  }
  return samples;
}

// the grid's cartesian product, the last axis fastest
std::vector<Element> GridElements(const std::vector<GridAxis>& grid) {
  std::vector<Element> product{Element{}};
  for (const GridAxis& axis : grid) {
    std::vector<Element> next;
    next.reserve(product.size() * axis.values.size());
    for (const Element& e : product) {
      for (const StudyValue& v : axis.values) {
        next.push_back(e);
        next.back().emplace_back(axis.key, v);
      }
    }
    product = std::move(next);
  }
  return product;
}

// Refuses a key set by two sources (or twice by one): the message names the second.
void CheckKeysOnce(const Study& study) {
  std::map<std::string, std::string> owner;  // key → source name
  const auto claim = [&owner](const std::string& key, const std::string& source,
                              const std::string& prefix) {
    const auto [it, fresh] = owner.emplace(key, source);
    if (!fresh && it->second == source) {
      throw StudyError(prefix + key + ": set twice by " + source + "; expected each key once");
    }
    if (!fresh) {
      throw StudyError(prefix + key + ": set by " + it->second + " and by " + source +
                       "; expected one source for each key");
    }
  };
  for (const StudyValue& s : study.set) {
    claim(KeyOf(s.text), s.prefix == "--set " ? "--set" : "set", s.prefix);
  }
  for (const GridAxis& axis : study.grid) {
    claim(axis.key, "grid", axis.values.front().prefix);
  }
  std::set<std::string> list_keys;
  for (const ListEntry& entry : study.list) {
    std::set<std::string> in_entry;
    for (const auto& [key, value] : entry.values) {
      if (!in_entry.insert(key).second) {
        throw StudyError(value.prefix + key + ": set twice in one list entry");
      }
      if (list_keys.insert(key).second) claim(key, "list", value.prefix);
    }
  }
  for (const RandomAxis& axis : study.random.axes) claim(axis.key, "random", axis.prefix);
  if (!study.seeds.empty()) claim("seed", "seeds", study.seeds_prefix);
}

Factors BuildFactors(const Study& study) {
  Factors f;
  f.grid = GridElements(study.grid);
  for (const ListEntry& entry : study.list) f.list.push_back(entry.values);
  if (f.list.empty()) f.list.emplace_back();
  f.random = RandomElements(study.random);
  if (f.random.empty()) f.random.emplace_back();
  for (const unsigned seed : study.seeds) {
    f.seeds.push_back({{"seed", {std::to_string(seed), study.seeds_prefix}}});
  }
  if (f.seeds.empty()) f.seeds.emplace_back();
  return f;
}

// keys of `elements` that take two or more values (absent counts as a value), in first order
void AddVaried(const std::vector<Element>& elements, std::vector<std::string>* keys) {
  std::vector<std::string> order;
  std::map<std::string, std::set<std::string>> values;
  for (const Element& e : elements) {
    for (const auto& [key, value] : e) {
      if (values.emplace(key, std::set<std::string>{}).second) order.push_back(key);
      values[key].insert(value.text);
    }
  }
  for (const std::string& key : order) {
    std::size_t present = 0;
    for (const Element& e : elements) {
      present +=
          std::any_of(e.begin(), e.end(), [&key](const auto& kv) { return kv.first == key; });
    }
    if (values[key].size() > 1 || present < elements.size()) keys->push_back(key);
  }
}

// every plot's x is a varied key or one of the study's figures, its y and by varied keys
void CheckPlots(const Study& study, const std::vector<std::string>& varied) {
  const auto varies = [&varied](const std::string& key) {
    return std::find(varied.begin(), varied.end(), key) != varied.end();
  };
  std::string list;
  for (const std::string& k : varied) list += (list.empty() ? "" : ", ") + k;
  if (list.empty()) list = "none";
  const std::vector<std::string>& figures = study.figures.empty() ? FigureCatalog() : study.figures;
  for (const StudyPlot& plot : study.plots) {
    const std::string at = plot.prefix + "plot: ";
    const bool x_figure =
        !varies(plot.x) && std::find(figures.begin(), figures.end(), plot.x) != figures.end();
    if (!varies(plot.x) && !x_figure) {
      throw StudyError(at + plot.x + " does not vary in this study and is not one of its figures" +
                       " (varied: " + list + ")");
    }
    if (!plot.y.empty() && !varies(plot.y)) {
      throw StudyError(at + plot.y + " does not vary in this study (varied: " + list + ")");
    }
    if (!plot.y.empty() && x_figure) {
      throw StudyError(at + "a heatmap's x must be a varied key, not the figure " + plot.x);
    }
    if (!plot.by.empty() && !x_figure) {
      throw StudyError(at + "by: is for x a figure (against the varied key " + plot.x +
                       " there is a line per value of the other varied keys already)");
    }
    if (!plot.by.empty() && !varies(plot.by)) {
      throw StudyError(at + plot.by + " does not vary in this study (varied: " + list + ")");
    }
  }
}

std::string Padded(std::size_t index, std::size_t width) {
  std::string id = std::to_string(index);
  return std::string(width > id.size() ? width - id.size() : 0, '0') + id;
}

}  // namespace

std::vector<std::string> Assignments(const StudyRun& run) {
  std::vector<std::string> out;
  out.reserve(run.overrides.size());
  for (const SourcedOverride& o : run.overrides) out.push_back(o.assignment);
  return out;
}

std::vector<std::string> VariedKeys(const Study& study) {
  const Factors f = BuildFactors(study);
  std::vector<std::string> keys;
  AddVaried(f.grid, &keys);
  AddVaried(f.list, &keys);
  AddVaried(f.random, &keys);
  if (study.seeds.size() > 1) keys.emplace_back("seed");
  if (study.scenarios.size() > 1) keys.emplace_back("scenario");
  return keys;
}

std::vector<StudyRun> ExpandStudy(const Study& study) {
  CheckKeysOnce(study);
  const std::vector<std::string> varied = VariedKeys(study);
  CheckPlots(study, varied);
  const Factors f = BuildFactors(study);
  const double total = static_cast<double>(study.scenarios.size()) *
                       static_cast<double>(f.grid.size()) * static_cast<double>(f.list.size()) *
                       static_cast<double>(f.random.size()) * static_cast<double>(f.seeds.size());
  if (total > 10e6) {
    throw StudyError((study.source_path.empty() ? std::string("the study") : study.source_path) +
                     ": " + ShortestDouble(total) + " runs; expected at most 10000000");
  }
  const std::size_t width = std::max<std::size_t>(4, std::to_string(std::size_t(total) - 1).size());
  std::vector<SourcedOverride> common;
  for (const StudyValue& s : study.set) common.push_back({s.text, s.prefix});

  std::vector<StudyRun> runs;
  runs.reserve(static_cast<std::size_t>(total));
  for (std::size_t s = 0; s < study.scenarios.size(); ++s) {
    for (const Element& g : f.grid) {
      for (const Element& l : f.list) {
        for (const Element& r : f.random) {
          for (const Element& n : f.seeds) {
            StudyRun run;
            run.index = runs.size();
            run.id = Padded(run.index, width);
            run.scenario = s;
            run.overrides = common;
            for (const Element* e : {&g, &l, &r, &n}) {
              for (const auto& [key, value] : *e) {
                run.overrides.push_back({key + "=" + value.text, value.prefix});
                run.varied.emplace_back(key, value.text);
              }
            }
            runs.push_back(std::move(run));
          }
        }
      }
    }
  }
  return runs;
}

StudyScenarios::StudyScenarios(const Study& study) : paths_(study.scenarios) {
  for (const std::string& path : paths_) texts_.push_back(ReadScenarioFile(path));
}

Scenario StudyScenarios::Load(const StudyRun& run) const {
  return LoadScenarioText(paths_.at(run.scenario), texts_.at(run.scenario), run.overrides);
}

std::vector<CheckedRun> CheckStudyRuns(const Study& study, const std::vector<StudyRun>& runs,
                                       bool render) {
  const StudyScenarios scenarios(study);
  ScenarioInputsChecker checker;
  std::vector<CheckedRun> checked;
  checked.reserve(runs.size());
  for (const StudyRun& run : runs) {
    try {
      const Scenario scenario = scenarios.Load(run);
      // a study runs many runs, several at a time: on one arm or one operator's stylus that is
      // never what anyone means, so the devices stay with `teleop run`
      if (scenario.robot.backend == RobotBackendKind::kHardware) {
        throw ScenarioError(scenarios.Path(run) +
                            ": robot.backend: hardware; a study runs in the simulation "
                            "(run a hardware scenario with teleop run)");
      }
      if (scenario.master.source == MasterSource::kTouch ||
          scenario.master.source == MasterSource::kUdp ||
          scenario.master.source == MasterSource::kMouse) {
        throw ScenarioError(scenarios.Path(run) +
                            ": master.source: a live device; a study runs synthetic or recorded "
                            "stylus motion (run a live scenario with teleop run)");
      }
      if (!std::isfinite(scenario.duration_s)) {
        throw ScenarioError(scenarios.Path(run) +
                            ": duration_s: .inf runs until stopped; a study's runs must end "
                            "(expected a number of seconds)");
      }
      checker.Check(scenario, render);
      checked.push_back({scenario.name, scenario.seed});
    } catch (const ScenarioError& e) {
      throw ScenarioError(std::string(e.what()) + " (run " + run.id + ")");
    }
  }
  return checked;
}

void PrintRunTable(const Study& study, const std::vector<StudyRun>& runs,
                   const std::vector<CheckedRun>& checked, std::ostream& out) {
  out << "study " << study.name << ": " << runs.size() << (runs.size() == 1 ? " run" : " runs")
      << " of " << study.scenarios.size()
      << (study.scenarios.size() == 1 ? " scenario" : " scenarios");
  if (!study.set.empty()) {
    out << ", every run with";
    for (const StudyValue& s : study.set) out << " --set " << s.text;
  }
  out << "\n";
  std::size_t id_width = 2, name_width = 8, seed_width = 4;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    id_width = std::max(id_width, runs[i].id.size());
    name_width = std::max(name_width, checked.at(i).scenario_name.size());
    seed_width = std::max(seed_width, std::to_string(checked.at(i).seed).size());
  }
  const auto pad = [](const std::string& s, std::size_t w) {
    return s + std::string(w > s.size() ? w - s.size() : 0, ' ') + "  ";
  };
  out << pad("id", id_width) << pad("scenario", name_width) << pad("seed", seed_width)
      << "overrides\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::string overrides;
    for (const auto& [key, value] : runs[i].varied) {
      if (key != "seed") overrides += (overrides.empty() ? "" : " ") + key + "=" + value;
    }
    std::string line = pad(runs[i].id, id_width) + pad(checked[i].scenario_name, name_width) +
                       pad(std::to_string(checked[i].seed), seed_width) + overrides;
    line.erase(line.find_last_not_of(' ') + 1);
    out << line << "\n";
  }
}

std::string StudyResolvedYaml(const Study& study, const std::vector<StudyRun>& runs,
                              const std::vector<CheckedRun>& checked) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << study.name;
  out << YAML::Key << "source" << YAML::Value
      << (study.source_path.empty() ? std::string("command line") : study.source_path);
  out << YAML::Key << "runs" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const StudyRun& run = runs[i];
    out << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << YAML::DoubleQuoted << run.id;
    out << YAML::Key << "scenario" << YAML::Value << study.scenarios.at(run.scenario);
    out << YAML::Key << "seed" << YAML::Value << checked.at(i).seed;
    out << YAML::Key << "overrides" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const SourcedOverride& o : run.overrides) out << YAML::DoubleQuoted << o.assignment;
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace teleop::app
