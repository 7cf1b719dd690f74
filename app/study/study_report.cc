#include "app/study/study_report.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/build_info.h"
#include "app/report/atomic_file.h"
#include "app/report/html_report.h"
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
  return "<td" + (cls.empty() ? "" : " class=\"" + cls + "\"") + ">" + HtmlEscape(text) + "</td>";
}

std::string TableHtml(const ResultsTable& table, const std::string& root) {
  std::string html =
      "<div class=\"results-wrap\"><table class=\"results\" id=\"results\">"
      "<thead><tr><th>id</th><th>scenario</th><th>seed</th>";
  for (const std::string& key : table.varied_keys) html += "<th>" + HtmlEscape(key) + "</th>";
  html += "<th data-status>status</th><th>message</th>";
  for (const std::string& f : table.figure_names) html += "<th>" + HtmlEscape(f) + "</th>";
  html += "<th>wall_s</th></tr></thead>\n<tbody>\n";
  // failures first, each group in run order
  std::vector<std::size_t> order(table.runs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&table](std::size_t a, std::size_t b) {
    return StatusRank(table.runs[a].status) < StatusRank(table.runs[b].status);
  });
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    const RunRecord& run = table.runs[order[rank]];
    const std::string status = RunStatusName(run.status);
    html += "<tr class=\"run-" + status + "\" data-order=\"" + std::to_string(rank) + "\">";
    const std::string link = "runs/" + run.id + "/" + ReportFileName();
    std::error_code error;
    if (fs::exists(root + "/" + link, error)) {
      html += "<td><a href=\"" + HtmlEscape(link) + "\">" + HtmlEscape(run.id) + "</a></td>";
    } else {
      html += Cell(run.id);
    }
    html += Cell(run.scenario) + Cell(run.seed, "num");
    for (const std::string& v : run.varied) html += Cell(v);
    // sorted by rank, so that a click on status also puts failures first
    html += "<td data-sort=\"" + std::to_string(StatusRank(run.status)) + "\">" +
            HtmlEscape(status) + "</td>" + Cell(run.message);
    for (const std::string& name : table.figure_names) {
      const NamedFigure* f = run.Find(name);
      const bool has = f != nullptr && f->value.has_value();
      html += has ? Cell(FormatFigure(*f->value), "num") : "<td class=\"num\"></td>";
    }
    html += run.wall_s ? Cell(FormatFigure(*run.wall_s), "num") : "<td class=\"num\"></td>";
    html += "</tr>\n";
  }
  html += "</tbody></table></div>\n";
  return html;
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
    html += "<figure><img alt=\"" + HtmlEscape(name) + "\" src=\"data:image/png;base64," +
            Base64(ReadText(png.string())) + "\"><figcaption>plots/" + HtmlEscape(name) +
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
  html += "<header><h1>Study " + HtmlEscape(study.name) + "</h1>\n<p class=\"meta\">teleop " +
          HtmlEscape(BuildVersion()) + " (commit <code>" + HtmlEscape(BuildCommit()) +
          "</code>) · report written " + HtmlEscape(date.empty() ? UtcNow() : date) + "</p>\n";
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
    html += "<details open><summary>" + HtmlEscape(study.source_path) + "</summary>\n<pre>" +
            HtmlEscape(ReadText(study.source_path)) + "</pre></details>\n";
  } else {
    html += "<p>A suite of scenario files, each run as it is:</p>\n<ul>\n";
    for (const std::string& s : study.scenarios)
      html += "<li><code>" + HtmlEscape(s) + "</code></li>\n";
    html += "</ul>\n";
  }
  std::string options;
  for (const StudyValue& v : study.set) options += " --set " + v.text;
  if (!options.empty()) {
    html += "<p>Set in every run (the study's set: and --set): <code>" + HtmlEscape(options) +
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
