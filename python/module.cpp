// aspomdp._aspomdp: the C++ side of the Python module (python/aspomdp/__init__.py is the
// public side). Every function runs the same code as the CLI command of the same name, so a
// result from Python is the CLI's, value for value; JSON crosses over as text (json.loads).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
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

uint64_t whole_number(py::handle value, const std::string& name) {
  if (!PyLong_Check(value.ptr()) || PyBool_Check(value.ptr()))
    throw py::type_error(name + " must be an int, not " + type_name(value));
  const unsigned long long n = PyLong_AsUnsignedLongLong(value.ptr());
  if (PyErr_Occurred()) {  // negative, or beyond 64 bits
    PyErr_Clear();
    throw py::value_error(name + " = " + py::str(value).cast<std::string>() +
                          ": must be a whole number in 0 .. 2^64 - 1");
  }
  return n;
}

double real_number(py::handle value, const std::string& name) {
  if (!(PyLong_Check(value.ptr()) || PyFloat_Check(value.ptr())) || PyBool_Check(value.ptr()))
    throw py::type_error(name + " must be a number, not " + type_name(value));
  return value.cast<double>();
}

bool truth_value(py::handle value, const std::string& name) {
  if (!PyBool_Check(value.ptr()))
    throw py::type_error(name + " must be True or False, not " + type_name(value));
  return value.cast<bool>();
}

// A NUL would cut a path short where the operating system reads it.
std::string text(py::handle value, const std::string& name) {
  if (!PyUnicode_Check(value.ptr()))
    throw py::type_error(name + " must be a str, not " + type_name(value));
  std::string out = value.cast<std::string>();
  if (out.find('\0') != std::string::npos)
    throw py::value_error(name + " contains a NUL character");
  return out;
}

std::vector<std::string> texts(py::handle value, const std::string& name) {
  if (PyUnicode_Check(value.ptr()) || !(PyList_Check(value.ptr()) || PyTuple_Check(value.ptr())))
    throw py::type_error(name + " must be a list of str, not " + type_name(value));
  std::vector<std::string> out;
  for (py::handle item : value) out.push_back(text(item, name + " item"));
  return out;
}

// JSON as the CLI would read it from a file: NaN and infinity are not JSON, and Python's
// json.dumps would write them anyway.
nlohmann::json from_python(py::handle value, const std::string& name) {
  std::string dumped;
  try {
    dumped = py::module_::import("json")
                 .attr("dumps")(value, py::arg("allow_nan") = false)
                 .cast<std::string>();
  } catch (const py::error_already_set& e) {
    if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_TypeError)) throw;
    throw py::value_error(name + ": not JSON (" + std::string(e.what()) + ")");
  }
  return nlohmann::json::parse(dumped);
}

// A folder of our own under the system temp dir, removed when this goes.
struct TemporaryFolder {
  std::filesystem::path path;
  TemporaryFolder() {
    std::random_device entropy;
    path = std::filesystem::temp_directory_path() /
           ("aspomdp_python_" + std::to_string(entropy()) + "_" + std::to_string(entropy()));
    std::filesystem::create_directories(path);
  }
  ~TemporaryFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

// Runs `work` on a thread of its own with the GIL released, checking for Python's signals every
// 50 ms: Ctrl-C sets the pipeline's stop flag (every job checks it before it starts), the
// run winds down, and KeyboardInterrupt is raised here.
template <class Work>
void run_interruptibly(Work&& work) {
  std::exception_ptr failure;
  std::atomic<bool> done{false};
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        work();
      } catch (...) {
        failure = std::current_exception();
      }
      done = true;
    });
    while (!done) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (interrupted) continue;
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {  // KeyboardInterrupt (or a handler's error) is now set
        interrupted = true;
        stop_signal = SIGINT;
      }
    }
    worker.join();
  }
  stop_signal = 0;
  if (interrupted) throw py::error_already_set();
  if (failure) std::rethrow_exception(failure);
}

