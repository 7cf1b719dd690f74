#include "app/study/study_report.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/build_info.h"
#include "app/report/atomic_file.h"
#include "app/report/html_report.h"
#include "app/report/markup_escape.h"
#include "app/report/report_assets.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw OutputError(path + ": cannot open for the study report");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// RFC 4648 base64, for the plots' data: URIs
std::string Base64(const std::string& bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += i + 1 < bytes.size() ? kAlphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

int StatusRank(RunStatus status) {
  switch (status) {
    case RunStatus::kError:
      return 0;
    case RunStatus::kFailed:
      return 1;
    case RunStatus::kOk:
      return 2;
  }
  return 2;
}

std::string Cell(const std::string& text, const std::string& cls = "") {
  return "<td" + (cls.empty() ? "" : " class=\"" + cls + "\"") + ">" + EscapeMarkup(text) + "</td>";
}

// The table: the first kFirstRows rows as HTML (what a browser without script shows), and every
// row as JSON, which study_report.js sorts and shows a page at a time: a 10,000-run study with
// 50 figures would otherwise be half a million cells for the browser to lay out.
constexpr std::size_t kFirstRows = 200;

std::string TableHtml(const ResultsTable& table, const std::string& root) {
  std::vector<std::string> columns{"id", "scenario", "seed"};
  columns.insert(columns.end(), table.varied_keys.begin(), table.varied_keys.end());
  columns.insert(columns.end(), {"status", "message"});
  columns.insert(columns.end(), table.figure_names.begin(), table.figure_names.end());
  columns.push_back("wall_s");
  const std::size_t status_column = 3 + table.varied_keys.size();
  std::string html =
      "<div class=\"pager\" id=\"pager\"></div>\n"
      "<div class=\"results-wrap\"><table class=\"results\" id=\"results\"><thead><tr>";
  std::string json = "{\"columns\":[";
  for (std::size_t c = 0; c < columns.size(); ++c) {
    html += "<th>" + EscapeMarkup(columns[c]) + "</th>";
    json += (c ? "," : "") + JsonStringInHtml(columns[c]);
  }
  html += "</tr></thead>\n<tbody>\n";
  json += "],\"status\":" + std::to_string(status_column) + ",\"rows\":[";
  // failures first, each group in run order
  std::vector<std::size_t> order(table.runs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&table](std::size_t a, std::size_t b) {
    return StatusRank(table.runs[a].status) < StatusRank(table.runs[b].status);
  });
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    const RunRecord& run = table.runs[order[rank]];
    std::vector<std::string> cells{run.id, run.scenario, run.seed};
    cells.insert(cells.end(), run.varied.begin(), run.varied.end());
    cells.insert(cells.end(), {RunStatusName(run.status), run.message});
    for (const std::string& name : table.figure_names) {
      const NamedFigure* f = run.Find(name);
      cells.push_back(f != nullptr && f->value ? FormatFigure(*f->value) : "");
    }
    cells.push_back(run.wall_s ? FormatFigure(*run.wall_s) : "");
    const std::string link = "runs/" + run.id + "/" + ReportFileName();
    std::error_code error;
    const bool linked = fs::exists(root + "/" + link, error);
    json += std::string(rank ? "," : "") + "[" + (linked ? "1" : "0");
    for (const std::string& cell : cells) json += "," + JsonStringInHtml(cell);
    json += "]";
    if (rank >= kFirstRows) continue;
    html += "<tr class=\"run-" + cells[status_column] + "\">";
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (c == 0 && linked) {
        html += "<td><a href=\"" + EscapeMarkup(link) + "\">" + EscapeMarkup(run.id) + "</a></td>";
      } else {
        const bool number = c == 2 || c > status_column + 1;
        html += Cell(cells[c], number ? "num" : "");
      }
    }
    html += "</tr>\n";
  }
  html += "</tbody></table></div>\n";
  if (order.size() > kFirstRows) {
    html += "<noscript><p>The first " + std::to_string(kFirstRows) + " of " +
            std::to_string(order.size()) + " runs; every run is in results.csv.</p></noscript>\n";
  }
  json += "]}";
  return html + "<script type=\"application/json\" id=\"study-data\">" + json + "</script>\n";
}

