# Writes a C++ source holding the ASP programs as string constants, so the installed binary
# needs no data files while the ASP text itself stays in .lp files.
# Usage: cmake -DOUTPUT=file.cpp -DRULES=rules.lp -DMULTISHOT=multishot.lp -P embed_lp.cmake
file(READ "${RULES}" rules)
file(READ "${MULTISHOT}" multishot)
file(WRITE "${OUTPUT}.tmp"
  "// Generated from core/kb/*.lp by core/embed_lp.cmake; do not edit.\n"
  "namespace aspomdp {\n"
  "extern const char* const kKbRulesLp;\n"
  "extern const char* const kKbMultiShotLp;\n"
  "const char* const kKbRulesLp = R\"ASPLP(${rules})ASPLP\";\n"
  "const char* const kKbMultiShotLp = R\"ASPLP(${multishot})ASPLP\";\n"
  "}  // namespace aspomdp\n")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
