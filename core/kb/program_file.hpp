// A KB's own ASP program (a "programs" entry, or prior --lp), checked before clingo reads it.
// Clingo would read whatever a program names: a FIFO or device for ever, a folder as an empty
// program, any file on the machine through #include, and with a clingo built with Python or
// Lua, #script would run code. So a program and every file it includes must be a regular file
// of at most 16 MiB, an #include must name a file inside the KB's folder (unless the KB says
// "include_outside": true), <...> includes and #script are refused. Includes are resolved as
// clingo resolves them: the name as given (from the current folder, or absolute) if that file
// exists, else beside the file that includes it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace aspomdp {

struct ProgramRules {
  std::filesystem::path root;    // includes must stay inside this folder
  bool include_outside = false;  // ... unless this is set
  std::string source;            // who names the program, for messages ("kb.json: programs")
};

// Throws InputError naming the file and line. Returns the files the program includes, each
// once, in the order clingo reads them (what the run's identity records beside the program).
std::vector<std::filesystem::path> check_program(const std::filesystem::path& program,
                                                 const ProgramRules& rules);

}  // namespace aspomdp
