// A KB's own ASP program (a "programs" entry, or prior --lp), checked before clingo reads it.
// Clingo would read whatever a program names: a FIFO or device for ever, a folder as an empty
// program, /proc files, any file on the machine through #include, and with a clingo built with
// Python or Lua, #script would run code. So the program and every file it includes, however
// deep, obey one rule: after resolving links it is a regular file of at most 16 MiB, not under
// /proc, /sys or /dev (nor on a proc or sysfs file system elsewhere), inside the KB's folder
// unless the KB says "include_outside": true. <...> includes and #script are refused.
//
// Includes are found by reading the text as clingo 5.4's lexer does, measured with the gringo
// binary (see program_file.cpp), and resolved as clingo resolves them: the name as given (from
// the current folder, or absolute) if something exists there, else beside the including file.
// Where clingo's lexer would report an error and read on out of step (a string with an escape
// it does not know, a control character), the program is refused rather than guessed at.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace aspomdp {

struct ProgramRules {
  std::filesystem::path root;    // the program and its includes must stay inside this folder
  bool include_outside = false;  // ... unless this is set
  std::string source;            // who names the program, for messages: kb.json: programs "x.lp"
};

// Throws InputError (one line: the source, the including file and line, the offending path).
// Returns the files the program includes, each once, in the order clingo reads them (what the
// run's identity records beside the program).
std::vector<std::filesystem::path> check_program(const std::filesystem::path& program,
                                                 const ProgramRules& rules);

}  // namespace aspomdp
