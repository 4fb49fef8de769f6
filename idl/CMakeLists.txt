# The DDS wire contract: idlc generates C types and topic descriptors.
idlc_generate(TARGET mrmp_idl_sources FILES mrmp.idl WARNINGS no-implicit-extensibility)
# The generated C is compiled once, here, into a static library without our
# warning flags (generated code is not ours to fix); the server, the client
# library and the CLI link it instead of compiling the sources again.
get_target_property(MRMP_IDL_GENERATED mrmp_idl_sources INTERFACE_SOURCES)
get_target_property(MRMP_IDL_INCLUDE mrmp_idl_sources INTERFACE_INCLUDE_DIRECTORIES)
add_library(mrmp_msg STATIC ${MRMP_IDL_GENERATED})
add_dependencies(mrmp_msg mrmp_idl_sources_generate)
foreach(dir IN LISTS MRMP_IDL_INCLUDE)
  target_include_directories(mrmp_msg PUBLIC $<BUILD_INTERFACE:${dir}>)
endforeach()
# Installed as include/mrmp/idl/mrmp.h, for the client library's users.
target_include_directories(mrmp_msg PUBLIC $<INSTALL_INTERFACE:include/mrmp/idl>)
set(MRMP_IDL_HEADERS)
foreach(src IN LISTS MRMP_IDL_GENERATED)
  if(src MATCHES "\\.h$")
    list(APPEND MRMP_IDL_HEADERS ${src})
  endif()
endforeach()
install(FILES ${MRMP_IDL_HEADERS} DESTINATION include/mrmp/idl COMPONENT dev)
target_link_libraries(mrmp_msg PUBLIC CycloneDDS::ddsc)
set_target_properties(mrmp_msg PROPERTIES POSITION_INDEPENDENT_CODE ON)
