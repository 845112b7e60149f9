find_package(GTest REQUIRED)
include(GoogleTest)

# tr_test(<name> <lib>...): tests/<module>/test_*.cpp -> one binary per module, label "unit"
# unless the module's CMakeLists.txt sets another label afterwards.
function(tr_test name)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gmock GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE TUMBLERIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# First: the PostgreSQL fixture and tr_pg_test() that the store tests use.
add_subdirectory(pg)
add_subdirectory(hal)
add_subdirectory(sim)
add_subdirectory(rig)
add_subdirectory(sensors)
add_subdirectory(config)
add_subdirectory(html)
add_subdirectory(sequencer)
add_subdirectory(store)
add_subdirectory(quality)
add_subdirectory(e2e)
add_subdirectory(browser)
add_subdirectory(kernel)
add_subdirectory(scripts)
