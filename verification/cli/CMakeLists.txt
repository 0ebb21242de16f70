# The program end to end, as a user runs it (python3 from Debian).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME cli_end_to_end COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py $<TARGET_FILE:sph>
         ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_end_to_end PROPERTIES LABELS verification TIMEOUT 900)
# Issue 5: SIGKILL at random moments and restarts, SIGINT/SIGTERM, refused restarts, the watchdog.
add_test(NAME cli_restart COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_restart_cli.py
         $<TARGET_FILE:sph> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_restart PROPERTIES LABELS verification TIMEOUT 900)
# Issue 5: sph run --precision (float32 refused on the CPU engine, bad values, restarts in another
# precision refused; the GPU engine's float32/float64 where a GPU is usable).
add_test(NAME cli_precision COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_precision_cli.py
         $<TARGET_FILE:sph> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_precision PROPERTIES LABELS verification TIMEOUT 600)
# Issue 14: faults that lost or misreported data (a full disk on a tmpfs, an orphaned run, a live
# reader, a refused restart, a damaged checkpoint, stop reasons, unreadable input, small things).
add_test(NAME cli_faults COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_faults_cli.py $<TARGET_FILE:sph>
         ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_faults PROPERTIES LABELS verification TIMEOUT 900)
# Issue 16 item 2: run.stop_when: a tiny impact stopped in free flight with the peak force and
# maximum depth of the full run, a kill and restart inside the window, settling that never stops.
add_test(NAME cli_stop_when COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_stop_when_cli.py
         $<TARGET_FILE:sph> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_stop_when PROPERTIES LABELS verification TIMEOUT 600)
