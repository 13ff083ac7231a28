# The simulation layer: ODE world from a model, step loop, recorder.
add_library(sidcar_sim STATIC sim.c world.c structure.c loop_projection.c kinds.c
  contact.c
  recorder.c excitation.c scenario.c yaml_doc.c time_table.c axis_sid.c
  bushing.c
  joint_damping.c drive.c link_torque.c run.c
  gear.c crank_torque.c spin.c roll.c engine_element.c tire.c
  clutch.c damper.c vehicle.c shaft.c brake.c inputs.c linearise.c rotors.c
  state.c)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
find_package(Threads REQUIRED) # the recorder's writer thread
target_link_libraries(sidcar_sim PUBLIC sidcar_ode sidcar_model sidcar_io
  sidcar_engine
  PRIVATE PkgConfig::YAML Threads::Threads)
target_compile_options(sidcar_sim PRIVATE ${SIDCAR_WARNINGS})
