#pragma once
/// The files a report page inlines, embedded in the binary at build time (app/CMakeLists.txt runs
/// app/report/embed_assets.cmake over them), so `teleop` needs no asset at run time and each
/// report.html is one self-contained file:
///   ChartJs()        Chart.js 3 (Debian's libjs-chart.js, chart.min.js, found at configure time)
///   ReportCss()      app/report/report_page/report.css, the style of run and study reports
///   RunReportJs()    app/report/report_page/run_report.js, the run report's charts
///   StudyReportJs()  app/report/report_page/study_report.js, the study table's sorting

#include <string_view>

namespace teleop::app {

std::string_view ChartJs();
std::string_view ReportCss();
std::string_view RunReportJs();
std::string_view StudyReportJs();

}  // namespace teleop::app
