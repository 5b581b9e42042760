# assets/: the JSON Schema of the study file, checked with Debian's python3-jsonschema against
# every built-in study, every study file under examples/ and every whole study in README.md and
# docs/*.md, and shown to refuse wrong documents that koopinv refuses too. Skipped (77) without
# python3-jsonschema, which make test installs.
add_test(NAME StudySchema.ValidatesTheShippedStudiesAndRefusesWrongOnes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_schema_test.sh
                 $<TARGET_FILE:koopinv> ${CMAKE_SOURCE_DIR})
set_tests_properties(StudySchema.ValidatesTheShippedStudiesAndRefusesWrongOnes PROPERTIES
                     TIMEOUT 120
                     SKIP_RETURN_CODE 77)
