# mrmp_core: the planning core. Geometry, robots, roadmaps, planners, plan
# validation. It knows nothing of DDS, files or formats.
file(GLOB_RECURSE MRMP_CORE_SOURCES CONFIGURE_DEPENDS core/src/*.cpp)
add_library(mrmp_core ${MRMP_CORE_SOURCES})
target_include_directories(mrmp_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/core/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(mrmp_core PUBLIC mrmp_thirdparty)
target_compile_options(mrmp_core PRIVATE ${MRMP_WARNINGS})

# mrmp_io: scenario YAML, plan JSON, meshes (assimp) and URDF (urdfdom).
file(GLOB MRMP_IO_SOURCES CONFIGURE_DEPENDS io/src/*.cpp)
add_library(mrmp_io ${MRMP_IO_SOURCES})
target_include_directories(mrmp_io PUBLIC io/include)
target_link_libraries(mrmp_io PUBLIC mrmp_core nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp assimp::assimp ${urdfdom_LIBRARIES} PkgConfig::TINYXML)
target_include_directories(mrmp_io SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_options(mrmp_io PRIVATE ${MRMP_WARNINGS})

# mrmp_store: crash-safe roadmap snapshots and plan memos on disk (protobuf),
# for the daemon's --state-dir and the CLI's roadmap export.
add_subdirectory(store)

# mrmp_dds: the DDS layer shared by the daemon and the clients: RAII handles
# over Cyclone's C API, the topics with their QoS, and the mapping between the
# idlc-generated types (mrmp_msg) and the core's types.
file(GLOB MRMP_DDS_SOURCES CONFIGURE_DEPENDS dds/src/*.cpp)
add_library(mrmp_dds STATIC ${MRMP_DDS_SOURCES})
target_include_directories(mrmp_dds PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/dds/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(mrmp_dds PUBLIC mrmp_core mrmp_msg CycloneDDS::ddsc PRIVATE spdlog::spdlog)
target_compile_options(mrmp_dds PRIVATE ${MRMP_WARNINGS})
install(DIRECTORY core/include/ dds/include/ DESTINATION include COMPONENT dev)
