cmake_minimum_required(VERSION 3.18)
project(fracfsi VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

# --- dependencies (all from Debian packages; `make deps` installs them) ---------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(GTest REQUIRED)
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIB cholmod REQUIRED)
find_library(UMFPACK_LIB umfpack REQUIRED)
find_library(AMD_LIB amd REQUIRED)
find_library(COLAMD_LIB colamd REQUIRED)
find_library(SSCONFIG_LIB suitesparseconfig REQUIRED)
# Optimised BLAS: link OpenBLAS explicitly (reference BLAS makes CHOLMOD ~3x slower).
find_library(OPENBLAS_LIB NAMES openblas REQUIRED)
find_library(GMSH_LIB gmsh REQUIRED)
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_package(CGAL QUIET)

# --- the core library: every .cpp below lib/ -------------------------------------------------
file(GLOB_RECURSE FRACFSI_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/*.cpp)
add_library(fracfsi STATIC ${FRACFSI_LIB_SOURCES})
target_include_directories(fracfsi PUBLIC ${PROJECT_SOURCE_DIR}/lib ${SUITESPARSE_INCLUDE_DIR}
                                          ${GMSH_INCLUDE_DIR})
target_include_directories(fracfsi SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_compile_definitions(fracfsi PUBLIC FRACFSI_VERSION="${PROJECT_VERSION}"
                                          FRACFSI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fracfsi PUBLIC Eigen3::Eigen ${HDF5_C_LIBRARIES} ${CHOLMOD_LIB} ${UMFPACK_LIB}
                                     ${AMD_LIB} ${COLAMD_LIB} ${SSCONFIG_LIB} ${OPENBLAS_LIB} ${GMSH_LIB})
# Scene files (fsi-step --scene, docs/scene-file.md): toml11, header-only (Debian libtoml11-dev);
# only lib/fsi/scene_file.cpp sees it. Without it the build has no --scene.
find_path(TOML11_INCLUDE_DIR toml.hpp)
if(TOML11_INCLUDE_DIR AND EXISTS ${TOML11_INCLUDE_DIR}/toml/parser.hpp)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/lib/fsi/scene_file.cpp PROPERTIES
                              COMPILE_DEFINITIONS FRACFSI_HAVE_TOML11=1)
else()
  message(STATUS "toml11 not found (libtoml11-dev): fsi-step without --scene")
endif()
if(CGAL_FOUND)
  target_link_libraries(fracfsi PUBLIC CGAL::CGAL)
  target_compile_definitions(fracfsi PUBLIC FRACFSI_HAVE_CGAL=1)
endif()

# --- tools: one executable per tools/<name>.cpp ---------------------------------------------
file(GLOB FRACFSI_TOOLS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/*.cpp)
foreach(src ${FRACFSI_TOOLS})
  get_filename_component(tool ${src} NAME_WE)
  add_executable(${tool} ${src})
  target_link_libraries(${tool} PRIVATE fracfsi)
  set_target_properties(${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()

# --- tests: tests/<label>/test_*.{cpp,py,sh}; the folder is the CTest label -----------------
enable_testing()
include(GoogleTest)
set(FRACFSI_PYTHON /usr/bin/python3)
file(GLOB FRACFSI_TEST_DIRS LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/tests/*)
foreach(dir ${FRACFSI_TEST_DIRS})
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(label ${dir} NAME)
  file(GLOB cpp_tests CONFIGURE_DEPENDS ${dir}/test_*.cpp)
  foreach(src ${cpp_tests})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${label}_${name} ${src})
    target_link_libraries(${label}_${name} PRIVATE fracfsi GTest::gtest GTest::gtest_main)
    set_target_properties(${label}_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
    gtest_discover_tests(${label}_${name} TEST_PREFIX "${label}." PROPERTIES LABELS ${label}
                         WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
  endforeach()
  file(GLOB script_tests CONFIGURE_DEPENDS ${dir}/test_*.py ${dir}/test_*.sh)
  foreach(src ${script_tests})
    get_filename_component(name ${src} NAME_WE)
    get_filename_component(ext ${src} EXT)
    if(ext STREQUAL ".py")
      set(cmd ${FRACFSI_PYTHON} ${src})
    else()
      set(cmd bash ${src})
    endif()
    add_test(NAME ${label}.${name} COMMAND ${cmd} WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(${label}.${name} PROPERTIES LABELS ${label}
      ENVIRONMENT "FRACFSI_BIN=${PROJECT_BINARY_DIR}/bin;FRACFSI_SOURCE=${PROJECT_SOURCE_DIR};FRACFSI_TMP=${PROJECT_BINARY_DIR}/testtmp")
  endforeach()
endforeach()

# --- benchmarks: bench/<name>/*.cpp built as bench_<name> -----------------------------------
file(GLOB FRACFSI_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*/bench_*.cpp)
foreach(src ${FRACFSI_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE fracfsi)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()

# --- fuzzing (scripts/fuzz.sh, `make fuzz`): -DFRACFSI_FUZZ=ON with clang; the library is built
# with sanitizer coverage + ASan/UBSan and every fuzz/fuzz_*.cpp becomes a libFuzzer executable
# in <build>/fuzz/. Off by default; a fuzz build dir is for fuzzing only.
option(FRACFSI_FUZZ "Build the libFuzzer targets fuzz/fuzz_*.cpp (clang only)" OFF)
if(FRACFSI_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FRACFSI_FUZZ needs clang (scripts/fuzz.sh configures CC=clang CXX=clang++)")
  endif()
  set(FRACFSI_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_compile_options(fracfsi PRIVATE -fsanitize=fuzzer-no-link ${FRACFSI_SANITIZE})
  target_link_options(fracfsi INTERFACE ${FRACFSI_SANITIZE})
  file(GLOB FRACFSI_FUZZ_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fuzz/fuzz_*.cpp)
  foreach(src ${FRACFSI_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${FRACFSI_SANITIZE})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${name} PRIVATE fracfsi)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  endforeach()
endif()
