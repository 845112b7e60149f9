# libFuzzer targets (clang, -DTUMBLERIG_FUZZ=ON; scripts/fuzz.sh builds and runs them). Each reads
# untrusted bytes the way the program does: the recipe and rig config readers (JSON text to a
# typed config, every error a ConfigError) and the capture reader with the analysis behind it.
# Seed corpora: corpus/<target>/ (committed); crashes found become regression inputs there and a
# test elsewhere.
foreach(t recipe rig_config capture)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_recipe PRIVATE tr_config)
target_link_libraries(fuzz_rig_config PRIVATE tr_config)
target_link_libraries(fuzz_capture PRIVATE tr_sequencer tr_config)
