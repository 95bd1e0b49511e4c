# Writes the viewer page (INPUT) into a C++ source (OUTPUT) as one raw string literal,
# kViewerTemplate, so `automode view` needs no data file at run time (runner/viewer.hpp).
file(READ "${INPUT}" content)
string(FIND "${content}" ")automode_viewer\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter )automode_viewer\"")
endif()
file(WRITE "${OUTPUT}.tmp"
  "// Generated from runner/viewer/viewer.html by runner/viewer/embed.cmake; do not edit.\n"
  "namespace automode::runner {\n"
  "extern const char kViewerTemplate[];\n"
  "const char kViewerTemplate[] = R\"automode_viewer(${content})automode_viewer\";\n"
  "}  // namespace automode::runner\n")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
