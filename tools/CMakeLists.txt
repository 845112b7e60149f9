# Benchmarks: figures for the README, never timed tests.
add_executable(tumblerig_bench bench_screening.cpp)
target_link_libraries(tumblerig_bench PRIVATE tr_station tr_config)
target_compile_definitions(tumblerig_bench PRIVATE TUMBLERIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Generates the recipe/rig JSON Schemas and the README key reference from the config tables.
add_executable(tumblerig_gen tumblerig_gen.cpp)
target_link_libraries(tumblerig_gen PRIVATE tr_config)

# What in-spec parts give on the simulated rig (percentiles per check): evidence for the fixtures' limits.
add_executable(tumblerig_population population.cpp)
target_link_libraries(tumblerig_population PRIVATE tr_station tr_config tr_sensors)
target_compile_definitions(tumblerig_population PRIVATE TUMBLERIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Screening power: a fault-injected population through the real sequencer, a confusion matrix per
# defect kind (README, "Screening power").
add_executable(tumblerig_screening_power screening_power.cpp)
target_link_libraries(tumblerig_screening_power PRIVATE tr_station tr_config tr_sensors)
target_compile_definitions(tumblerig_screening_power PRIVATE TUMBLERIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# analyze's peak RSS against the capture's size (README, "Hostile input"): flat.
add_executable(tumblerig_analyze_memory analyze_memory.cpp)
target_link_libraries(tumblerig_analyze_memory PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(tumblerig_analyze_memory PRIVATE TUMBLERIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                           TUMBLERIG_BINARY="$<TARGET_FILE:tumblerig>")
add_dependencies(tumblerig_analyze_memory tumblerig)

# The all-day soak: N screenings in one process; RSS and fds must stay flat, every report valid and
# every capture re-analysing to the same verdicts (README, "Soak").
add_executable(tumblerig_soak soak.cpp)
target_link_libraries(tumblerig_soak PRIVATE tr_station tr_config)
target_compile_definitions(tumblerig_soak PRIVATE TUMBLERIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The results store's speed (README "Results store: speed"): yield and spc over 100 000 stored DUT
# tests and the cost of one run's rows, on SQLite and on a throwaway PostgreSQL cluster of its own.
add_executable(tumblerig_store_bench store_bench.cpp)
target_link_libraries(tumblerig_store_bench PRIVATE tr_quality tr_store)
target_compile_definitions(tumblerig_store_bench PRIVATE TUMBLERIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                        TUMBLERIG_BINARY="$<TARGET_FILE:tumblerig>")
add_dependencies(tumblerig_store_bench tumblerig)
