# Writes OUT: a C++ source defining refdet::embedded_presets() from PRESET_DIR/*.cfg
# (name = file name without .cfg). Run by CMakeLists.txt at build time.
file(GLOB presets ${PRESET_DIR}/*.cfg)
list(SORT presets)
set(body "")
foreach(file ${presets})
  get_filename_component(name ${file} NAME_WE)
  file(READ ${file} text)
  string(APPEND body "        {\"${name}\", R\"cfg(${text})cfg\"},\n")
endforeach()
file(WRITE ${OUT} "// Generated from presets/*.cfg by embed_presets.cmake; do not edit.\n"
  "#include \"presets_embedded.hpp\"\n\nnamespace refdet {\n\n"
  "const std::vector<EmbeddedPreset>& embedded_presets() {\n"
  "    static const std::vector<EmbeddedPreset> presets = {\n${body}    };\n"
  "    return presets;\n}\n\n}  // namespace refdet\n")
