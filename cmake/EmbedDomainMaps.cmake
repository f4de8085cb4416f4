# Writes OUTPUT, a C++ source defining globe::detail::embedded_domain_map() over the bytes of
# MAP_DIR/<domain>.gdm (run at build time: cmake -DMAP_DIR=... -DOUTPUT=... -P this file).
# Bytes become "\xHH" string-literal escapes: exact, and far quicker to compile than an array
# initializer of 1.5 million integers. A missing file embeds an empty map, so that
# scripts/make-domain-maps can build the CLI that makes the maps; the library then names the fix.
set(domains tetra octa cube flat-octa)
string(REPEAT "[0-9a-f]" 64 line)  # 32 bytes per source line
set(out "// Generated from data/domain_maps/*.gdm by cmake/EmbedDomainMaps.cmake; do not edit.\n")
string(APPEND out "#include \"domain/embedded_domain_maps.h\"\n\nnamespace globe::detail {\nnamespace {\n")
set(lookup "")
foreach(domain ${domains})
  string(MAKE_C_IDENTIFIER "k_${domain}" id)
  set(file "${MAP_DIR}/${domain}.gdm")
  if(EXISTS "${file}")
    file(READ "${file}" hex HEX)
    string(REGEX REPLACE "(${line})" "\\1\"\n\"" hex "${hex}")
    string(REGEX REPLACE "([0-9a-f][0-9a-f])" "\\\\x\\1" hex "${hex}")
    string(APPEND out "constexpr char ${id}[] =\n\"${hex}\";\n")
    string(APPEND lookup "  if (name == \"${domain}\") return {${id}, sizeof ${id} - 1};\n")
  endif()
endforeach()
string(APPEND out "}  // namespace\n\nstd::string_view embedded_domain_map(std::string_view name) {\n")
string(APPEND out "${lookup}  return {};\n}\n\n}  // namespace globe::detail\n")
file(WRITE "${OUTPUT}.tmp" "${out}")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
