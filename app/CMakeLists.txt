add_executable(tumblerig main.cpp commands.cpp serials.cpp bringup.cpp limits.cpp design.cpp
                         quality_input.cpp yield.cpp spc.cpp)
target_link_libraries(tumblerig PRIVATE tr_station tr_quality tr_store tr_version CLI11::CLI11)
include(GNUInstallDirs)
install(TARGETS tumblerig RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
