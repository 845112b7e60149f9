tr_test(test_config tr_config)

# The committed recipe/rig schemas and README key reference are what the config tables generate.
add_test(NAME config_generated_files_current COMMAND tumblerig_gen --check ${PROJECT_SOURCE_DIR})
set_tests_properties(config_generated_files_current PROPERTIES LABELS unit)

# An independent validator (python3-jsonschema) checks the schemas against the parser's verdicts.
add_test(NAME config_schemas_jsonschema
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_schemas.py ${PROJECT_SOURCE_DIR} $<TARGET_FILE:tumblerig> config)
set_tests_properties(config_schemas_jsonschema PROPERTIES LABELS unit)
add_test(NAME report_schema_jsonschema
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_schemas.py ${PROJECT_SOURCE_DIR} $<TARGET_FILE:tumblerig> report)
set_tests_properties(report_schema_jsonschema PROPERTIES LABELS e2e)
add_test(NAME dut_record_schema_jsonschema
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_schemas.py ${PROJECT_SOURCE_DIR} $<TARGET_FILE:tumblerig> dut)
set_tests_properties(dut_record_schema_jsonschema PROPERTIES LABELS e2e)
if(CMAKE_CROSSCOMPILING_EMULATOR)  # the tumblerig they run is the target's
  set_tests_properties(config_schemas_jsonschema report_schema_jsonschema dut_record_schema_jsonschema
                       PROPERTIES ENVIRONMENT "TUMBLERIG_LAUNCHER=${CMAKE_CROSSCOMPILING_EMULATOR}")
endif()
