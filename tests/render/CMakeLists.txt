# The off-screen renderer (render/, docs/render.md). Every test here runs
# with DISPLAY unset: the renderer must need no display.
if(NOT TARGET sidcar_render)
  return()
endif()

# Under the sanitizers: Mesa's own leaks are suppressed (lsan-mesa.supp).
set(SIDCAR_RENDER_ENV "")
if(SIDCAR_SANITIZE)
  set(SIDCAR_RENDER_ENV
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan-mesa.supp:print_suppressions=0")
endif()

function(sidcar_render_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE sidcar_render ${ARGN})
  # White-box parts (font, fxaa), the shared harness and the mesh cube.
  target_include_directories(${name} PRIVATE
    ${PROJECT_SOURCE_DIR}/render/src ${PROJECT_SOURCE_DIR}/tests
    ${PROJECT_SOURCE_DIR}/tests/io ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${SIDCAR_WARNINGS})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT_MODIFICATION "DISPLAY=unset:" LABELS render
    ENVIRONMENT "${SIDCAR_RENDER_ENV}")
endfunction()

# Acceptance 1-3 (silhouette of a box against the camera model,
# byte-identical output, no DISPLAY), the camera modes, slope, overlay.
sidcar_render_test(render_scene_test)
# Mesh visuals (the reader: tests/io/mesh_file_test.c), warnings for
# missing and unsupported meshes.
sidcar_render_test(render_mesh_test)
# The ground on the CPU against the shader's; its kernels agree.
sidcar_render_test(render_ground_test)
# PNG settings round trip; frames in order, byte-identical across runs; the
# ffmpeg pipe (a stand-in script) and the message when ffmpeg is missing.
sidcar_render_test(render_writer_test PkgConfig::LIBPNG)
# libOSMesa and not libGL (frames come out black with both).
add_test(NAME render_no_libgl
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/no_libgl.sh
          $<TARGET_FILE:render_scene_test>)
set_tests_properties(render_no_libgl PROPERTIES LABELS render)

# sidcar render needs the URDF loader (src/model).
if(TARGET sidcar_model)
  # The command: still, warnings, byte-identical, bad usage, --frames,
  # --video without ffmpeg.
  add_test(NAME render_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_cli.sh
            $<TARGET_FILE:sidcar> ${CMAKE_CURRENT_BINARY_DIR}/render_cli)
  # Acceptance 4: every zoo file its README says should load renders.
  add_test(NAME render_zoo
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_zoo.sh
            $<TARGET_FILE:sidcar> ${SIDCAR_SHARED_DIR}/urdf-zoo
            ${CMAKE_CURRENT_BINARY_DIR}/render_zoo)
  set_tests_properties(render_cli render_zoo PROPERTIES
    ENVIRONMENT_MODIFICATION "DISPLAY=unset:" LABELS render
    ENVIRONMENT "${SIDCAR_RENDER_ENV}")
  # Real ROS robots with Collada meshes (assimp): the Kobuki of
  # shared/urdf-dae and the urdf_tutorial's R2D2 (data/urdf_tutorial):
  # sizes and silhouettes against the URDFs' collision shapes and joints.
  add_executable(render_dae_test render_dae_test.c)
  target_link_libraries(render_dae_test PRIVATE sidcar_render sidcar_model)
  target_include_directories(render_dae_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(render_dae_test PRIVATE ${SIDCAR_WARNINGS})
  add_test(NAME render_dae_test
    COMMAND render_dae_test
            ${SIDCAR_SHARED_DIR}/urdf-dae/micro-ROS__micro-ROS_kobuki_demo
            ${CMAKE_CURRENT_SOURCE_DIR}/data)
  # sidcar render on the Kobuki: byte-identical, --collision, "nothing drawn".
  add_test(NAME render_dae_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_dae_cli.sh
            $<TARGET_FILE:sidcar>
            ${SIDCAR_SHARED_DIR}/urdf-dae/micro-ROS__micro-ROS_kobuki_demo
            ${CMAKE_CURRENT_BINARY_DIR}/render_dae_cli)
  set_tests_properties(render_dae_test render_dae_cli PROPERTIES
    ENVIRONMENT_MODIFICATION "DISPLAY=unset:" LABELS render
    ENVIRONMENT "${SIDCAR_RENDER_ENV}")
  # The program links libOSMesa and not libGL too.
  add_test(NAME render_no_libgl_sidcar
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/no_libgl.sh
            $<TARGET_FILE:sidcar>)
  set_tests_properties(render_no_libgl_sidcar PROPERTIES LABELS render)
endif()
