# The operator panel's web server: Debian's cpp-httplib (a compiled library; its pkg-config flags
# select the same TLS/zlib/brotli build the library was compiled with).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_executable(tumblerig main.cpp commands.cpp serials.cpp bringup.cpp limits.cpp design.cpp
                         quality_input.cpp yield.cpp spc.cpp panel_page.cpp panel_server.cpp panel_yield.cpp)
target_link_libraries(tumblerig PRIVATE tr_station tr_quality tr_store tr_html tr_version CLI11::CLI11 PkgConfig::HTTPLIB)
include(GNUInstallDirs)
install(TARGETS tumblerig RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
