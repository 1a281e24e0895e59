# End-to-end tests of smasense-cli: contracts (flags, exit codes, JSON keys, files).
add_test(NAME cli.contracts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_contracts_test.sh $<TARGET_FILE:smasense-cli>
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_work)
set_tests_properties(cli.contracts PROPERTIES TIMEOUT 300)

# The figures script docs/selfsense-estimator.md names runs the issue's cases through the CLI;
# one case each of targets 1 and 4 (seed 7, thesis-full) pins that it works end to end.
add_test(NAME cli.selfsense_figures
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/selfsense_figures.py --cli $<TARGET_FILE:smasense-cli>
                 --cases matched,Ks1.05 --waves thesis-full --seeds 7)
set_tests_properties(cli.selfsense_figures PROPERTIES TIMEOUT 120
                     PASS_REGULAR_EXPRESSION "targets met: 1 1/1, 4 1/1, 5 2/2")

# Every column and metadata key a writer emits has a row in docs/recording-format.md, with the unit
# its name ends in; the header's numbers are shortest round-trip (issue 24, item 6).
add_test(NAME cli.recording_format_doc
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/recording_format_doc_test.py $<TARGET_FILE:smasense-cli>
                 ${PROJECT_SOURCE_DIR}/docs/recording-format.md ${CMAKE_CURRENT_BINARY_DIR}/format_doc_work)
set_tests_properties(cli.recording_format_doc PROPERTIES TIMEOUT 300)
