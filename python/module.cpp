// aspomdp._aspomdp: the C++ side of the Python module (python/aspomdp/__init__.py is the
// public side). Every function runs the same code as the CLI command of the same name, so a
// result from Python is the CLI's, value for value; JSON crosses over as text (json.loads).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <climits>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "core/kb/kb_spec.hpp"
#include "core/kb/knowledge_base.hpp"
#include "experiments/experiment.hpp"
#include "experiments/files.hpp"
#include "experiments/kb_report.hpp"
#include "experiments/outputs.hpp"
#include "experiments/pipeline/pipeline.hpp"
#include "experiments/trial_request.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

// Set by SIGTERM while a call is under way and Python leaves SIGTERM to its default.
static std::atomic<int> terminate_requested{0};
extern "C" void aspomdp_python_on_sigterm(int) { terminate_requested.store(1); }

namespace aspomdp {
namespace {

py::object to_python(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

// Python values checked as the CLI checks its options: a wrong type is a TypeError, a wrong
// value a ValueError, each naming the parameter (pybind11 alone would raise RuntimeError
// "Unable to cast Python instance to C++ type").
std::string type_name(py::handle value) {
  return py::str(py::type::of(value).attr("__name__")).cast<std::string>();
}

// A value for a message: str() of an int of thousands of digits raises (Python's limit on
// int-to-text conversion), and would fill the screen anyway.
std::string shown(py::handle value) {
  if (PyLong_Check(value.ptr())) {
    const int64_t bits = value.attr("bit_length")().cast<int64_t>();
    if (bits > 128) return "an int of " + std::to_string(bits) + " bits";
  }
  return py::repr(value).cast<std::string>();
}

// An int, or what stands for one (numpy's integers: __index__); not a bool.
uint64_t whole_number(py::handle value, const std::string& name) {
  if (!PyIndex_Check(value.ptr()) || PyBool_Check(value.ptr()))
    throw py::type_error(name + " must be an int, not " + type_name(value));
  const py::object number = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
  if (!number) throw py::error_already_set();
  const unsigned long long n = PyLong_AsUnsignedLongLong(number.ptr());
  if (PyErr_Occurred()) {  // negative, or beyond 64 bits
    PyErr_Clear();
    throw py::value_error(name + " = " + shown(value) +
                          ": must be a whole number in 0 .. 2^64 - 1");
  }
  return n;
}

// Every number parameter is a probability: infinity and NaN are no value of any.
double real_number(py::handle value, const std::string& name) {
  if (!(PyIndex_Check(value.ptr()) || PyFloat_Check(value.ptr())) || PyBool_Check(value.ptr()))
    throw py::type_error(name + " must be a number, not " + type_name(value));
  const double x = PyFloat_AsDouble(value.ptr());
  if (PyErr_Occurred()) {  // an int beyond a double's range
    PyErr_Clear();
    throw py::value_error(name + " = " + shown(value) + ": beyond the range of a float");
  }
  if (!std::isfinite(x))
    throw py::value_error(name + " = " + shown(value) + ": not a finite number");
  return x;
}

bool truth_value(py::handle value, const std::string& name) {
  if (!PyBool_Check(value.ptr()))
    throw py::type_error(name + " must be True or False, not " + type_name(value));
  return value.ptr() == Py_True;
}

// Text crosses over as UTF-8, which a lone surrogate ("\ud800") has no encoding in; a NUL would
// cut a path short where the operating system reads it.
std::string text(py::handle value, const std::string& name) {
  if (!PyUnicode_Check(value.ptr()))
    throw py::type_error(name + " must be a str, not " + type_name(value));
  Py_ssize_t size = 0;
  const char* utf8 = PyUnicode_AsUTF8AndSize(value.ptr(), &size);
  if (utf8 == nullptr) {
    PyErr_Clear();
    throw py::value_error(name + " is not UTF-8 text (it holds a lone surrogate)");
  }
  std::string out(utf8, static_cast<size_t>(size));
  if (out.find('\0') != std::string::npos)
    throw py::value_error(name + " contains a NUL character");
  return out;
}

std::vector<std::string> texts(py::handle value, const std::string& name) {
  if (!(PyList_Check(value.ptr()) || PyTuple_Check(value.ptr())))
    throw py::type_error(name + " must be a list of str, not " + type_name(value));
  std::vector<std::string> out;
  for (py::handle item : value) out.push_back(text(item, name + " item"));
  return out;
}

// JSON as the CLI would read it from a file: NaN and infinity are not JSON, and Python's
// json.dumps would write them anyway. (The package checks a dict first, naming the bad entry.)
nlohmann::json from_python(py::handle value, const std::string& name) {
  std::string dumped;
  try {
    dumped = py::module_::import("json")
                 .attr("dumps")(value, py::arg("allow_nan") = false)
                 .cast<std::string>();
  } catch (const py::error_already_set& e) {
    if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_TypeError) &&
        !e.matches(PyExc_RecursionError))
      throw;
    throw py::value_error(name + ": not JSON (" + std::string(e.what()) + ")");
  }
  try {
    return nlohmann::json::parse(dumped);
  } catch (const nlohmann::json::parse_error& e) {  // a lone surrogate, escaped by json.dumps
    throw py::value_error(name + ": not JSON (" + std::string(e.what()) + ")");
  }
}

// One call's stop flag and temporary folder, shared by the call and its worker thread (which
// may outlive the call, see run_interruptibly) and listed while it lives, so that a SIGTERM
// stops every call and removes every folder.
struct Call {
  std::atomic<int> stop{0};  // this call's alone: a signal for it stops no other call's work
  std::mutex mutex;
  std::condition_variable finished;
  bool running = false;  // the worker has started and not yet ended
  std::exception_ptr failure;
  fs::path folder;  // empty: none

