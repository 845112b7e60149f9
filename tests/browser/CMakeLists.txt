# report.html in headless Chromium (Debian's chromium, chromium-driver and python3-selenium, from
# scripts/setup.sh --tests). Label "browser" only: the cross and sanitizer runs (-L 'unit|e2e')
# leave it out, since they cannot run a browser for the target. Debian's python3, where
# python3-selenium installs (a python3 first on PATH may be another one).
add_test(NAME report_html_browser
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_report_html.py $<TARGET_FILE:tumblerig>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/docs)
set_tests_properties(report_html_browser PROPERTIES LABELS browser TIMEOUT 600)

# The operator panel in a real browser: headless Chromium driven by python3-selenium (label
# `browser`, kept out of the cross and sanitizer runs, which select unit|e2e). Debian's python3:
# python3-selenium is installed for it, not for another python3 that may come first on PATH.
find_program(TR_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME panel_browser COMMAND ${TR_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_panel.py
                                    $<TARGET_FILE:tumblerig> ${PROJECT_SOURCE_DIR})
set_tests_properties(panel_browser PROPERTIES LABELS browser TIMEOUT 600)
