#pragma once
// One self-contained page: an HTML template filled with its CSS, the embedded Plotly, the page's data and its script
// (the run report's web/report.*, the sweep and degrade pages' web/sweep.*). Private to the report library.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <string_view>

namespace deconflict::report {

/// A page's embedded files.
struct Page {
  std::string_view html, css, script;
  std::string_view snapshot = {};  ///< web/snapshot.js where the template has its marker (the run report)
};

/// The template filled: its first line, <!--DECONFLICT:HEAD-->, by web/page_head.html (every page's head), then the
/// title (HTML-escaped), CSS, Plotly, web/page.js (every template has its marker), the data
/// (escaped for a <script> element) and the script.
/// Throws std::runtime_error when this build has no Plotly to embed.
std::string renderPage(const Page& page, const nlohmann::json& data, const std::string& title);

/// Writes a page's bytes, creating the parent directory; throws std::runtime_error naming the file.
void writePage(const std::filesystem::path& path, const std::string& bytes);

}  // namespace deconflict::report
