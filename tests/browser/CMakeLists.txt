# The operator panel in a real browser: headless Chromium driven by python3-selenium (label
# `browser`, kept out of the cross and sanitizer runs, which select unit|e2e).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME panel_browser COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_panel.py
                                    $<TARGET_FILE:tumblerig> ${PROJECT_SOURCE_DIR})
set_tests_properties(panel_browser PROPERTIES LABELS browser TIMEOUT 600)
