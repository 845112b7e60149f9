# The screening run: sequence of stops, lockstep capture, analysis (eqs. 1-3), checks, report.
tr_library(tr_sequencer)
target_link_libraries(tr_sequencer PUBLIC tr_rig tr_sensors tr_config tr_html Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog)
target_link_libraries(tr_sequencer PRIVATE tr_version)  # report.json tool.version and tool.commit
