cmake_minimum_required(VERSION 3.25)
project(plumb VERSION 1.0.0 LANGUAGES C CXX)

# Physical-plausibility validation of motion. Layout (STYLE.md):
#   sdk/       the C ABI headers, the C++ wrapper, the dlopen helper
#   plugin/    libplumb.so (exports one symbol: plumb_entry)
#   adapters/  file formats -> skeleton + clip (host-side static libraries)
#   samples/   hosts: the plumb CLI, a minimal C host, ...
#   tests/     GoogleTest, one folder per part

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PLUMB_BUILD_TESTS "Build the test suite" ON)
option(PLUMB_WERROR "Treat warnings as errors" ON)
# Sanitizer trees (scripts/sanitizers.sh): "thread" or "address" (ASan + UBSan).
# The plugin then keeps the system allocator: its malloc routing to the host
# (-Wl,--wrap, static libstdc++) would hide allocations from the sanitizer.
set(PLUMB_SANITIZE "" CACHE STRING "Build with a sanitizer: thread or address")
if(PLUMB_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -g -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(PLUMB_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -g -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # A C host (tests/abi c_host, samples/minimal) that loads the instrumented
  # C++ plugin needs clang's C++ part of UBSan (__ubsan_vptr_type_cache).
  add_link_options("$<$<AND:$<LINK_LANGUAGE:C>,$<C_COMPILER_ID:Clang>>:-fsanitize-link-c++-runtime;-lstdc++>")
elseif(NOT PLUMB_SANITIZE STREQUAL "")
  message(FATAL_ERROR "PLUMB_SANITIZE must be empty, thread or address (got '${PLUMB_SANITIZE}')")
endif()
option(PLUMB_BUILD_BENCH "Build bench/plumb_bench (Google Benchmark; not run by ctest)" ON)
# libFuzzer targets (fuzz/, scripts/fuzz.sh): clang only; every target of the
# tree gets coverage instrumentation, the fuzzers link libFuzzer.
option(PLUMB_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(PLUMB_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PLUMB_BUILD_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

set(PLUMB_WARNINGS -Wall -Wextra)
if(PLUMB_WERROR)
  list(APPEND PLUMB_WARNINGS -Werror)
endif()

add_subdirectory(sdk)
add_subdirectory(plugin)
add_subdirectory(adapters)
add_subdirectory(samples)
include(cmake/install.cmake)

if(PLUMB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(PLUMB_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(PLUMB_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
