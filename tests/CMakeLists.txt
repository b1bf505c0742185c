# Unit and physics tests: one executable per tests/test_*.c, linked to the static
# library (they may reach internals through src/). Script tests drive the CLI.
#
# ctest -j runs tests side by side on a machine that may be busy. Spinning
# OpenMP threads then starve each other (a CI run took 10x its usual time), so
# the tests sleep at barriers and run one thread unless they ask for more; the
# ones that ask for two threads claim two processors.
set(BM_TEST_ENV "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp"
                "OMP_WAIT_POLICY=PASSIVE" "OMP_NUM_THREADS=1")
set(BM_TESTS_TWO_THREADS test_checkpoint test_events test_integrate test_mesh_contact test_mill_threads test_threads cli_bench
    cli_mill_threads cli_run)
file(GLOB BM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${BM_TESTS})
  get_filename_component(name ${src} NAME_WE)
  if(name STREQUAL "test_plot" AND NOT BM_CAIRO) # reads the pictures back with cairo
    continue()
  endif()
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${BM_WARN} ${BM_OPT})
  target_compile_definitions(${name} PRIVATE BM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE beadmill)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS unit TIMEOUT 600 ENVIRONMENT "${BM_TEST_ENV}")
endforeach()

file(GLOB BM_SCRIPT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.sh)
foreach(script ${BM_SCRIPT_TESTS})
  get_filename_component(name ${script} NAME_WE)
  # the install test links a program against the installed libraries: it
  # needs the shared one, and no sanitizer runtime
  if(name STREQUAL "cli_install" AND (BM_SANITIZE OR NOT TARGET beadmill_shared))
    continue()
  endif()
  add_test(NAME ${name} COMMAND bash ${script} $<TARGET_FILE:beadmill_cli> ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS cli TIMEOUT 600 ENVIRONMENT "${BM_TEST_ENV}")
endforeach()
# cli_vtk opens the ParaView files with VTK's readers: skipped without python3-vtk9
set_tests_properties(cli_vtk PROPERTIES SKIP_RETURN_CODE 77)
foreach(name ${BM_TESTS_TWO_THREADS})
  set_tests_properties(${name} PROPERTIES PROCESSORS 2)
endforeach()

# The layering: no module includes a header above its layer (docs/architecture.md);
# the checker first shows that it finds planted violations (test layers_self_test).
add_test(NAME layers_self_test COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layers.py --self-test)
add_test(NAME layers COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layers.py ${CMAKE_SOURCE_DIR})
set_tests_properties(layers_self_test layers PROPERTIES LABELS unit TIMEOUT 60)

# The PNG decoder the CLI tests look at pictures with (tests/png_check.py)
# refuses a blank, a tiny and a non-PNG picture.
add_test(NAME png_check_self_test COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/png_check.py --self-test)
set_tests_properties(png_check_self_test PROPERTIES LABELS unit TIMEOUT 60)

# The documentation's links resolve, nothing points outside the repository, and
# the README stays short.
add_test(NAME docs_links COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_links.py ${CMAKE_SOURCE_DIR})
set_tests_properties(docs_links PROPERTIES LABELS unit TIMEOUT 60)

# The Python bindings (python/), on the shared library.
if(TARGET beadmill_shared)
  add_test(NAME python COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python_suite.sh $<TARGET_FILE:beadmill_shared>
           $<TARGET_FILE:beadmill_cli> ${CMAKE_SOURCE_DIR})
  set_tests_properties(python PROPERTIES LABELS unit TIMEOUT 600 SKIP_RETURN_CODE 77 ENVIRONMENT "${BM_TEST_ENV}")
endif()

# The README's commands, in order, in a clean copy of the source tree (a quarter
# of an hour: labelled long and readme, run by .ci/run after the suite).
add_test(NAME readme COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands.sh ${CMAKE_SOURCE_DIR}
         ${CMAKE_CURRENT_BINARY_DIR}/readme)
set_tests_properties(readme PROPERTIES LABELS "long;readme" TIMEOUT 5400)

# The split of the suite: `ctest -LE long` (the README's test command) leaves
# out the readme test, and only it (the others run in seconds to minutes).
add_test(NAME labels_long COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${CMAKE_BINARY_DIR} -N -L long)
set_tests_properties(labels_long PROPERTIES LABELS unit TIMEOUT 60
                     PASS_REGULAR_EXPRESSION "Test +#[0-9]+: readme[\r\n]+[\r\n]*Total Tests: 1[\r\n]")

# report.html: the pages of a short run and a two-condition study whose names
# hold markup (well-formed, escaped, links that exist), then the same pages in
# headless Chromium (label browser; skipped, exit 77, without chromium,
# chromium-driver or python3-selenium). The second reads the first's folders.
set(BM_REPORT_WORK ${CMAKE_CURRENT_BINARY_DIR}/report_pages)
add_test(NAME report_check_self_test COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_check.py --self-test)
set_tests_properties(report_check_self_test PROPERTIES LABELS unit TIMEOUT 60)
add_test(NAME report_pages COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_pages.sh $<TARGET_FILE:beadmill_cli>
         ${CMAKE_SOURCE_DIR} ${BM_REPORT_WORK})
set_tests_properties(report_pages PROPERTIES LABELS cli TIMEOUT 600 ENVIRONMENT "${BM_TEST_ENV}"
                     FIXTURES_SETUP report_pages)
add_test(NAME report_browser COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_browser.py ${BM_REPORT_WORK})
set_tests_properties(report_browser PROPERTIES LABELS browser TIMEOUT 300 SKIP_RETURN_CODE 77
                     FIXTURES_REQUIRED report_pages)
