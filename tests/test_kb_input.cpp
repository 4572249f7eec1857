// Bad knowledge-base files: each is refused with one line naming the file and the entry.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/base/text.hpp"
#include "core/kb/asp.hpp"
#include "core/kb/kb_spec.hpp"
#include "core/kb/program_file.hpp"
#include "tests/test_support.hpp"

namespace aspomdp {
namespace {

std::string error_of(const std::string& json) {
  try {
    testing::kb_from_json(json);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

const std::string kGood = R"({"rooms": ["bedroom", "study"],
  "classes": {"object": null, "book": "object", "cookbook": "book"},
  "defaults": [{"class": "book", "room": "study", "weak_exceptions": ["cookbook"]}],
  "objects": [{"name": "prml", "class": "book", "room": "study"}, {"name": "spices", "class": "cookbook"}]})";

std::string with(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(KbInput, GoodFileParses) {
  const KbSpec kb = testing::kb_from_json(kGood);
  EXPECT_EQ(kb.rooms.size(), 2u);
  EXPECT_EQ(kb.classes.size(), 3u);
  EXPECT_EQ(kb.objects.size(), 2u);
  EXPECT_EQ(kb.objects[1].room, std::nullopt);
  EXPECT_EQ(kb.classes.name(kb.classes.root()), "object");
  EXPECT_EQ(kb.steps, 2);
}

TEST(KbInput, MalformedJsonNamesLineAndColumn) {
  const std::string message = error_of("{\"rooms\": [\"a\",\n  \"b\" \"c\"]}");
  EXPECT_EQ(message.rfind("test.json:2:", 0), 0u) << message;
  EXPECT_NE(message.find("malformed JSON"), std::string::npos) << message;
}

TEST(KbInput, UnknownClassSuggestsTheNearest) {
  EXPECT_EQ(error_of(with(kGood, R"("class": "cookbook"})", R"("class": "cokbook"})")),
            "test.json: objects[1] \"spices\".class: unknown class \"cokbook\" (did you mean "
            "\"cookbook\"?)");
}

TEST(KbInput, UnknownRoom) {
  EXPECT_EQ(
      error_of(with(kGood, R"("room": "study"},)", R"("room": "studdy"},)")),
      "test.json: objects[0] \"prml\".room: unknown room \"studdy\" (did you mean \"study\"?)");
  EXPECT_EQ(error_of(with(kGood, R"("room": "study", "weak)", R"("room": "attic", "weak)")),
            "test.json: defaults[0].room: unknown room \"attic\"; the KB's rooms: bedroom, study");
}

TEST(KbInput, CycleInTheClassTree) {
  const std::string message = error_of(with(kGood, R"("book": "object")", R"("book": "cookbook")"));
  EXPECT_NE(message.find("test.json: classes: cycle in the class tree: "), std::string::npos)
      << message;
  EXPECT_NE(message.find("book -> cookbook -> book"), std::string::npos) << message;
}

TEST(KbInput, DuplicateObjectName) {
  EXPECT_EQ(error_of(with(kGood, R"("name": "spices")", R"("name": "prml")")),
            "test.json: objects[1] \"prml\": duplicate object name (first at objects[0])");
}

TEST(KbInput, MoreThanOneRoot) {
  EXPECT_NE(error_of(with(kGood, R"("book": "object")", R"("book": null)"))
                .find("exactly one root (a class with parent null), found 2: book, object"),
            std::string::npos);
}

TEST(KbInput, TheGroundingBudgetIsChecked) {
  EXPECT_EQ(testing::kb_from_json(
                R"({"rooms": ["r"], "classes": {"o": null}, "defaults": [], "objects": [],
      "grounding_seconds": 5, "grounding_megabytes": 300})")
                .grounding_megabytes,
            300);
  EXPECT_EQ(
      error_of(
          R"({"rooms": ["r"], "classes": {"o": null}, "defaults": [], "objects": [], "grounding_seconds": 0})"),
      "test.json: top level: \"grounding_seconds\" = 0 is outside [0.01, 1e+06]");
}

TEST(KbInput, OtherMistakes) {
  EXPECT_EQ(error_of(with(kGood, R"("defaults")", R"("defualts")")),
            "test.json: top level: unknown key \"defualts\" (did you mean \"defaults\"?); valid "
            "keys: rooms, classes, "
            "defaults, objects, steps, programs, include_outside, grounding_seconds, "
            "grounding_megabytes, description");
  EXPECT_EQ(error_of(with(kGood, R"(["cookbook"])", R"(["object"])")),
            "test.json: defaults[0]: weak_exceptions: \"object\" is not a subclass of \"book\"");
  EXPECT_EQ(error_of(with(kGood, R"("name": "prml")", R"("name": "Prml")")),
            "test.json: objects[0] \"Prml\": \"Prml\" is not a valid name (use a lowercase letter, "
            "then letters, digits or _)");
  EXPECT_EQ(error_of(with(kGood, R"("cookbook": "book")", R"("cookbook": "bok")")),
            "test.json: classes.cookbook: unknown parent class \"bok\" (did you mean \"book\"?)");
  EXPECT_EQ(error_of(R"({"rooms": [], "classes": {"object": null}, "objects": []})"),
            "test.json: top level: \"rooms\" is empty");
  EXPECT_EQ(error_of(with(kGood, R"("name": "spices", "class": "cookbook")",
                          R"("name": "spices", "class": "cookbook", "on": "shelf")")),
            "test.json: objects[1] \"spices\".on: unknown object \"shelf\"");
}

// "on" chains must end: a cycle of any length is refused when the KB is read, so that
// `prior`, `answer-set`, `trial` and `run` all refuse it alike, and nothing loops on it.
TEST(KbInput, ObjectsStandingOnEachOtherInACycle) {
  const std::string three = R"({"rooms": ["a"], "classes": {"object": null},
    "objects": [{"name": "x", "class": "object", "on": "y"}, {"name": "y", "class": "object", "on": "z"},
                {"name": "z", "class": "object", "on": "x"}, {"name": "w", "class": "object", "on": "x"}]})";
  EXPECT_EQ(error_of(three),
            "test.json: objects stand on each other in a cycle (x on y on z on x): an \"on\" "
            "chain must end on an object that stands on nothing");
  const auto kb = [](const std::string& x_on, const std::string& y_on) {
    return R"({"rooms": ["a"], "classes": {"object": null}, "objects": [)"
           R"({"name": "x", "class": "object")" +
           x_on + R"(}, {"name": "y", "class": "object")" + y_on +
           R"(}, {"name": "z", "class": "object", "on": "y"}]})";
  };
  EXPECT_NE(error_of(kb(R"(, "on": "y")", R"(, "on": "z")")).find("(y on z on y)"),
            std::string::npos)
      << error_of(kb(R"(, "on": "y")", R"(, "on": "z")"));
  const std::string chain = kb(R"(, "on": "y")", "");  // x on y, z on y: no cycle
  EXPECT_EQ(error_of(chain), "(accepted)");
  EXPECT_EQ(testing::kb_from_json(chain).objects[0].on, 1);
}

