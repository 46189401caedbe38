# cpu: the OpenMP implementations of the pipeline's stages (flow, tracking, topology, sources,
# films).
add_library(bubblesim_cpu STATIC
  flow/poisson_mgpcg.cpp
  flow/advection.cpp
  flow/projection.cpp
  flow/prescribed_velocity.cpp
  flow/velocity_advection.cpp
  flow/viscosity.cpp
  flow/viscosity_cg.cpp
  tracking/levelset_advection.cpp
  tracking/redistance.cpp
  tracking/overlap_projection.cpp
  tracking/height_function_curvature.cpp
  tracking/levelset_curvature.cpp
  tracking/levelset_stages.cpp
  tracking/mls_surface.cpp
  tracking/particle_seeding.cpp
  tracking/particle_advection.cpp
  tracking/particle_to_grid.cpp
  tracking/grid_to_particle.cpp
  tracking/mls_curvature.cpp
  topology/region_components.cpp
  topology/region_split.cpp
  topology/region_merge.cpp
  topology/free_surface.cpp
  topology/smallest_bubble.cpp
  topology/topology_stage.cpp
  sources/bubble_insertion.cpp
  sources/bubble_emitters.cpp
  sources/nozzle.cpp
  sources/liquid_sources.cpp
  film/surface_sph.cpp
  film/interface_projection.cpp
  film/film_seeding.cpp
  film/film_flow.cpp
  film/interfacial_flow.cpp)
target_link_libraries(bubblesim_cpu PUBLIC bubblesim_core OpenMP::OpenMP_CXX
                                    PRIVATE bubblesim_warnings)
