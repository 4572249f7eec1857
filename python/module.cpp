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

nlohmann::json from_python(py::handle value) {
  return nlohmann::json::parse(
      py::module_::import("json").attr("dumps")(value).cast<std::string>());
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

// Runs an experiment exactly as `aspomdp run CONFIG --out TMP` would and returns the text of
// its trials.csv and summary.json.
py::tuple run(py::object config, std::optional<long long> trials, int threads,
              std::optional<long long> seed, const std::vector<std::string>& sets, bool progress) {
  const TemporaryFolder folder;
  std::filesystem::path config_path;
  if (py::isinstance<py::dict>(config)) {
    // A dict becomes a file in our folder, as the pipeline records and rereads its config;
    // the files it names are taken from the current directory.
    nlohmann::json document = from_python(config);
    for (const char* key : {"domain", "extends"}) {
      if (document.is_object() && document.contains(key) && document[key].is_string() &&
          std::filesystem::path(document[key].get<std::string>()).is_relative()) {
        document[key] =
            (std::filesystem::current_path() / document[key].get<std::string>()).string();
      }
    }
    config_path = folder.path / "config.json";
    std::ofstream(config_path) << document.dump(1);
  } else {
    config_path = py::str(py::module_::import("os").attr("fspath")(config)).cast<std::string>();
  }
  ExperimentConfig experiment = load_experiment(config_path);
  PipelineOptions options;
  if (trials) options.overrides.push_back("trials=" + std::to_string(*trials));
  if (seed) options.overrides.push_back("seed=" + std::to_string(*seed));
  for (const std::string& s : sets) options.overrides.push_back(s);
  for (const std::string& s : options.overrides) apply_override(experiment, s);
  if (threads < 0) throw InputError("threads must be 0 (every core) or more");
  options.out = folder.path / "out";
  options.threads = threads;
  options.progress = progress;
  options.config_path = config_path;
  options.argv = {"python", "aspomdp.run"};
  run_interruptibly([&] { run_pipeline(experiment, options); });
  const auto dir = options.out / experiment.name;
  return py::make_tuple(read_file(dir / "trials.csv"), read_file(dir / "summary.json"));
}

py::object prior(const std::string& kb, const std::string& target, bool defaults, double epsilon,
                 bool exclusions) {
  KbRequest request;
  request.kb_path = kb;
  request.no_defaults = !defaults;
  request.exclusions = exclusions;
  return to_python(prior_report(request, target, epsilon));
}

py::object answer_set(const std::string& kb, bool defaults) {
  KbRequest request;
  request.kb_path = kb;
  request.no_defaults = !defaults;
  return to_python(answer_set_report(request));
}

// The request's fields by name, as the package's trial() passes them.
using FieldSetter = std::function<void(TrialRequest&, py::handle)>;

template <class T>
FieldSetter setter(T TrialRequest::*member) {
  return [member](TrialRequest& r, py::handle value) { r.*member = value.cast<T>(); };
}

const std::map<std::string, FieldSetter>& request_fields() {
  static const std::map<std::string, FieldSetter> fields = {
      {"config", setter(&TrialRequest::config)},
      {"strategy", setter(&TrialRequest::strategy)},
      {"seed", setter(&TrialRequest::seed)},
      {"trial", setter(&TrialRequest::trial)},
      {"knowledge", setter(&TrialRequest::knowledge)},
      {"p_absent", setter(&TrialRequest::p_absent)},
      {"no_defaults", setter(&TrialRequest::no_defaults)},
      {"exclusions", setter(&TrialRequest::exclusions)},
      {"kb_view", setter(&TrialRequest::kb_view)},
      {"trace_belief", setter(&TrialRequest::trace_belief)},
      {"start", setter(&TrialRequest::start)},
      {"metareasoning", setter(&TrialRequest::metareasoning)},
      {"prior", setter(&TrialRequest::prior)},
      {"options", setter(&TrialRequest::options)},
      {"sets", setter(&TrialRequest::sets)},
      {"target_classes", setter(&TrialRequest::target_classes)},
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