// The experiment `config` names (a path) or holds (a dict, written into `folder` as the
// pipeline records and rereads its config); `config_path` is set to its file.
ExperimentConfig load_python_config(py::object config, const TemporaryFolder& folder,
                                    std::filesystem::path& config_path) {
  if (!py::isinstance<py::dict>(config)) {
    config_path = text(py::module_::import("os").attr("fspath")(config), "config");
    return load_experiment(config_path);
  }
  // The files a dict names are taken from the current directory.
  nlohmann::json document = from_python(config, "config");
  for (const char* key : {"domain", "extends"}) {
    if (document.is_object() && document.contains(key) && document[key].is_string() &&
        std::filesystem::path(document[key].get<std::string>()).is_relative()) {
      document[key] = (std::filesystem::current_path() / document[key].get<std::string>()).string();
    }
  }
  config_path = folder.path / "config.json";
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
              const std::vector<std::string>& sets, bool progress) {
  const std::optional<uint64_t> trial_count =
      trials.is_none() ? std::nullopt : std::optional(whole_number(trials, "trials"));
  const std::optional<uint64_t> master_seed =
      seed.is_none() ? std::nullopt : std::optional(whole_number(seed, "seed"));
  const uint64_t thread_count = whole_number(threads, "threads");
  const TemporaryFolder folder;
  std::filesystem::path config_path;
  ExperimentConfig experiment = load_python_config(config, folder, config_path);
  PipelineOptions options;
  if (trial_count) options.overrides.push_back("trials=" + std::to_string(*trial_count));
  for (const std::string& s : sets) options.overrides.push_back(s);
  for (const std::string& s : options.overrides) apply_override(experiment, s);
  // Set as --seed sets it: any 64-bit seed (a --set seed= override is limited to 2^53).
  if (master_seed) experiment.seed = *master_seed;
  if (thread_count > 4096)
    throw py::value_error("threads = " + std::to_string(thread_count) +
                          ": must be 0 (every core) .. 4096");
  options.out = folder.path / "out";
  options.threads = static_cast<int>(thread_count);
  options.progress = progress;
  options.config_path = config_path;
  options.argv = {"python", "aspomdp.run"};
  run_interruptibly([&] { run_pipeline(experiment, options); });
  const auto dir = options.out / experiment.name;
  return py::make_tuple(read_file(dir / "trials.csv"), read_file(dir / "summary.json"));
}

py::object prior(py::object kb, py::object target, py::object defaults, py::object epsilon,
                 py::object exclusions) {
  KbRequest request;
  request.kb_path = text(kb, "kb");
  const std::string target_class = text(target, "target");
  const bool use_defaults = truth_value(defaults, "defaults");
  const double mixing = real_number(epsilon, "epsilon");
  request.no_defaults = !use_defaults;
  request.exclusions = truth_value(exclusions, "exclusions");
  return to_python(prior_report(request, target_class, mixing));
}

py::object answer_set(py::object kb, py::object defaults) {
  KbRequest request;
  request.kb_path = text(kb, "kb");
  request.no_defaults = !truth_value(defaults, "defaults");
  return to_python(answer_set_report(request));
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

py::tuple trial(py::dict fields, bool trace) {
  TrialRequest r;
  for (auto [key, value] : fields) {
    const std::string name = py::str(key);
    const auto field = request_fields().find(name);
    if (field == request_fields().end())
      throw std::invalid_argument("trial: unknown request field " + name);
    field->second(r, value);
  }
  nlohmann::json lines = nlohmann::json::array();
  std::function<void(const nlohmann::json&)> sink;
  if (trace) sink = [&](const nlohmann::json& line) { lines.push_back(line); };
  nlohmann::json result;
  run_interruptibly([&] { result = run_trial_request(r, sink); });
  return py::make_tuple(to_python(result), trace ? to_python(lines) : py::none());
}

}  // namespace
}  // namespace aspomdp

PYBIND11_MODULE(_aspomdp, m) {
  m.doc() = "The C++ side of aspomdp; use the aspomdp package, not this module.";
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
