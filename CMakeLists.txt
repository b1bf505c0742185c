cmake_minimum_required(VERSION 3.18)
project(beadmill VERSION 0.1.0 LANGUAGES C)
include(GNUInstallDirs)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(BM_WERROR "Treat warnings as errors" OFF)
option(BM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# Threads: OpenMP; without it every loop runs on one thread (the same results)
option(BM_OPENMP "run the step on OpenMP threads" ON)
if(BM_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS C)
  set(BM_OMP_LIB OpenMP::OpenMP_C)
  set(BM_PC_LIBS_PRIVATE "-fopenmp -lm")
else()
  set(BM_OMP_LIB "")
  set(BM_PC_LIBS_PRIVATE "-lm")
  message(STATUS "beadmill: built without OpenMP: one thread")
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
# the ParaView files' compression (vtkZLibDataCompressor)
find_package(ZLIB REQUIRED)
# PNG pictures; without cairo everything else works, and runs say that
# they draw none
option(BM_CAIRO "draw PNG pictures with cairo" ON)
if(BM_CAIRO)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
  set(BM_CAIRO_LIB PkgConfig::CAIRO)
  set(BM_PC_REQUIRES "yaml-0.1 zlib cairo")
else()
  set(BM_CAIRO_LIB "")
  set(BM_PC_REQUIRES "yaml-0.1 zlib")
  message(STATUS "beadmill: built without cairo: no PNG pictures")
endif()

# Results must repeat bit for bit: no fused multiply-add contraction, no fast-math.
# RelWithDebInfo keeps assertions on (programmer errors), so drop -DNDEBUG.
set(BM_WARN -Wall -Wextra -pedantic -Wmissing-prototypes -Wshadow)
if(NOT BM_OPENMP)
  # the omp pragmas are ignored, and the thread counts they took go unused
  list(APPEND BM_WARN -Wno-unknown-pragmas -Wno-unused-parameter -Wno-unused-but-set-variable)
endif()
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O2 -g")
set(BM_OPT -ffp-contract=off -fno-math-errno)
if(BM_WERROR)
  list(APPEND BM_WARN -Werror)
endif()
# libFuzzer harnesses (fuzz/): clang only; the whole library is built with
# coverage for the fuzzer and with ASan and UBSan
option(BM_FUZZ "build the libFuzzer harnesses of fuzz/ (needs clang)" OFF)
if(BM_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BM_FUZZ needs clang: CC=clang cmake -S . -B build-fuzz -DBM_FUZZ=ON")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(BM_SANITIZE)
  # float-cast-overflow is not in GCC's "undefined": a double past an integer's range
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

# Version and git hash stamped into every output.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE BM_GIT_HASH
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE BM_GIT_RC)
if(NOT BM_GIT_RC EQUAL 0 OR BM_GIT_HASH STREQUAL "")
  set(BM_GIT_HASH "unknown")
endif()
execute_process(COMMAND git status --porcelain --untracked-files=no
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE BM_GIT_DIRTY
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT BM_GIT_DIRTY STREQUAL "")
  set(BM_GIT_HASH "${BM_GIT_HASH}-dirty")
endif()
configure_file(src/core/version.h.in ${CMAKE_BINARY_DIR}/generated/version.h @ONLY)

file(GLOB_RECURSE BM_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.c)
list(REMOVE_ITEM BM_LIB_SOURCES ${CMAKE_SOURCE_DIR}/src/run/study_mpi.c)
# The library, twice from the same sources: static (the tool, the tests and
# programs that want one file; every bm_ function linkable), and shared
# (libbeadmill.so.MAJOR.MINOR, for C programs and Python), which exports
# exactly what include/beadmill declares (beadmill/export.h).
option(BM_SHARED "build the shared library too" ON)
# The contact kernel's batch loop, the body forces' and the integrator's loops
# vectorise only with -O3's loop passes; the pair, wall and mesh passes and the
# neighbour build run 3 to 15 % faster with them (bench/RESULTS.md), the same
# results bit for bit (-ffp-contract=off).
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/engine/contact_batch.c ${CMAKE_SOURCE_DIR}/src/mill/bodyforce.c
                            ${CMAKE_SOURCE_DIR}/src/engine/integrate.c ${CMAKE_SOURCE_DIR}/src/engine/contact.c
                            ${CMAKE_SOURCE_DIR}/src/engine/neighbor.c ${CMAKE_SOURCE_DIR}/src/mill/walls.c
                            ${CMAKE_SOURCE_DIR}/src/mill/mesh_wall.c ${CMAKE_SOURCE_DIR}/src/mill/stl.c PROPERTIES COMPILE_OPTIONS -O3)
