# The command line as a smoke test (STYLE.md §11), and independent readers of its outputs.
add_test(NAME cli_verbs_and_exit_codes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:weighbridge> ${PROJECT_SOURCE_DIR}/scenarios/library
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_work)
add_test(NAME run_outputs_read_by_python_can_and_canmatrix
         COMMAND ${CMAKE_COMMAND} -E env /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_run_outputs.py
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_work/run)
set_tests_properties(run_outputs_read_by_python_can_and_canmatrix PROPERTIES DEPENDS cli_verbs_and_exit_codes)
