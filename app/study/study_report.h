#pragma once
/// report.html of a study (in its results folder, beside results.csv): one page that shows
///   - the study's name, the version and commit of the binary, the date, the runs' counts;
///   - the results table, a row per run: id (linked to runs/<id>/report.html when that file
///     exists), scenario, seed, the varied keys, status, message, every figure; the failures first
///     (errors, then failed, then ok, each in run order); a click on a header sorts by it;
///   - the study's plots (every PNG in plots/, inlined as data: URIs, so the page and its plots
///     can be passed on alone; only the links to the runs need the folder);
///   - the study file's text (for a suite, its scenario files).
/// Its script sets window.teleopReport = {charts: 0, rendered: 0, errors: [...], table: true,
/// sortBy(column)} for a test in a browser.

#include <string>

#include "app/study/results_table.h"
#include "app/study/study.h"

namespace teleop::app {

/// The page's text. `root` is the results folder (its plots/ and runs/ are looked at); `date` as
/// shown, "" : now (UTC). Throws OutputError naming a plot or the study file it cannot read.
std::string StudyReportHtml(const Study& study, const ResultsTable& table, const std::string& root,
                            const std::string& date = "");

/// Writes StudyReportHtml to <root>/report.html atomically. Throws OutputError.
void WriteStudyReport(const Study& study, const ResultsTable& table, const std::string& root);

}  // namespace teleop::app