TEST(KbInput, MissingFile) {
  try {
    load_kb("/nonexistent/kb.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/kb.json: cannot open file");
  }
}

TEST(KbInput, RequireClassForATarget) {
  const KbSpec kb = testing::kb_from_json(kGood);
  EXPECT_EQ(kb.require_class("cookbook", "--target"), kb.classes.find("cookbook"));
  try {
    kb.require_class("cookbok", "--target");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "test.json: --target: unknown class \"cookbok\" (did you mean \"cookbook\"?)");
  }
}

TEST(Text, EditDistanceAndSuggestions) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(did_you_mean("studdy", {"bedroom", "study"}), " (did you mean \"study\"?)");
  EXPECT_EQ(did_you_mean("garage", {"bedroom", "study"}), "");
  EXPECT_TRUE(is_asp_identifier("coffee_machine1"));
  EXPECT_FALSE(is_asp_identifier("coffee machine"));
  EXPECT_FALSE(is_asp_identifier("_x"));
  EXPECT_FALSE(is_asp_identifier("not"));
}

// "steps": 4294967298 once wrapped to 2; a folder given as a program was accepted.
TEST(KbInput, StepsAndProgramsAreCheckedNotCoerced) {
  const auto dir = testing::temp_dir("kb_steps_programs");
  std::filesystem::create_directories(dir / "folder.lp");
  auto error = [&](const std::string& extra) {
    try {
      testing::kb_from_json(
          R"({"rooms": ["a"], "classes": {"object": null}, "objects": [], )" + extra + "}", dir);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(error(R"("steps": 4294967298)").find("\"steps\" must be an integer in 1..100"),
            std::string::npos);
  EXPECT_NE(error(R"("programs": ["folder.lp"])").find("not a regular file"), std::string::npos);
}

// ---- A KB's programs and what they include (core/kb/program_file.hpp) ----

// A folder kb/ holding the KB, beside secret/ which it may not reach.
struct IncludeFolders {
  // A folder of each test's own: ctest runs the tests of this file side by side.
  std::filesystem::path dir =
      testing::temp_dir(std::string("kb_includes_") +
                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::path kb = dir / "kb";
  std::string k = kb.string();  // for expected messages
  IncludeFolders() {
    std::filesystem::create_directories(kb / "rules");
    std::filesystem::create_directories(dir / "secret");
    testing::write_file(dir / "secret" / "x.lp", "holds(secret_fact, 1).\n");
    testing::write_file(dir / "elsewhere.lp", "holds(elsewhere_fact, 1).\n");
    testing::write_file(kb / "rules" / "in.lp", "holds(inside_fact, 1).\n");
  }
  // The KB's refusal, or "(accepted)". Parsed in a child process: a check that blocks on a
  // FIFO or a device then fails the test as "(hung)" instead of hanging it.
  std::string refusal(const nlohmann::json& programs, bool outside = false) const {
    nlohmann::json document = {{"rooms", {"a"}},
                               {"classes", {{"object", nullptr}}},
                               {"objects", nlohmann::json::array()},
                               {"programs", programs}};
    if (outside) document["include_outside"] = true;
    int out[2];
    if (::pipe(out) != 0) return "(no pipe)";
    const pid_t child = ::fork();
    if (child == 0) {
      std::string said = "(accepted)";
      try {
        testing::kb_from_json(document.dump(), kb);
      } catch (const InputError& e) {
        said = e.what();
      } catch (const std::exception& e) {
        said = std::string("(not an InputError) ") + e.what();
      }
      (void)!::write(out[1], said.data(), said.size());
      ::_exit(0);
    }
    ::close(out[1]);
    int status = 0;
    for (int waited = 0; ::waitpid(child, &status, WNOHANG) == 0; ++waited) {
      if (waited == 2000) {  // 20 s: the check reads small files only, in milliseconds
        ::kill(child, SIGKILL);
        ::waitpid(child, &status, 0);
        ::close(out[0]);
        return "(hung)";
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::string said(4096, '\0');
    const ssize_t n = ::read(out[0], said.data(), said.size());
    ::close(out[0]);
    said.resize(n > 0 ? static_cast<size_t>(n) : 0);
    return said;
  }
  std::string with_main(const std::string& text, bool outside = false) const {
    testing::write_file(kb / "main.lp", text);
    return refusal({"main.lp"}, outside);
  }
  std::string outside_message(const std::string& name, const std::string& path) const {
    return "#include \"" + name + "\": " + path + " is outside the KB's folder " + k +
           " (the KB may allow it with \"include_outside\": true)";
  }
};

#define EXPECT_HAS(text, fragment) EXPECT_NE((text).find(fragment), std::string::npos) << (text)

// Whatever stands between #include and its file name (clingo reads on over all of it), the
// name is checked.
TEST(KbPrograms, IncludesBehindWhitespaceAndCommentsAreChecked) {
  const IncludeFolders f;
  const std::string secret = f.outside_message("../secret/x.lp", f.k + "/../secret/x.lp");
  EXPECT_EQ(f.with_main("#include\n\"../secret/x.lp\".\n"),
            "test.json: programs \"main.lp\": " + f.k + "/main.lp:1: " + secret);
  EXPECT_HAS(f.with_main("p.\n#include\r\"../secret/x.lp\".\n"), "main.lp:2: " + secret);
  EXPECT_HAS(f.with_main("#include%* c *%\"../secret/x.lp\".\n"), "main.lp:1: " + secret);
  EXPECT_HAS(f.with_main("#include % c\n\"../secret/x.lp\".\n"), "main.lp:1: " + secret);
  EXPECT_HAS(f.with_main("#include %* %* *% % *%\n *% \"../secret/x.lp\".\n"), secret);
  EXPECT_HAS(f.with_main("#include\t \r\n\"../secret/x.lp\" .\n"), secret);
  // The name is unescaped as clingo unescapes it: it opens a"/../../secret/x.lp.
  std::filesystem::create_directories(f.kb / "a\"");
  testing::write_file(f.kb / "a\\", "p.\n");
  EXPECT_HAS(f.with_main("#include \"a\\\"/../../secret/x.lp\".\n"),
             f.outside_message("a\\\"/../../secret/x.lp", f.k + "/a\"/../../secret/x.lp"));
}

// What clingo's lexer would misread (it reports an error and reads on, out of step) is refused
// rather than guessed at: after \q the rest of the line has strings and code swapped, and
// clingo reads the include that stands inside quotes here (measured: a FIFO there blocks it).
TEST(KbPrograms, TextClingoWouldReadOutOfStepIsRefused) {
  const IncludeFolders f;
  const std::string at = "test.json: programs \"main.lp\": " + f.k + "/main.lp:";
  EXPECT_EQ(f.with_main("p(\"\\q\"). q(\" . #include \"../secret/x.lp\". \").\n"),
            at + "1: \\q in a string: clingo knows only \\\" \\\\ and \\n, and reads on out of "
                 "step after any other");
  EXPECT_EQ(f.with_main("p(\"a\nb\").\n"),
            at + "1: a line break inside a string: clingo would read on out of step");
  EXPECT_EQ(f.with_main("p.\n\np(\"a)."), at + "3: a string is not closed: clingo would read on "
                                               "out of step");
  EXPECT_EQ(f.with_main("#include\f\"rules/in.lp\".\n"),
            at + "1: #include must be followed by a quoted file name");
  EXPECT_EQ(f.with_main("#include_x \"rules/in.lp\".\n"),
            at + "1: #include must be followed by a quoted file name");
  EXPECT_EQ(f.with_main("p.\n\v#include \"rules/in.lp\".\n"),
            at + "2: control character 11 outside a comment: clingo would read on out of step");
  EXPECT_EQ(f.with_main(std::string("p.\nq. % \0\n", 10)),
            at + "2: a NUL byte: not a program clingo can read");
  EXPECT_EQ(f.with_main("#include \"rules/\\nin.lp\".\n"),
            at + "1: #include \"rules/\\nin.lp\": a control character in the name");
}

// A FIFO or a device named by an include, or a /proc file, is refused before anything opens it.
TEST(KbPrograms, FifosDevicesAndProcAreRefusedWithoutReading) {
  const IncludeFolders f;
  ASSERT_EQ(::mkfifo((f.dir / "secret" / "fifo").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo((f.kb / "fifo.lp").c_str(), 0600), 0);
  EXPECT_HAS(f.with_main("#include\n\"../secret/fifo\".\n"),
             "#include \"../secret/fifo\": " + f.k + "/../secret/fifo: not a regular file");
  EXPECT_HAS(f.with_main("#include\n\"fifo.lp\".\n"),
             "#include \"fifo.lp\": " + f.k + "/fifo.lp: not a regular file");
  EXPECT_HAS(f.refusal({"fifo.lp"}),
             "programs \"fifo.lp\": " + f.k + "/fifo.lp: not a regular file");
  EXPECT_HAS(f.with_main("#include\n\"/dev/zero\".\n", true),
             "main.lp:1: #include \"/dev/zero\": /dev/zero: under /dev, which no KB may read");
  EXPECT_HAS(f.refusal({"/proc/self/environ"}, true),
             "test.json: programs \"/proc/self/environ\": /proc/self/environ (/proc/");
  EXPECT_HAS(f.with_main("#include \"/proc/self/environ\".\n", true),
             "main.lp:1: #include \"/proc/self/environ\": /proc/self/environ (/proc/");
}

// A program named in "programs" reaches no further than an #include of it could.
TEST(KbPrograms, ProgramsObeyTheRulesIncludesObey) {
  const IncludeFolders f;
  EXPECT_EQ(f.refusal({"../elsewhere.lp"}),
            "test.json: programs \"../elsewhere.lp\": " + f.k +
                "/../elsewhere.lp is outside the KB's folder " + f.k +
                " (the KB may allow it with \"include_outside\": true)");
  EXPECT_HAS(f.refusal({(f.dir / "elsewhere.lp").string()}), "is outside the KB's folder");
  std::filesystem::create_symlink(f.dir / "secret" / "x.lp", f.kb / "link.lp");
  const std::string link = f.k + "/link.lp (" + (f.dir / "secret" / "x.lp").string() + ")";
  EXPECT_HAS(f.refusal({"link.lp"}), "programs \"link.lp\": " + link + " is outside");
  EXPECT_HAS(f.with_main("#include \"link.lp\".\n"),
             "#include \"link.lp\": " + link + " is outside");
  std::filesystem::create_directory_symlink(f.dir / "secret", f.kb / "folder");
  EXPECT_HAS(f.with_main("#include \"folder/x.lp\".\n"), "folder/x.lp (");
  // Deeper includes obey the same rules, named by the file and line that include them.
  testing::write_file(f.kb / "rules" / "deep.lp", "p.\n#include\n\"../../secret/x.lp\".\n");
  EXPECT_HAS(f.with_main("#include \"rules/deep.lp\".\n"),
             "test.json: programs \"main.lp\": " + f.k + "/rules/deep.lp:2: " +
                 f.outside_message("../../secret/x.lp", f.k + "/rules/../../secret/x.lp"));
}

// What stays allowed: includes inside the folder however they are spelled, and with
// "include_outside": true, files beyond it, but never /proc, /sys or /dev.
TEST(KbPrograms, IncludesInsideTheFolderAndIncludeOutside) {
  const IncludeFolders f;
  std::filesystem::create_symlink("rules/in.lp", f.kb / "inner_link.lp");
  testing::write_file(
      f.kb / "main.lp",
      "#include\n\"rules/in.lp\".\n#include %* c *% \"inner_link.lp\".\n"
      "note(\"#include \\\"../secret/x.lp\\\".\").\n%* #include \"/dev/zero\". *%\n");
  const KbSpec kb = testing::kb_from_json(
      R"({"rooms": ["a"], "classes": {"object": null}, "objects": [], "programs": ["main.lp"]})",
      f.kb);
  // inner_link.lp is rules/in.lp, which clingo reads once.
  ASSERT_EQ(kb.included.size(), 1u);
  EXPECT_EQ(kb.included[0], f.kb / "rules/in.lp");
  EXPECT_EQ(f.with_main("#include \"../secret/x.lp\".\n", true), "(accepted)");
  EXPECT_EQ(f.refusal({"../elsewhere.lp"}, true), "(accepted)");
  EXPECT_HAS(f.with_main("#include \"/proc/self/environ\".\n", true), "under /proc");
  EXPECT_HAS(f.refusal({"/dev/zero"}, true), "/dev/zero: under /dev, which no KB may read");
}

// The includes the checker finds are the files clingo's own parser reads, for every comment,
// whitespace and string form measured (each file read holds a statement, so the parser says
// where it came from).
TEST(KbPrograms, TheCheckerFindsTheFilesClingoReads) {
  const IncludeFolders f;
  for (const char* name : {"a.lp", "b.lp", "c.lp", "d.lp", "q\"uote.lp"})
    testing::write_file(f.kb / name, std::string("holds(read_") + name[0] + ", 1).\n");
  const std::vector<std::string> programs = {
      "#include\n\"a.lp\".\n#include\r\"b.lp\".",
      "#include%* c *%\"a.lp\".\n#include % c\n\"b.lp\".",
      "%* %* *% #include \"a.lp\". *% #include \"b.lp\".",   // block comments nest
      "%* % *%\n #include \"a.lp\". *% #include \"b.lp\".",  // % inside hides *%
      "%* % *%\r *% #include \"a.lp\". \n *% #include \"b.lp\".",
      "% comment\r#include \"a.lp\".\n#include \"b.lp\".",  // a CR does not end a % comment
      "%*%\n#include \"a.lp\".\n*% #include \"b.lp\".",
      "%**% #include \"a.lp\".",
      "p(\"%\"). #include \"a.lp\". q(\"%*\"). #include \"b.lp\".",
      "p(\"\\\" #include \\\"c.lp\\\".\"). #include \"d.lp\".",
      "#include \"q\\\"uote.lp\". #include \"a.lp\" .",
      "#include \"a.lp\"\n.\n#include \"a.lp\". #include \"./a.lp\".",
      "% #include \"c.lp\".\n#include \"a.lp\". %* unclosed #include \"b.lp\".",
  };
  for (const std::string& program : programs) {
    const auto main = testing::write_file(f.kb / "main.lp", program + "\n");
    std::vector<std::string> checked;
    for (const auto& file : check_program(main, {f.kb, false, "test"}))
      checked.push_back(std::filesystem::canonical(file).string());
    std::vector<std::string> read;
    for (const std::string& file : asp::files_clingo_reads(main.string())) {
      if (file != main.string()) read.push_back(std::filesystem::canonical(file).string());
    }
    EXPECT_EQ(checked, read) << program;
    EXPECT_FALSE(checked.empty()) << program;
  }
}

}  // namespace
}  // namespace aspomdp
