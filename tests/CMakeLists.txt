find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per library; the tests mirror the tree: tests/<layer>/test_<unit>.cpp
# tests the unit <layer>/<unit>.cpp (src/ layers drop the src/ prefix). Each suite
# links only its own library, which keeps the dependency direction honest.
# Tests whose name contains "Long" are verification runs labelled `long` and kept out
# of the default suite (run them with tools/verify.sh).
#
# cosim_test_suite(NAME LIBRARY SOURCES...): test_NAME from SOURCES, linked to LIBRARY.
function(cosim_test_suite name library)
  add_executable(test_${name} ${ARGN})
  target_link_libraries(test_${name} PRIVATE ${library} GTest::gtest GTest::gtest_main)
  target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(test_${name} PRIVATE
    COSIM_BINARY="${PROJECT_BINARY_DIR}/cosim"
    COSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    COSIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(test_${name} TEST_FILTER "-*Long*" PROPERTIES LABELS quick
                       DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(test_${name} TEST_FILTER "*Long*" TEST_SUFFIX ".long"
                       PROPERTIES LABELS long DISCOVERY_TIMEOUT 60)
endfunction()

# Suites of the application layers run the built `cosim` as well (end-to-end checks),
# so they are built after it.
function(cosim_app_test_suite name library)
  cosim_test_suite(${name} ${library} ${ARGN})
  add_dependencies(test_${name} cosim)
endfunction()

cosim_test_suite(fe cosim_fe
  fe/test_boundary.cpp
  fe/test_hourglass.cpp
  fe/test_material.cpp
  fe/test_viscoelastic.cpp
  fe/test_frequency_range_damping.cpp
  fe/test_hex8_batch.cpp
  fe/test_mesh_generators.cpp
  fe/test_mesh_io.cpp
  fe/test_modal.cpp
  fe/test_model.cpp
  fe/test_rigid_cluster.cpp
  fe/test_solid_elements.cpp
  fe/test_stable_time_step.cpp
  fe/test_step_stability.cpp
  fe/test_stiffness.cpp
  fe/test_supports.cpp
  fe/test_time_history.cpp
)
cosim_test_suite(rigid cosim_rigid
  rigid/test_drive.cpp
  rigid/test_motion_profile.cpp
  rigid/test_shapes.cpp
  rigid/test_surface_mesh_io.cpp
  rigid/test_world.cpp
)
cosim_test_suite(coupling cosim_coupling
  coupling/test_broad_phase.cpp
  coupling/test_contact.cpp
  coupling/test_convex_contact.cpp
  coupling/test_cosimulation.cpp
  coupling/test_friction.cpp
  coupling/test_rigid_contact.cpp
  coupling/test_drive_coupling.cpp
  coupling/test_rotating_finger.cpp
  coupling/simple_rigid.cpp  # a test double of the rigid system
)
cosim_app_test_suite(scene cosim_scene
  scene/test_enum_names.cpp
  scene/test_finger_recipe.cpp
  scene/test_overrides.cpp
  scene/test_parameters.cpp
  scene/test_parser.cpp
  scene/test_records_file.cpp
  scene/test_schema.cpp
  scene/test_selectors.cpp
  scene/test_sweep_grid.cpp
  scene/test_validator.cpp
)
# test_schema reads the JSON writer's output back as YAML.
target_link_libraries(test_scene PRIVATE yaml-cpp)
cosim_app_test_suite(model cosim_model
  model/test_equilibrium_stage.cpp
  model/test_fe_mesh_builder.cpp
  model/test_rolling_resistance.cpp
  model/test_scene_model.cpp
)
cosim_app_test_suite(run cosim_run
  run/test_checkpoint.cpp
  run/test_executor.cpp
  run/test_probe_sensor.cpp
  run/test_progress.cpp
  run/test_run_guards.cpp
  run/test_run_loop.cpp
  run/test_scene_runtime.cpp
)
cosim_app_test_suite(io cosim_io
  io/test_calculix.cpp
  io/test_checkpoint.cpp
  io/test_field_output.cpp
  io/test_hdf5_output.cpp
  io/test_output_files.cpp
)
cosim_app_test_suite(studies cosim_studies
  studies/test_damping.cpp
  studies/test_impulse_preset.cpp
  studies/test_least_squares.cpp
  studies/test_modal.cpp
  studies/test_ring_down.cpp
  studies/test_timestep.cpp
)
cosim_app_test_suite(diagnosis cosim_diagnosis
  diagnosis/test_blind.cpp
  diagnosis/test_diagnose.cpp
  diagnosis/test_gap.cpp
)
cosim_app_test_suite(cli cosim_cli
  cli/test_cmd_diagnose.cpp
  cli/test_cmd_modal.cpp
  cli/test_cmd_run.cpp
  cli/test_cmd_run_restart.cpp
  cli/test_cmd_run_drive.cpp
  cli/test_cmd_run_rig.cpp
  cli/test_cmd_run_sensors.cpp
  cli/test_cmd_run_stops.cpp
  cli/test_cmd_sweep.cpp
  cli/test_cmd_timestep.cpp
  cli/test_cmd_timing.cpp
)
# The seeded fuzz test spans the layers (scene, model, mesh and record readers, the
# binary): linked to the top library below cli.
cosim_app_test_suite(fuzz cosim_studies
  fuzz/test_fuzz.cpp
)

if(COSIM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
