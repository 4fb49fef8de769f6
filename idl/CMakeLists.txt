# The DDS wire contract: idlc generates C types and topic descriptors.
idlc_generate(TARGET mrmp_idl_sources FILES mrmp.idl WARNINGS no-implicit-extensibility)
# A static library of the generated C, compiled without our warning flags
# (generated code is not ours to fix) and used by the server and the client.
add_library(mrmp_msg STATIC)
target_link_libraries(mrmp_msg PUBLIC mrmp_idl_sources CycloneDDS::ddsc)
set_target_properties(mrmp_msg PROPERTIES LINKER_LANGUAGE C POSITION_INDEPENDENT_CODE ON)
