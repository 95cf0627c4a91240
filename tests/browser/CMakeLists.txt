# Browser tests of the HTML report (issues 4 and 20): Playwright (playwright-core from npm) drives Debian's chromium,
# headless. They skip, with a message, only when node_modules is absent; `make test` installs it first. Every one
# also runs check_report.mjs's checks that the page tells the truth as drawn (titles, legends, labels, axes, phase
# shading of every run, colours, the snapshot view at the closest approach).
set(browser_script ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_test.sh)
set(browser_work ${CMAKE_BINARY_DIR}/browser-test)
set(browser_cli $<TARGET_FILE:deconflict_cli>)

# Paper case 1: the four figures of Figure 5 and the phase colouring; screenshot build/report-case1.png.
add_test(NAME report_browser_case1
         COMMAND bash ${browser_script} ${browser_cli} ${PROJECT_SOURCE_DIR} ${browser_work}
                 ${CMAKE_BINARY_DIR}/report-case1.png case1 0 scenarios/paper/case1.yaml -
                 -- --expect-phases nominal,avoiding,holding,recovering --expect-first-alert 7)
# Paper case 6, a 600-s run: the report stays under 10 MB and renders.
add_test(NAME report_browser_case6_long_run
         COMMAND bash ${browser_script} ${browser_cli} ${PROJECT_SOURCE_DIR} ${browser_work}
                 ${CMAKE_BINARY_DIR}/report-case6.png case6 10000000 scenarios/paper/case6.yaml -)
# Paper case 5 avoids from t = 0: its first alert is the start, as summary.json's first_alert_s says.
add_test(NAME report_browser_case5_alert_at_start
         COMMAND bash ${browser_script} ${browser_cli} ${PROJECT_SOURCE_DIR} ${browser_work}
                 ${CMAKE_BINARY_DIR}/report-case5.png case5 0 scenarios/paper/case5.yaml - -- --expect-first-alert 0)
# Case 1 flown by es, none and es-robust in one section, with a paper table: every run's phases, runs by dash,
# d_min labels apart, the x-y plot tight and its legend clear, and the es-robust table of paper.md.
add_test(NAME report_browser_overlay
         COMMAND bash ${browser_script} ${browser_cli} ${PROJECT_SOURCE_DIR} ${browser_work}
                 ${CMAKE_BINARY_DIR}/report-overlay.png overlay 0 scenarios/paper/case1.yaml es,none,es-robust
                 --paper-json @tests/browser/data/paper.json -- --expect-es-robust-table)
# A seed above 2^53 and imperfect sensing: the seed digit for digit, and the snapshot view's reports.
add_test(NAME report_browser_seed_and_sensing
         COMMAND bash ${browser_script} ${browser_cli} ${PROJECT_SOURCE_DIR} ${browser_work}
                 ${CMAKE_BINARY_DIR}/report-seeded.png seeded 0 tests/browser/data/seeded_sensing.yaml -
                 -- --expect-seed 12805174699507327414)
# The page of `deconflict compare`: case 7's table, each strategy's grid as a heat map, parameters as they are.
add_test(NAME report_browser_compare
         COMMAND bash ${browser_script} ${browser_cli} ${PROJECT_SOURCE_DIR} ${browser_work}
                 ${CMAKE_BINARY_DIR}/report-compare.png compare 0 scenarios/paper/case7.yaml
                 compare:es,es-robust,fftc,mvp,orca,none -- --compare)
# Paper case 1 flown with --bands (issue 19): the alert-level strip, and the track compass and vertical-speed tape
# following the time slider, each band drawn as bands.csv has it.
add_test(NAME report_browser_bands
         COMMAND bash ${browser_script} ${browser_cli} ${PROJECT_SOURCE_DIR} ${browser_work}
                 ${CMAKE_BINARY_DIR}/report-bands.png bands 0 scenarios/paper/case1.yaml - -- --expect-bands)
set_tests_properties(report_browser_bands PROPERTIES ENVIRONMENT "RUN_OPTIONS=--bands")
set_tests_properties(report_browser_case1 report_browser_case6_long_run report_browser_case5_alert_at_start
                     report_browser_overlay report_browser_seed_and_sensing report_browser_compare report_browser_bands PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK chromium LABELS browser)
# The sweep and degrade pages (issue 20): rates with Wilson bars, log histograms with the r_safe and near-collision
# lines, the scatter against none, the replay commands and links; the degrade levels as categories.
set(sweep_page_script ${CMAKE_CURRENT_SOURCE_DIR}/run_sweep_page_test.sh)
add_test(NAME report_browser_sweep_page
         COMMAND bash ${sweep_page_script} $<TARGET_FILE:deconflict_cli> ${PROJECT_SOURCE_DIR} ${browser_work} sweep
                 ${CMAKE_BINARY_DIR}/report-sweep.png)
add_test(NAME report_browser_degrade_page
         COMMAND bash ${sweep_page_script} $<TARGET_FILE:deconflict_cli> ${PROJECT_SOURCE_DIR} ${browser_work} degrade
                 ${CMAKE_BINARY_DIR}/report-degrade.png)
set_tests_properties(report_browser_sweep_page report_browser_degrade_page PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK chromium LABELS browser)
# The swarm page (issue 17 section 7): a study of flows runs (es and none at two densities) and a single circle run:
# the animation's frames, conflicts and losses as the data has them, the loss rate and arrivals as summary.json.
set(swarm_page_script ${CMAKE_CURRENT_SOURCE_DIR}/run_swarm_page_test.sh)
add_test(NAME report_browser_swarm_study
         COMMAND bash ${swarm_page_script} $<TARGET_FILE:deconflict_cli> ${PROJECT_SOURCE_DIR} ${browser_work} study
                 ${CMAKE_BINARY_DIR}/report-swarm-study.png)
add_test(NAME report_browser_swarm_single
         COMMAND bash ${swarm_page_script} $<TARGET_FILE:deconflict_cli> ${PROJECT_SOURCE_DIR} ${browser_work} single
                 ${CMAKE_BINARY_DIR}/report-swarm-single.png)
set_tests_properties(report_browser_swarm_study report_browser_swarm_single PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK chromium LABELS browser)
