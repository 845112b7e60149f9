# End-to-end on the simulated rig: the real drivers, sequencer and analysis; only the clock, GPIO
# lines and I2C bus are simulated.
file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_e2e ${srcs})
# cpp-httplib: the operator panel's HTTP-level tests (test_panel_http.cpp) are its client.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(test_e2e PRIVATE tr_station tr_config GTest::gmock GTest::gtest GTest::gtest_main
                                       PkgConfig::HTTPLIB)
target_compile_definitions(test_e2e PRIVATE TUMBLERIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            TUMBLERIG_BINARY="$<TARGET_FILE:tumblerig>"
                                            # what runs the target's binary in a cross-test (qemu-user)
                                            TUMBLERIG_LAUNCHER="${CMAKE_CROSSCOMPILING_EMULATOR}")
add_dependencies(test_e2e tumblerig)
gtest_discover_tests(test_e2e DISCOVERY_TIMEOUT 60 PROPERTIES LABELS e2e)

# The Monte Carlo coverage of the reported uncertainties: 3 × 200 full screenings (≈ 2–3 min), in
# its own binary with the extra label `mc` (ctest -LE mc leaves it out of a quick run).
add_executable(mc_uncertainty_coverage ${CMAKE_CURRENT_SOURCE_DIR}/mc_uncertainty_coverage.cpp)
target_link_libraries(mc_uncertainty_coverage PRIVATE tr_station tr_config GTest::gtest GTest::gtest_main)
target_compile_definitions(mc_uncertainty_coverage PRIVATE TUMBLERIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                           TUMBLERIG_BINARY="$<TARGET_FILE:tumblerig>"
                                                           TUMBLERIG_LAUNCHER="${CMAKE_CROSSCOMPILING_EMULATOR}")
# One ctest test (add_test, not gtest_discover_tests, so that it can carry two labels).
add_test(NAME mc_uncertainty_coverage COMMAND mc_uncertainty_coverage)
set_tests_properties(mc_uncertainty_coverage PROPERTIES LABELS "e2e;mc" TIMEOUT 900)

# The screening-power bar on a small population (512 parts: 16 bad parts per defect kind among
# in-spec ones): every bad part caught by the check named after its defect, ≤ 1 % of good parts
# rejected. The README's figures come from the full benchmark (60 per kind).
add_test(NAME screening_power_bar COMMAND tumblerig_screening_power
                                   --per-kind 16 --seed 11)
set_tests_properties(screening_power_bar PROPERTIES LABELS e2e TIMEOUT 600)

# The fast recipe (fixtures/recipes/eol_fast.json, from `tumblerig design`) beside the paper's on the
# same small population: the screening-power bar on both, and the fast one's rig time per run at most
# 0.2 × the paper's, measured the same way. The README's figures come from the full benchmark.
add_test(NAME screening_power_fast COMMAND tumblerig_screening_power
                                    ${PROJECT_SOURCE_DIR}/fixtures/recipes/eol_8dut.json
                                    ${PROJECT_SOURCE_DIR}/fixtures/recipes/eol_fast.json
                                    --per-kind 16 --seed 11 --max-ratio 0.2)
set_tests_properties(screening_power_fast PROPERTIES LABELS e2e TIMEOUT 600)
