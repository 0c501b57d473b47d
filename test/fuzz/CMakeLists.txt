# Stand-alone libFuzzer build of the Cyberware echo parser (clang only).
# Not part of the main build; scripts/run_fuzz.sh configures it with clang++:
#   cmake -S test/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
cmake_minimum_required(VERSION 3.16)
project(pcl_simplex_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
get_filename_component(PCL_SIMPLEX_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)

include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
check_cxx_source_compiles(
  "#include <cstddef>
   #include <cstdint>
   extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }"
  PCL_SIMPLEX_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
if(NOT PCL_SIMPLEX_HAVE_LIBFUZZER)
  message(FATAL_ERROR "${CMAKE_CXX_COMPILER} cannot link with -fsanitize=fuzzer "
                      "(use clang++, e.g. -DCMAKE_CXX_COMPILER=clang++)")
endif()

# The parser is PCL-free: only its own source and header are needed.
add_executable(fuzz_cyberware_echo
  fuzz_cyberware_echo.cpp
  ${PCL_SIMPLEX_ROOT}/src/io/cyberware_echo.cpp)
target_include_directories(fuzz_cyberware_echo PRIVATE ${PCL_SIMPLEX_ROOT}/include)
set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                -fno-omit-frame-pointer)
target_compile_options(fuzz_cyberware_echo PRIVATE ${_fuzz_flags} -g -O1 -Wall -Wextra)
target_link_options(fuzz_cyberware_echo PRIVATE ${_fuzz_flags})
