// The files of the dashboard's page (tools/smx/dashboard/), built into smx by tools/CMakeLists.txt.
#pragma once

namespace smx::cli {

extern const char* const kDashboardIndexHtml;
extern const char* const kDashboardAppJs;
extern const char* const kDashboardStyleCss;

}  // namespace smx::cli
