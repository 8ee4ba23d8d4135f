# tests/formats: the package reader/writer, the AS instance layout, the fuzz corpus, the fuzzer.

# Shared by the tests, the corpus generator and the fuzzer: sample packages and byte surgery
# (patch a field, re-seal the checksums).
add_library(caustics_formats_test_util STATIC package_test_util.cpp)
target_include_directories(caustics_formats_test_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(caustics_formats_test_util PUBLIC caustics_formats PRIVATE caustics_warnings)

caustics_add_test(formats_package_test
  SOURCES package_roundtrip_test.cpp package_corruption_test.cpp package_file_test.cpp
  LIBS caustics_formats_test_util)

# Its own binary: it replaces the global operator new to watch allocation sizes.
caustics_add_test(formats_alloc_test
  SOURCES package_alloc_test.cpp
  LIBS caustics_formats_test_util)

# Headers only: Vulkan's and DirectX-Headers' instance structs, no Vulkan or D3D12 library.
pkg_check_modules(DIRECTX_HEADERS REQUIRED IMPORTED_TARGET DirectX-Headers)
find_package(Vulkan REQUIRED)
caustics_add_test(formats_as_instance_layout_test
  SOURCES as_instance_layout_test.cpp
  LIBS caustics_formats_test_util Vulkan::Headers)
# Only the include paths: the layout check needs no GUIDs (the .pc's -lDirectX-Guids).
target_include_directories(formats_as_instance_layout_test SYSTEM PRIVATE
  $<TARGET_PROPERTY:PkgConfig::DIRECTX_HEADERS,INTERFACE_INCLUDE_DIRECTORIES>)

caustics_add_test(formats_corpus_test
  SOURCES corpus_test.cpp
  LIBS caustics_formats_test_util)

# Writes the seed corpus (tests/formats/corpus/): formats_make_corpus <dir>.
add_executable(formats_make_corpus make_corpus.cpp)
target_link_libraries(formats_make_corpus PRIVATE caustics_formats_test_util caustics_warnings)

if(CAUSTICS_BUILD_FUZZERS)
  # libFuzzer + ASan + UBSan (formats/CMakeLists.txt instruments the library itself).
  add_executable(fuzz_package_reader fuzz_package_reader.cpp)
  target_compile_options(fuzz_package_reader PRIVATE -fsanitize=fuzzer,address,undefined
                                                     -fno-sanitize-recover=all)
  target_link_options(fuzz_package_reader PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_package_reader PRIVATE caustics_formats_test_util caustics_warnings)
endif()
