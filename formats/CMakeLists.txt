# formats/: the baked package (in-memory records, reader, writer) and the project's atomic file
# writer. No Vulkan, Embree or OpenMesh: both bake/ and runtime/ link it.
add_library(caustics_formats
  src/enums.cpp
  src/package_writer.cpp
  src/package_reader.cpp
  src/file_io.cpp)
target_include_directories(caustics_formats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(caustics_formats PRIVATE PkgConfig::XXHASH caustics_warnings)

if(CAUSTICS_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CAUSTICS_BUILD_FUZZERS needs clang (libFuzzer); configure with "
                        "CC=clang CXX=clang++ (scripts/fuzz.sh does)")
  endif()
  # Coverage feedback for the fuzzer inside the reader, plus ASan/UBSan for everything that links
  # the library (the fuzzer and, in that build, the unit tests too). UB aborts instead of
  # printing and going on, so the fuzzer records it as a crash.
  target_compile_options(caustics_formats PRIVATE -fsanitize=fuzzer-no-link)
  target_compile_options(caustics_formats PUBLIC -fsanitize=address,undefined
                                                 -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(caustics_formats PUBLIC -fsanitize=address,undefined)
endif()
