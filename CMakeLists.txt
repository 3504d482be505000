cmake_minimum_required(VERSION 3.25)
project(heliwake VERSION 0.1.0 DESCRIPTION "Helicopter flight mechanics with rotor-wake interference" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HELIWAKE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HELIWAKE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HELIWAKE_BUILD_BENCH "Build the Google Benchmark binary" ON)
option(HELIWAKE_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; scripts/fuzz.sh)" OFF)

# The Python module heliwake (python/, docs/python.md): on by default where the Python 3
# development files and pybind11 (Debian's pybind11-dev, or PyPI's pybind11 in pip's isolated
# build) are found. Off in the asan preset: a Python extension under ASan needs the runtime
# LD_PRELOADed into the interpreter.
# Debian's own interpreter first (its python3-numpy, -pytest, -matplotlib), not one earlier on
# PATH (pyenv); pip's isolated build names its interpreter itself.
if(NOT DEFINED Python3_EXECUTABLE AND NOT DEFINED SKBUILD AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module QUIET)
set(HELIWAKE_PYTHON_DEFAULT OFF)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    # PyPI's pybind11 (pip's isolated build) tells where its CMake files are.
    execute_process(COMMAND ${Python3_EXECUTABLE} -m pybind11 --cmakedir
                    OUTPUT_VARIABLE HELIWAKE_PYBIND11_DIR OUTPUT_STRIP_TRAILING_WHITESPACE
                    ERROR_QUIET RESULT_VARIABLE HELIWAKE_PYBIND11_RC)
    if(HELIWAKE_PYBIND11_RC EQUAL 0)
      find_package(pybind11 2.10 CONFIG QUIET PATHS ${HELIWAKE_PYBIND11_DIR} NO_DEFAULT_PATH)
    endif()
  endif()
  if(pybind11_FOUND)
    set(HELIWAKE_PYTHON_DEFAULT ON)
  endif()
endif()
option(HELIWAKE_PYTHON "Build the Python module heliwake (pybind11) into python/heliwake/"
       ${HELIWAKE_PYTHON_DEFAULT})
if(HELIWAKE_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "HELIWAKE_PYTHON=ON needs the Python 3 development files and pybind11 "
                        "(scripts/install-deps.sh installs python3-dev and pybind11-dev)")
  endif()
  # The static libraries go into a shared module: position-independent code everywhere (the CLI
  # is built from the same objects). No semantic interposition: calls inside the libraries stay
  # inlinable as without -fPIC.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options($<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>)
endif()

if(HELIWAKE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SUNDIALS REQUIRED COMPONENTS cvode)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# Warnings as errors on our own targets only (third-party headers are SYSTEM).
function(heliwake_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion -Werror
                                           # GCC 12 false positive on std::string concatenation (GCC bug 105329)
                                           -Wno-restrict)
endfunction()

# Adds the library target heliwake_<folder> from every .cpp in the folder (an INTERFACE
# target while the folder has no sources yet), with PUBLIC and PRIVATE link lists.
function(heliwake_add_module folder)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  set(target heliwake_${folder})
  if(sources)
    add_library(${target} STATIC ${sources})
    target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
    heliwake_target_defaults(${target})
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC} ${ARG_PRIVATE})
  endif()
endfunction()

# One library target per folder; dependencies point one way:
# model <- trim <- linearize <- analysis <- reports <- app
add_subdirectory(model)
add_subdirectory(trim)
add_subdirectory(linearize)
add_subdirectory(analysis)
add_subdirectory(reports)
add_subdirectory(app)

if(HELIWAKE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HELIWAKE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(HELIWAKE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(HELIWAKE_PYTHON)
  add_subdirectory(python)
endif()
