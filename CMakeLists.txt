cmake_minimum_required(VERSION 3.25)
project(tumblerig VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(TUMBLERIG_WITH_GPIOD "Build the libgpiod (v1.6 C++) GPIO backend" ON)
option(TUMBLERIG_BUILD_TESTS "Build the test suite" ON)

# Dependencies: Debian 12 packages only (scripts/setup.sh installs them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
if(TUMBLERIG_WITH_GPIOD)
  pkg_check_modules(GPIODCXX REQUIRED IMPORTED_TARGET libgpiodcxx)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)

# Sanitizer build (scripts/sanitize-test.sh): e.g. -DTUMBLERIG_SANITIZE=address,undefined. Every
# report is fatal (no recover), so a test or the CI step cannot pass over one.
set(TUMBLERIG_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for the whole tree (empty: none)")
if(TUMBLERIG_SANITIZE)
  add_compile_options(-fsanitize=${TUMBLERIG_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  # GCC 12 sees "may be used uninitialized" inside libstdc++'s <regex> once ASan instruments it (a
  # false positive of its flow analysis, pages of it per file): off here, on in every other build.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=${TUMBLERIG_SANITIZE})
  # UBSan's vptr check needs the typeinfo of every polymorphic class it meets. Debian's
  # libsoci_core.so does not export that of its statement internals (ref_counted_statement,
  # ref_counted_prepare_info), so the link of anything using the results store fails with it on.
  # Every other UBSan check stays.
  if(TUMBLERIG_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize=vptr)
    add_link_options(-fno-sanitize=vptr)
  endif()
endif()
# libFuzzer build (scripts/fuzz.sh, clang only): the libraries instrumented for coverage, ASan and
# UBSan; only the fuzz targets (tests/fuzz) and what they link are built.
option(TUMBLERIG_FUZZ "Build the libFuzzer targets (clang++)" OFF)
if(TUMBLERIG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TUMBLERIG_FUZZ needs clang++ (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# One library per folder; each folder's CMakeLists.txt says what it is.
function(tr_library name)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()

# The version and git commit (--version, report.json tool); before the folders that use it.
add_subdirectory(version)

# Every folder is listed: a missing one is a configure error, not a silently smaller build.
add_subdirectory(hal)
add_subdirectory(config)
add_subdirectory(html)
add_subdirectory(sensors)
add_subdirectory(rig)
add_subdirectory(sim)
add_subdirectory(store)
add_subdirectory(quality)
add_subdirectory(sequencer)
add_subdirectory(station)
add_subdirectory(app)
add_subdirectory(tools)

if(TUMBLERIG_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(TUMBLERIG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Installation and the Debian package; after enable_testing() for its (opt-in) package test.
add_subdirectory(packaging)
