# Layer 2: SID force elements on ODE (the plugin face): SID on a hinge or
# slider axis, the 6-DOF bushing, the per-step force registry, the engine
# (gas forces, starter, friction, governor; the engine layer's laws).
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

add_library(sidcar_ode STATIC
  axis_sid.c
  slider_frame.c
  bushing.c
  force_registry.c
  rotation.c
  tire.c
  clutch.c
  damper.c
  shaft.c
  engine.c
  engine_reduced.c
  damping_cap.c)
target_link_libraries(sidcar_ode PUBLIC sidcar_math sidcar_sid sidcar_tire
  sidcar_engine PkgConfig::ODE)
target_compile_options(sidcar_ode PRIVATE ${SIDCAR_WARNINGS})
