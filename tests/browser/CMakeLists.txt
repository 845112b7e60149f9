# The operator panel in a real browser: headless Chromium driven by python3-selenium (label
# `browser`, kept out of the cross and sanitizer runs, which select unit|e2e). Debian's python3:
# python3-selenium is installed for it, not for another python3 that may come first on PATH.
find_program(TR_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME panel_browser COMMAND ${TR_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_panel.py
                                    $<TARGET_FILE:tumblerig> ${PROJECT_SOURCE_DIR})
set_tests_properties(panel_browser PROPERTIES LABELS browser TIMEOUT 600)