add_library(beadmill STATIC ${BM_LIB_SOURCES})
set_target_properties(beadmill PROPERTIES EXPORT_NAME beadmill_static)
target_include_directories(beadmill
  PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_compile_options(beadmill PRIVATE ${BM_WARN} ${BM_OPT})
target_link_libraries(beadmill PUBLIC ${BM_OMP_LIB} PkgConfig::YAML ZLIB::ZLIB ${BM_CAIRO_LIB} m)
if(BM_CAIRO)
  target_compile_definitions(beadmill PRIVATE BM_HAVE_CAIRO=1)
endif()
if(BM_SHARED)
  add_library(beadmill_shared SHARED ${BM_LIB_SOURCES})
  set_target_properties(beadmill_shared PROPERTIES OUTPUT_NAME beadmill EXPORT_NAME beadmill
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    C_VISIBILITY_PRESET hidden)
  target_compile_definitions(beadmill_shared PRIVATE BM_BUILD_SHARED)
  target_include_directories(beadmill_shared
    PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
  target_compile_options(beadmill_shared PRIVATE ${BM_WARN} ${BM_OPT})
  target_link_libraries(beadmill_shared PRIVATE ${BM_OMP_LIB} PkgConfig::YAML ZLIB::ZLIB ${BM_CAIRO_LIB} m)
  if(BM_CAIRO)
    target_compile_definitions(beadmill_shared PRIVATE BM_HAVE_CAIRO=1)
  endif()
endif()

# Studies across ranks (mpirun -n K beadmill study): the MPI part is a
# library of its own, so that the main library, the tests and every program
# that does not ask for it build and run without MPI.
option(BM_MPI "build the MPI study runner when MPI is found" ON)
if(BM_MPI)
  find_package(MPI COMPONENTS C)
endif()
if(BM_MPI AND MPI_C_FOUND)
  add_library(beadmill_mpi STATIC ${CMAKE_SOURCE_DIR}/src/run/study_mpi.c)
  target_include_directories(beadmill_mpi PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_compile_options(beadmill_mpi PRIVATE ${BM_WARN} ${BM_OPT})
  target_link_libraries(beadmill_mpi PUBLIC beadmill MPI::MPI_C)
  message(STATUS "beadmill: MPI studies on (${MPI_C_LIBRARIES})")
else()
  message(STATUS "beadmill: MPI not found: studies run their conditions in turn")
endif()

file(GLOB BM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/*.c)
add_executable(beadmill_cli ${BM_APP_SOURCES})
set_target_properties(beadmill_cli PROPERTIES OUTPUT_NAME beadmill
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_options(beadmill_cli PRIVATE ${BM_WARN} ${BM_OPT})
# the tool sees the public headers only (include/, through the library), not src/
target_link_libraries(beadmill_cli PRIVATE beadmill)
if(TARGET beadmill_mpi)
  target_link_libraries(beadmill_cli PRIVATE beadmill_mpi)
  target_compile_definitions(beadmill_cli PRIVATE BM_HAVE_MPI=1)
endif()

# The C example of the README: a case run through the library alone.
add_executable(example_run_case ${CMAKE_SOURCE_DIR}/examples/run_case.c)
set_target_properties(example_run_case PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_options(example_run_case PRIVATE ${BM_WARN} ${BM_OPT})
target_link_libraries(example_run_case PRIVATE beadmill)

# Install (cmake --install BUILD [--prefix DIR]): the tool, both libraries,
# the public headers, a pkg-config file and a CMake package
# (find_package(beadmill): beadmill::beadmill, shared, and
# beadmill::beadmill_static), the examples and the docs.
include(CMakePackageConfigHelpers)
install(TARGETS beadmill_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(BM_INSTALL_LIBS beadmill)
if(TARGET beadmill_shared)
  list(APPEND BM_INSTALL_LIBS beadmill_shared)
endif()
install(TARGETS ${BM_INSTALL_LIBS} EXPORT beadmillTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/beadmill DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(BM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/beadmill)
install(EXPORT beadmillTargets NAMESPACE beadmill:: DESTINATION ${BM_CMAKE_DIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/beadmillConfig.cmake.in
  ${CMAKE_BINARY_DIR}/beadmillConfig.cmake INSTALL_DESTINATION ${BM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/beadmillConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/beadmillConfig.cmake ${CMAKE_BINARY_DIR}/beadmillConfigVersion.cmake
  DESTINATION ${BM_CMAKE_DIR})
# the .pc file finds its prefix from where it lies, so that --prefix at
# install time holds
file(RELATIVE_PATH BM_PC_UP /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
string(REGEX REPLACE "/$" "" BM_PC_UP "${BM_PC_UP}")
configure_file(${CMAKE_SOURCE_DIR}/cmake/beadmill.pc.in ${CMAKE_BINARY_DIR}/beadmill.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/beadmill.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/beadmill/examples)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${CMAKE_SOURCE_DIR}/README.md ${CMAKE_SOURCE_DIR}/LICENSE ${CMAKE_SOURCE_DIR}/CITATION.cff
              ${CMAKE_SOURCE_DIR}/CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

enable_testing()
add_subdirectory(tests)
add_subdirectory(fuzz)
