# Writes a C++ source holding the ASP programs as string constants, so the installed binary
# needs no data files while the ASP text itself stays in .lp files.
# The learned policy kernel (configs/policy_kernel.json) is embedded the same way.
# Usage: cmake -DOUTPUT=file.cpp -DRULES=rules.lp -DMULTISHOT=multishot.lp -DKERNEL=kernel.json -P embed_lp.cmake
file(READ "${RULES}" rules)
file(READ "${MULTISHOT}" multishot)
file(READ "${KERNEL}" kernel)
file(WRITE "${OUTPUT}.tmp"
  "// Generated from core/kb/*.lp and configs/policy_kernel.json by core/embed_lp.cmake; do not edit.\n"
  "namespace aspomdp {\n"
  "extern const char* const kKbRulesLp;\n"
  "extern const char* const kKbMultiShotLp;\n"
  "extern const char* const kPolicyKernelJson;\n"
  "const char* const kKbRulesLp = R\"ASPLP(${rules})ASPLP\";\n"
  "const char* const kKbMultiShotLp = R\"ASPLP(${multishot})ASPLP\";\n"
  "const char* const kPolicyKernelJson = R\"KERNEL(${kernel})KERNEL\";\n"
  "}  // namespace aspomdp\n")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