  explicit Call(bool with_folder);
  ~Call();
  Call(const Call&) = delete;
  Call& operator=(const Call&) = delete;
};

struct Calls {
  std::mutex mutex;
  std::set<Call*> live;
  int under_way = 0;  // calls holding a TerminationGuard
  bool handling_sigterm = false;
};

// Never destroyed: a detached worker may end after static destructors have run.
Calls*& calls_slot() {
  static Calls* all = new Calls;
  return all;
}

Calls& calls() { return *calls_slot(); }

// The process id in "aspomdp_python_<pid>_<random>", if `name` is such a name.
std::optional<pid_t> folder_pid(const std::string& name) {
  const std::string prefix = "aspomdp_python_";
  const size_t underscore = name.find('_', prefix.size());
  if (name.rfind(prefix, 0) != 0 || underscore == std::string::npos) return std::nullopt;
  long pid = 0;
  const char* last = name.data() + underscore;
  const auto [end, error] = std::from_chars(name.data() + prefix.size(), last, pid);
  if (error != std::errc() || end != last || pid <= 0 || pid > INT_MAX) return std::nullopt;
  return static_cast<pid_t>(pid);
}

// The folders of processes that died without removing theirs (SIGKILL; or SIGTERM while no call
// was under way): "aspomdp_python_<pid>_<random>", this user's, its process gone. A pid that has
// been reused by then keeps its folder until that process ends too.
void remove_orphaned_folders(const fs::path& temp) {
  std::vector<fs::path> orphans;
  std::error_code ec;
  for (fs::directory_iterator it(temp, ec), end; !ec && it != end; it.increment(ec)) {
    const std::optional<pid_t> pid = folder_pid(it->path().filename().string());
    if (!pid || *pid == getpid()) continue;
    struct stat info {};
    if (lstat(it->path().c_str(), &info) != 0 || !S_ISDIR(info.st_mode) || info.st_uid != getuid())
      continue;
    // EPERM: the pid is another user's process now, so not ours; only ESRCH says it is gone.
    if (kill(*pid, 0) != 0 && errno == ESRCH) orphans.push_back(it->path());
  }
  for (const fs::path& orphan : orphans) fs::remove_all(orphan, ec);
}

// A folder of this call's own under the system temp dir (mode 0700), named with this process's
// id so that another process can tell when it has been orphaned.
fs::path make_folder() {
  const fs::path temp = fs::temp_directory_path();
  remove_orphaned_folders(temp);
  std::string name = (temp / ("aspomdp_python_" + std::to_string(getpid()) + "_XXXXXX")).string();
  if (mkdtemp(name.data()) == nullptr)
    throw InputError("cannot create a folder in " + temp.string() + ": " + std::strerror(errno));
  return name;
}

Call::Call(bool with_folder) {
  if (with_folder) folder = make_folder();
  const std::lock_guard<std::mutex> lock(calls().mutex);
  calls().live.insert(this);
}

Call::~Call() {
  {
    const std::lock_guard<std::mutex> lock(calls().mutex);
    calls().live.erase(this);
  }
  std::error_code ignored;
  if (!folder.empty()) fs::remove_all(folder, ignored);
}

void remove_every_folder() {
  const std::lock_guard<std::mutex> lock(calls().mutex);
  std::error_code ignored;
  for (Call* call : calls().live)
    if (!call->folder.empty()) fs::remove_all(call->folder, ignored);
}

// SIGTERM's default kills the process at once, leaving a run's folder: instead every call is
// stopped (given 2 s to wind down), every folder removed, and the process then killed by the
// same SIGTERM, as if nothing had been in the way.
[[noreturn]] void terminate_now() {
  Calls& all = calls();
  {
    const std::lock_guard<std::mutex> lock(all.mutex);
    for (Call* call : all.live) call->stop = SIGTERM;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  for (bool busy = true; busy && std::chrono::steady_clock::now() < deadline;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const std::lock_guard<std::mutex> lock(all.mutex);
    busy = std::any_of(all.live.begin(), all.live.end(), [](Call* call) {
      const std::lock_guard<std::mutex> running(call->mutex);
      return call->running;
    });
  }
  remove_every_folder();
  std::signal(SIGTERM, SIG_DFL);
  sigset_t terminate;
  sigemptyset(&terminate);
  sigaddset(&terminate, SIGTERM);
  pthread_sigmask(SIG_UNBLOCK, &terminate, nullptr);
  raise(SIGTERM);
  std::_Exit(128 + SIGTERM);
}

// For the length of a call: catches SIGTERM when Python leaves it to its default (a Python
// handler, or SIG_IGN, is left alone: Python runs the handler, see watch()).
class TerminationGuard {
 public:
  TerminationGuard() {
    Calls& all = calls();
    const std::lock_guard<std::mutex> lock(all.mutex);
    if (all.under_way++ > 0) return;
    struct sigaction current {};
    sigaction(SIGTERM, nullptr, &current);
    if ((current.sa_flags & SA_SIGINFO) == 0 && current.sa_handler == SIG_DFL) {
      struct sigaction ours {};
      ours.sa_handler = aspomdp_python_on_sigterm;
      sigemptyset(&ours.sa_mask);
      sigaction(SIGTERM, &ours, nullptr);
      all.handling_sigterm = true;
    }
  }
  ~TerminationGuard() {
    Calls& all = calls();
    {
      const std::lock_guard<std::mutex> lock(all.mutex);
      if (--all.under_way == 0 && all.handling_sigterm) {
        all.handling_sigterm = false;
        struct sigaction current {};
        sigaction(SIGTERM, nullptr, &current);
        // Unless the program has set a handler of its own meanwhile.
        if ((current.sa_flags & SA_SIGINFO) == 0 && current.sa_handler == aspomdp_python_on_sigterm)
          std::signal(SIGTERM, SIG_DFL);
      }
    }
    if (terminate_requested.load() != 0) terminate_now();
  }
  TerminationGuard(const TerminationGuard&) = delete;
  TerminationGuard& operator=(const TerminationGuard&) = delete;
};

// Workers whose threads have not ended. One still running at exit (abandoned after Ctrl-C, or a
// daemon thread's) would go on using what exit() frees (function-local statics, memory whose
// allocator lock it may hold) and crash or hang the exiting process; with one alive the process
// ends without C++'s static destructors instead, as _exit would, with the status it was given.
// Registered from Python's atexit, so that it runs first among C's exit handlers.
std::atomic<int> workers_alive{0};

void end_without_destructors(int status, void*) {
  if (workers_alive.load() == 0) return;
  remove_every_folder();  // of the calls whose workers are still at it
  std::fflush(nullptr);
  std::_Exit(status);
}

// A child forked while a call was under way (multiprocessing's fork) has none of its parent's
// threads: it must neither wait for the parent's calls, nor remove their folders, nor count their
// workers, nor keep SIGTERM from killing it. (The old list is left as it is: another thread may
// have held its lock at the fork.)
void forget_the_parents_calls() {
  calls_slot() = new Calls;
  workers_alive.store(0);
  terminate_requested.store(0);
  struct sigaction current {};
  sigaction(SIGTERM, nullptr, &current);
  if ((current.sa_flags & SA_SIGINFO) == 0 && current.sa_handler == aspomdp_python_on_sigterm)
    std::signal(SIGTERM, SIG_DFL);
}

bool on_main_thread() {
  py::module_ threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

// Waits for the call's worker. On the main thread (the only one Python gives signals to) it runs
// Python's signal handlers every 50 ms; when one raises (Ctrl-C: KeyboardInterrupt) the call's
// own stop flag is set, and the wait ends when the work has wound down or after 0.5 s, whichever
// is first. Returns whether a handler raised (its exception is then set).
bool watch(Call& call, bool main_thread) {
  std::optional<std::chrono::steady_clock::time_point> give_up;
  std::unique_lock<std::mutex> lock(call.mutex);
  while (call.running) {
    call.finished.wait_for(lock, std::chrono::milliseconds(50));
    if (!call.running) break;
    if (terminate_requested.load() != 0) {
      lock.unlock();
      terminate_now();
    }
    if (give_up) {
      if (std::chrono::steady_clock::now() > *give_up) break;
      continue;
    }
    if (!main_thread) continue;
    lock.unlock();
    {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        call.stop = SIGINT;
        give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
      }
    }
    lock.lock();
  }
  return give_up.has_value();
}

// Runs `work` on a thread of its own with the GIL released, and returns its result (or throws
// its exception). A worker still busy when watch() gives up is detached: clingo's grounding
// cannot be interrupted, and waiting for one that never ends would make Ctrl-C useless. It keeps
// its stop flag set (a run stops at its next job), keeps a core busy until its work ends (for
// ever, if the grounding never does; only a new process gets it back), and then removes the
// call's folder.
template <class Result, class Work>
Result run_interruptibly(const std::shared_ptr<Call>& call, Work work) {
  auto result = std::make_shared<std::optional<Result>>();
  call->running = true;
  ++workers_alive;
  std::thread worker([call, result, work = std::move(work)]() mutable {
    std::exception_ptr failure;
    try {
      *result = work();
    } catch (...) {
      failure = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(call->mutex);
    call->failure = failure;
    call->running = false;
    call->finished.notify_all();
    --workers_alive;
  });
  const bool main_thread = on_main_thread();
  PyThreadState* const python = PyEval_SaveThread();
  const bool interrupted = watch(*call, main_thread);
  bool abandoned = false;
  {
    const std::lock_guard<std::mutex> lock(call->mutex);
    abandoned = call->running;
  }
  if (abandoned) {
    worker.detach();
  } else {
    worker.join();
  }
  // Not py::gil_scoped_release: a daemon thread that takes the GIL back while the interpreter
  // exits is ended by pthread_exit, whose unwinding would end the process from a noexcept
  // destructor; from here it unwinds this call like an exception (the worker already let go).
  PyEval_RestoreThread(python);
  if (interrupted) throw py::error_already_set();
  if (call->failure) std::rethrow_exception(call->failure);
  return std::move(**result);
}

// The experiment `config` names (a path) or holds (a dict, written into `folder` as the
// pipeline records and rereads its config); `config_path` is set to its file.
ExperimentConfig load_python_config(py::object config, const fs::path& folder,
                                    fs::path& config_path) {
  if (!py::isinstance<py::dict>(config)) {
    config_path = text(config, "config");
    return load_experiment(config_path);
  }
  // The files a dict names are taken from the current directory.
  nlohmann::json document = from_python(config, "config");
  for (const char* key : {"domain", "extends"}) {
    if (document.is_object() && document.contains(key) && document[key].is_string() &&
        fs::path(document[key].get<std::string>()).is_relative()) {
      document[key] = (fs::current_path() / document[key].get<std::string>()).string();
    }
  }
  config_path = folder / "config.json";
  std::ofstream(config_path) << document.dump(1);
  try {
    return load_experiment(config_path);
  } catch (const InputError& e) {
    // The dict's file is ours, in a folder the caller never sees: its errors name the dict.
    std::string message = e.what();
    for (size_t at; (at = message.find(config_path.string())) != std::string::npos;)
      message.replace(at, config_path.string().size(), "the config dict");
    throw InputError(message);
  }
}

// Runs an experiment exactly as `aspomdp run CONFIG --out TMP` would and returns the text of
// its trials.csv and summary.json.
py::tuple run(py::object config, py::object trials, py::object threads, py::object seed,
              py::object sets, py::object progress) {
  const std::optional<uint64_t> trial_count =
      trials.is_none() ? std::nullopt : std::optional(whole_number(trials, "trials"));
  const std::optional<uint64_t> master_seed =
      seed.is_none() ? std::nullopt : std::optional(whole_number(seed, "seed"));
  const uint64_t thread_count = whole_number(threads, "threads");
  if (thread_count > 4096)
    throw py::value_error("threads = " + std::to_string(thread_count) +
                          ": must be 0 (every core) .. 4096");
  PipelineOptions options;
  if (trial_count) options.overrides.push_back("trials=" + std::to_string(*trial_count));
  for (const std::string& s : texts(sets, "set")) options.overrides.push_back(s);
  options.progress = truth_value(progress, "progress");
  const TerminationGuard guard;
  const auto call = std::make_shared<Call>(true);
  auto experiment = std::make_shared<ExperimentConfig>(
      load_python_config(config, call->folder, options.config_path));
  for (const std::string& s : options.overrides) apply_override(*experiment, s);
  // Set as --seed sets it: any 64-bit seed (a --set seed= override is limited to 2^53).
  if (master_seed) experiment->seed = *master_seed;
  options.out = call->folder / "out";
  options.threads = static_cast<int>(thread_count);
  options.argv = {"python", "aspomdp.run"};
  options.stop = &call->stop;
  using Files = std::pair<std::string, std::string>;
  const Files files = run_interruptibly<Files>(call, [experiment, options] {
    run_pipeline(*experiment, options);
    const auto dir = options.out / experiment->name;
    return Files(read_file(dir / "trials.csv"), read_file(dir / "summary.json"));
  });
  return py::make_tuple(files.first, files.second);
}

py::object prior(py::object kb, py::object target, py::object defaults, py::object epsilon,
                 py::object exclusions) {
  KbRequest request;
  request.kb_path = text(kb, "kb");
  const std::string target_class = text(target, "target");
  request.no_defaults = !truth_value(defaults, "defaults");
  const double mixing = real_number(epsilon, "epsilon");
  request.exclusions = truth_value(exclusions, "exclusions");
  const TerminationGuard guard;
  const auto call = std::make_shared<Call>(false);
  return to_python(run_interruptibly<nlohmann::json>(call, [request, target_class, mixing] {
    return prior_report(request, target_class, mixing);
  }));
}

py::object answer_set(py::object kb, py::object defaults) {
  KbRequest request;
  request.kb_path = text(kb, "kb");
  request.no_defaults = !truth_value(defaults, "defaults");
  const TerminationGuard guard;
  const auto call = std::make_shared<Call>(false);
  return to_python(
      run_interruptibly<nlohmann::json>(call, [request] { return answer_set_report(request); }));
}

// The request's fields by name, as the package's trial() passes them, each checked under the
// name the caller used.
using FieldSetter = std::function<void(TrialRequest&, py::handle)>;

template <class T, class Read>
FieldSetter setter(T TrialRequest::*member, const char* name, Read read) {
  return [member, name, read](TrialRequest& r, py::handle value) { r.*member = read(value, name); };
}

const std::map<std::string, FieldSetter>& request_fields() {
  static const std::map<std::string, FieldSetter> fields = {
      {"config", setter(&TrialRequest::config, "domain", text)},
      {"strategy", setter(&TrialRequest::strategy, "strategy", text)},
      {"seed", setter(&TrialRequest::seed, "seed", whole_number)},
      {"trial", setter(&TrialRequest::trial, "trial", whole_number)},
      {"knowledge", setter(&TrialRequest::knowledge, "knowledge", real_number)},
      {"p_absent", setter(&TrialRequest::p_absent, "p_absent", real_number)},
      {"no_defaults", setter(&TrialRequest::no_defaults, "defaults", truth_value)},
      {"exclusions", setter(&TrialRequest::exclusions, "exclusions", truth_value)},
      {"kb_view", setter(&TrialRequest::kb_view, "kb_view", truth_value)},
      {"trace_belief", setter(&TrialRequest::trace_belief, "trace_belief", truth_value)},
      {"start", setter(&TrialRequest::start, "start", text)},
      {"metareasoning", setter(&TrialRequest::metareasoning, "metareasoning", text)},
      {"prior", setter(&TrialRequest::prior, "prior", text)},
      {"options", setter(&TrialRequest::options, "options", texts)},
      {"sets", setter(&TrialRequest::sets, "settings", texts)},
      {"target_classes", setter(&TrialRequest::target_classes, "target_classes", texts)},
  };
  return fields;
}

py::tuple trial(py::dict fields, py::object trace) {
  TrialRequest r;
  for (auto [key, value] : fields) {
    const std::string name = text(key, "trial field");
    const auto field = request_fields().find(name);
    if (field == request_fields().end())
      throw std::invalid_argument("trial: unknown request field " + name);
    field->second(r, value);
  }
  const bool tracing = truth_value(trace, "trace");
  const TerminationGuard guard;
  const auto call = std::make_shared<Call>(false);
  using Outcome = std::pair<nlohmann::json, nlohmann::json>;
  const Outcome outcome = run_interruptibly<Outcome>(call, [r, tracing] {
    Outcome out{nlohmann::json(), nlohmann::json::array()};
    std::function<void(const nlohmann::json&)> sink;
    if (tracing) sink = [&out](const nlohmann::json& line) { out.second.push_back(line); };
    out.first = run_trial_request(r, sink);
    return out;
  });
  return py::make_tuple(to_python(outcome.first), tracing ? to_python(outcome.second) : py::none());
}

}  // namespace
}  // namespace aspomdp

PYBIND11_MODULE(_aspomdp, m) {
  m.doc() = "The C++ side of aspomdp; use the aspomdp package, not this module.";
  py::module_::import("atexit").attr("register")(
      py::cpp_function([] { on_exit(aspomdp::end_without_destructors, nullptr); }));
  pthread_atfork(nullptr, nullptr, aspomdp::forget_the_parents_calls);
  static py::exception<aspomdp::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const aspomdp::InputError& e) {
      input_error(e.what());
    } catch (const aspomdp::KbError& e) {
      input_error(e.what());
    }
  });
  m.def("run", &aspomdp::run, py::arg("config"), py::arg("trials"), py::arg("threads"),
        py::arg("seed"), py::arg("sets"), py::arg("progress"));
  m.def("prior", &aspomdp::prior, py::arg("kb"), py::arg("target"), py::arg("defaults"),
        py::arg("epsilon"), py::arg("exclusions"));
  m.def("answer_set", &aspomdp::answer_set, py::arg("kb"), py::arg("defaults"));
  m.def("trial", &aspomdp::trial, py::arg("fields"), py::arg("trace"));
  m.def("version", [] { return std::string(aspomdp::git_revision()); });
  m.def("metrics", [] { return aspomdp::metric_table_json(); });
}
