#include "app/report/report_assets.h"

#include <cstddef>

namespace teleop::app {
namespace assets {
// defined in the generated report_assets_data.cc
extern const char kChartJs[];
extern const std::size_t kChartJsSize;
extern const char kReportCss[];
extern const std::size_t kReportCssSize;
extern const char kRunReportJs[];
extern const std::size_t kRunReportJsSize;
extern const char kStudyReportJs[];
extern const std::size_t kStudyReportJsSize;
}  // namespace assets

std::string_view ChartJs() { return {assets::kChartJs, assets::kChartJsSize}; }
std::string_view ReportCss() { return {assets::kReportCss, assets::kReportCssSize}; }
std::string_view RunReportJs() { return {assets::kRunReportJs, assets::kRunReportJsSize}; }
std::string_view StudyReportJs() { return {assets::kStudyReportJs, assets::kStudyReportJsSize}; }

}  // namespace teleop::app
