# End-to-end tests of smasense-cli: contracts (flags, exit codes, JSON keys, files).
add_test(NAME cli.contracts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_contracts_test.sh $<TARGET_FILE:smasense-cli>
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_work)
set_tests_properties(cli.contracts PROPERTIES TIMEOUT 300)