std::string PlotsHtml(const std::string& root) {
  std::vector<fs::path> pngs;
  std::error_code error;
  for (fs::directory_iterator it(root + "/plots", error), end; !error && it != end;
       it.increment(error)) {
    if (it->path().extension() == ".png") pngs.push_back(it->path());
  }
  std::sort(pngs.begin(), pngs.end());
  if (pngs.empty()) return "<p>The study draws no plots (no plot: entries).</p>\n";
  std::string html = "<div class=\"plots\">\n";
  for (const fs::path& png : pngs) {
    const std::string name = png.filename().string();
    html += "<figure><img alt=\"" + EscapeMarkup(name) + "\" src=\"data:image/png;base64," +
            Base64(ReadText(png.string())) + "\"><figcaption>plots/" + EscapeMarkup(name) +
            "</figcaption></figure>\n";
  }
  return html + "</div>\n";
}

}  // namespace

std::string StudyReportHtml(const Study& study, const ResultsTable& table, const std::string& root,
                            const std::string& date) {
  std::size_t ok = 0, failed = 0, errors = 0;
  for (const RunRecord& r : table.runs) {
    ok += r.status == RunStatus::kOk;
    failed += r.status == RunStatus::kFailed;
    errors += r.status == RunStatus::kError;
  }
  std::string html = HtmlPageStart(study.name + " — teleop study report");
  html +=
      "<script>window.teleopReport={charts:0,rendered:0,errors:[]};"
      "window.addEventListener('error',function(e){window.teleopReport.errors.push(String(e."
      "message||e));});</script>\n";
  html += "<header><h1>Study " + EscapeMarkup(study.name) + "</h1>\n<p class=\"meta\">teleop " +
          EscapeMarkup(BuildVersion()) + " (commit <code>" + EscapeMarkup(BuildCommit()) +
          "</code>) · report written " + EscapeMarkup(date.empty() ? UtcNow() : date) + "</p>\n";
  html +=
      "<nav><a href=\"#results-section\">results</a> <a href=\"#plots\">plots</a> "
      "<a href=\"#study\">study</a> <a href=\"results.csv\">results.csv</a></nav></header>\n";
  html += "<main>\n<section id=\"results-section\"><h2>Results</h2>\n<p class=\"verdict " +
          std::string(failed + errors == 0 ? "ok" : "fail") + "\">" +
          std::to_string(table.runs.size()) + (table.runs.size() == 1 ? " run: " : " runs: ") +
          std::to_string(ok) + " ok, " + std::to_string(failed) + " failed, " +
          std::to_string(errors) + (errors == 1 ? " error" : " errors") + ".</p>\n";
  html +=
      "<p class=\"help\">Failures first; click a header to sort by it (again to reverse). "
      "A run's id links to its report.</p>\n";
  html += TableHtml(table, root) + "</section>\n";
  html += "<section id=\"plots\"><h2>Plots</h2>\n" + PlotsHtml(root) + "</section>\n";
  html += "<section id=\"study\"><h2>Study</h2>\n";
  if (!study.source_path.empty()) {
    html += "<details open><summary>" + EscapeMarkup(study.source_path) + "</summary>\n<pre>" +
            EscapeMarkup(ReadText(study.source_path)) + "</pre></details>\n";
  } else {
    html += "<p>A suite of scenario files, each run as it is:</p>\n<ul>\n";
    for (const std::string& s : study.scenarios)
      html += "<li><code>" + EscapeMarkup(s) + "</code></li>\n";
    html += "</ul>\n";
  }
  std::string options;
  for (const StudyValue& v : study.set) options += " --set " + v.text;
  if (!options.empty()) {
    html += "<p>Set in every run (the study's set: and --set): <code>" + EscapeMarkup(options) +
            "</code></p>\n";
  }
  html += "</section>\n</main>\n<script>\n";
  html += StudyReportJs();
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

void WriteStudyReport(const Study& study, const ResultsTable& table, const std::string& root) {
  WriteFileAtomically(root + "/" + ReportFileName(), StudyReportHtml(study, table, root));
}

}  // namespace teleop::app
