# Viewer tests. viewer_logic_test: camera controller, light drag, rig overrides, staleness (no GPU,
# no window). viewer_window_test: caustics-viewer under xvfb-run on lavapipe with validation.
caustics_add_test(viewer_logic_test
  SOURCES viewer_logic_test.cpp
  LIBS caustics_viewer_core caustics_formats)

caustics_add_test(viewer_window_test
  SOURCES viewer_window_test.cpp
  LIBS caustics_bake_core caustics_formats caustics_image)
target_compile_definitions(viewer_window_test PRIVATE
  CAUSTICS_VIEWER_EXE="$<TARGET_FILE:caustics-viewer>")
add_dependencies(viewer_window_test caustics-viewer)
if(TARGET caustics-render)
  # The display path is checked against caustics-render's PNG of the same frames.
  target_compile_definitions(viewer_window_test PRIVATE
    CAUSTICS_RENDER_EXE="$<TARGET_FILE:caustics-render>")
  add_dependencies(viewer_window_test caustics-render)
endif()
