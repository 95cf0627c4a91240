# HTML reports. Plotly and the page template are embedded into the library at build time, so the CLI writes
# self-contained reports wherever it runs. Plotly comes from node_modules (scripts/install-deps.sh runs npm ci);
# nothing is downloaded here.
set(DECONFLICT_PLOTLY_JS "${PROJECT_SOURCE_DIR}/node_modules/plotly.js-dist-min/plotly.min.js"
    CACHE FILEPATH "plotly.min.js to embed into HTML reports (from npm: plotly.js-dist-min, pinned in package-lock.json)")

add_executable(deconflict_embed_files tools/embed_files.cpp)
target_link_libraries(deconflict_embed_files PRIVATE deconflict_options)

set(web_dir "${PROJECT_SOURCE_DIR}/web")
set(assets_cpp "${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp")
set(asset_args kTemplateHtml=${web_dir}/report.html kReportJs=${web_dir}/report.js kReportCss=${web_dir}/report.css
               kSnapshotJs=${web_dir}/snapshot.js)
set(asset_files ${web_dir}/report.html ${web_dir}/report.js ${web_dir}/report.css ${web_dir}/snapshot.js)
# The sweep and degrade pages (sweep_page.cpp).
list(APPEND asset_args kSweepHtml=${web_dir}/sweep.html kSweepJs=${web_dir}/sweep.js kSweepCss=${web_dir}/sweep.css)
list(APPEND asset_files ${web_dir}/sweep.html ${web_dir}/sweep.js ${web_dir}/sweep.css)
# The swarm page (swarm_page.cpp, in sweep.html), and what every page shares: web/page.js (its status, error
# plumbing and helpers) and web/page_head.html (the document's head and the page header's title).
list(APPEND asset_args kSwarmJs=${web_dir}/swarm.js kSwarmCss=${web_dir}/swarm.css kPageJs=${web_dir}/page.js
                       kPageHeadHtml=${web_dir}/page_head.html)
list(APPEND asset_files ${web_dir}/swarm.js ${web_dir}/swarm.css ${web_dir}/page.js ${web_dir}/page_head.html)
if(EXISTS "${DECONFLICT_PLOTLY_JS}")
  list(APPEND asset_args kPlotlyJs=${DECONFLICT_PLOTLY_JS})
  list(APPEND asset_files ${DECONFLICT_PLOTLY_JS})
  set(have_plotly 1)
else()
  # Others can still build and test; writeReport then fails with a message saying how to fix it.
  message(WARNING "deconflict: ${DECONFLICT_PLOTLY_JS} not found; reports will be unavailable. "
                  "Run scripts/install-deps.sh (npm ci) and reconfigure.")
  set(have_plotly 0)
endif()
set(DECONFLICT_HAVE_PLOTLY ${have_plotly} PARENT_SCOPE)

add_custom_command(OUTPUT ${assets_cpp}
  COMMAND deconflict_embed_files ${assets_cpp} deconflict::report::assets ${asset_args}
  DEPENDS deconflict_embed_files ${asset_files}
  COMMENT "Embedding Plotly and the report template"
  VERBATIM)

# Runs are read back with io's trace reader (shared with the .daa export).
deconflict_layer(report SOURCES ${assets_cpp} USES deconflict_io nlohmann_json::nlohmann_json)
target_compile_definitions(deconflict_report PRIVATE DECONFLICT_HAVE_PLOTLY=${have_plotly})
