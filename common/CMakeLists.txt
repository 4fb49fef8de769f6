# mrmp_core: the planning core. Geometry, robots, roadmaps, planners, plan
# validation. It knows nothing of DDS, files or formats.
add_library(mrmp_core
  core/src/geometry.cpp
  core/src/robot_model.cpp
  core/src/names.cpp
  core/src/collision.cpp
  core/src/roadmap.cpp
  core/src/space_time_search.cpp
  core/src/team.cpp
  core/src/decoupled_prm.cpp
  core/src/conflict_detection.cpp
  core/src/cbs_mp.cpp
  core/src/composite_prm.cpp
  core/src/planner.cpp
  core/src/plan_validator.cpp
)
target_include_directories(mrmp_core PUBLIC core/include)
target_link_libraries(mrmp_core PUBLIC mrmp_thirdparty)
target_compile_options(mrmp_core PRIVATE ${MRMP_WARNINGS})

# mrmp_io: scenario YAML, plan JSON, meshes (assimp) and URDF (urdfdom).
add_library(mrmp_io
  io/src/scenario_loader.cpp
  io/src/mesh_loader.cpp
  io/src/urdf_loader.cpp
  io/src/plan_json.cpp
)
target_include_directories(mrmp_io PUBLIC io/include)
target_link_libraries(mrmp_io PUBLIC mrmp_core nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp assimp::assimp ${urdfdom_LIBRARIES})
target_include_directories(mrmp_io SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_options(mrmp_io PRIVATE ${MRMP_WARNINGS})
