#pragma once
// Files embedded into the library at build time (see CMakeLists.txt and tools/embed_files.cpp).
#include <string_view>

namespace deconflict::report::assets {
extern const std::string_view kTemplateHtml;  // web/report.html
extern const std::string_view kReportJs;      // web/report.js
extern const std::string_view kReportCss;     // web/report.css
extern const std::string_view kSnapshotJs;    // web/snapshot.js, the time-slider view of every aircraft
extern const std::string_view kSweepHtml;     // web/sweep.html: the sweep, degrade and swarm pages
extern const std::string_view kSweepJs;       // web/sweep.js
extern const std::string_view kSweepCss;      // web/sweep.css
extern const std::string_view kSwarmJs;       // web/swarm.js
extern const std::string_view kSwarmCss;      // web/swarm.css
extern const std::string_view kPageJs;        // web/page.js: every page's status object and error plumbing
extern const std::string_view kPageHeadHtml;  // web/page_head.html: every page's head, to its header's title
#if DECONFLICT_HAVE_PLOTLY
extern const std::string_view kPlotlyJs;  // node_modules/plotly.js-dist-min/plotly.min.js
#endif
}  // namespace deconflict::report::assets
