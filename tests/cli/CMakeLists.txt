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
