# aftc-cyclone-controller: aftc's controller over Eclipse Cyclone DDS, in C. The types come from
# idl/aftc.idl through Cyclone's idlc at build time (final extensibility, as Fast DDS 2.9.1 has them).
idlc_generate(TARGET aftc_cyclone_types FILES ${PROJECT_SOURCE_DIR}/idl/aftc.idl DEFAULT_EXTENSIBILITY final)
add_executable(aftc-cyclone-controller main.c gains.c control.c lifecycle.c endpoints.c node.c)
target_link_libraries(aftc-cyclone-controller PRIVATE aftc_cyclone_types CycloneDDS::ddsc cjson m)
target_compile_options(aftc-cyclone-controller PRIVATE -Wall -Wextra)
target_compile_definitions(aftc-cyclone-controller PRIVATE _DEFAULT_SOURCE)
set_target_properties(aftc-cyclone-controller PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
