// `import aggfit`: the engine and the studies from Python (pybind11). Configs from a dict, a
// YAML file or dotted overrides; aggregates, indentations with their curve and features as
// NumPy arrays; measured files imported; calibrations and sweeps run in process with a
// progress callback, returning their summary. The commands are the CLI's own (aggfit_app):
// the same files appear in the output directory and read the same with h5py.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/progress.hpp"
#include "app/stop_signals.hpp"
#include "app/summary.hpp"
#include "calibrate/schema.hpp"
#include "engine/core/errors.hpp"
#include "engine/protocol/aggregate_builder.hpp"
#include "engine/protocol/indentation.hpp"

namespace py = pybind11;

namespace aggfit::python {
namespace {

// Python values as YAML text: JSON is YAML, and Python's json module writes it.
std::string yaml_of(const py::handle& value) {
  if (py::isinstance<py::str>(value)) return py::str(value);
  return py::module_::import("json").attr("dumps")(value).cast<std::string>();
}

py::object json_value(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

py::object read_summary(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  if (!in) throw IoError(dir + "/summary.json: not written");
  std::stringstream ss;
  ss << in.rdbuf();
  return json_value(ss.str());
}

// A Python config: defaults overlaid with a dict, a file and overrides.
Config make_config(const py::object& source, const std::vector<std::string>& overrides) {
  Config c(aggfit_schema());
  if (py::isinstance<py::str>(source)) {
    c = Config::from_file(source.cast<std::string>(), aggfit_schema());
  } else if (py::isinstance<py::dict>(source)) {
    // Relative paths in it resolve against the working directory, as on the command line.
    c = Config::from_yaml(yaml_of(source), "./<dict>", aggfit_schema());
  } else if (!source.is_none()) {
    throw py::type_error("Config(source): a dict, a path to a YAML file or None");
  }
  for (const std::string& o : overrides) c.apply_override(o, "aggfit.Config(overrides=...)");
  return c;
}

py::object get_value(const Config& c, const std::string& key) {
  try {
    return py::int_(c.integer(key));
  } catch (const ConfigError&) {
  }
  try {
    return py::float_(c.number(key));
  } catch (const ConfigError&) {
  }
  try {
    return py::bool_(c.boolean(key));
  } catch (const ConfigError&) {
  }
  try {
    return py::str(c.text(key));
  } catch (const ConfigError&) {
  }
  const Vec3 v = c.vector3(key);  // throws ConfigError naming the key
  return py::make_tuple(v.x, v.y, v.z);
}

// Progress callbacks: the CLI's progress reports go to `callback(what, done, total, extra)`
// while a command runs; a callback that raises stops the run like Ctrl-C, and its exception
// is raised once the command has ended.
class ProgressBridge {
 public:
  explicit ProgressBridge(const py::object& callback) {
    if (callback.is_none()) {
      cli::Progress::set_sink([](const std::string&, double, double, const std::string&) {});
      return;
    }
    cli::Progress::set_sink([this, callback](const std::string& what, double done, double total,
                                             const std::string& extra) {
      py::gil_scoped_acquire gil;
      if (error_) return;
      try {
        callback(what, done, total, extra);
      } catch (py::error_already_set& e) {
        error_.emplace(std::move(e));
        cli::StopSignals::flag()->store(true);
      }
    });
  }
  ~ProgressBridge() { cli::Progress::set_sink({}); }
  void rethrow() {
    if (error_) {
      py::error_already_set e = std::move(*error_);
      error_.reset();
      throw e;
    }
  }

 private:
  std::optional<py::error_already_set> error_;
};

// While it lives, the commands print no summary on stdout (the caller gets it as a value).
struct QuietSummaries {
  QuietSummaries() { cli::set_quiet(true); }
  ~QuietSummaries() { cli::set_quiet(false); }
  QuietSummaries(const QuietSummaries&) = delete;
  QuietSummaries& operator=(const QuietSummaries&) = delete;
};

// Runs a CLI command on `config` into `output`; returns its summary.json as a dict.
template <class Run>
py::object run_command(const Config& config, const std::string& output, int threads,
                       const py::object& progress, Run&& run) {
  cli::CommonOptions o;
  o.config = config.origin();
  o.output = output;
  o.threads = threads;
  o.progress = false;
  o.config_text = config.to_yaml();
  ProgressBridge bridge(progress);
  {
    const QuietSummaries quiet;
    py::gil_scoped_release released;
    run(o);  // studies return 0 when stopped, with "stopped" in the summary
  }
  bridge.rethrow();
  return read_summary(output);
}

py::array_t<double> array_of(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<double> positions_of(const Aggregate& a) {
  py::array_t<double> x({static_cast<py::ssize_t>(a.size()), py::ssize_t{3}});
  auto m = x.mutable_unchecked<2>();
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto i = static_cast<py::ssize_t>(k);
    m(i, 0) = a.position[k].x;
    m(i, 1) = a.position[k].y;
    m(i, 2) = a.position[k].z;
  }
  return x;
}

// An indentation's result as Python sees it: the record as arrays, the features as a dict.
struct Indentation {
  IndentationResult result;
  py::object summary;  // the features of summary.json

  py::dict curve() const {
    std::vector<double> t, h, f, fs, ke, w, bonds, unloading;
    for (const IndentationSample& s : result.series) {
      t.push_back(s.time);
      h.push_back(s.h);
      f.push_back(s.punch_force);
      fs.push_back(s.substrate_force);
      ke.push_back(s.kinetic_energy);
      w.push_back(s.work);
      bonds.push_back(static_cast<double>(s.intact_bonds));
      unloading.push_back(s.unloading ? 1.0 : 0.0);
    }
    py::dict d;
    d["time"] = array_of(t);
    d["h"] = array_of(h);
    d["force"] = array_of(f);
    d["substrate_force"] = array_of(fs);
    d["kinetic_energy"] = array_of(ke);
    d["work"] = array_of(w);
    d["intact_bonds"] = array_of(bonds);
    d["unloading"] = py::array_t<double>(array_of(unloading)).attr("astype")("bool");
    return d;
  }
};

}  // namespace
}  // namespace aggfit::python

PYBIND11_MODULE(aggfit, m) {
  using namespace aggfit;
  using namespace aggfit::python;
  m.doc() =
      "aggfit: DEM calibration of nanostructured aggregates against nanoindentation. Every "
      "value is in SI units (m, N, J, s, Pa).";
  m.attr("__version__") = AGGFIT_VERSION;

  // Errors: the CLI's exit codes 2, 3, 4 and 5 as Python exceptions.
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<DataFormatError> data_error(m, "DataFormatError", PyExc_ValueError);
  static py::exception<SimulationDiverged> simulation_error(m, "SimulationError",
                                                            PyExc_RuntimeError);
  static py::exception<IoError> output_error(m, "OutputError", PyExc_OSError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const DataFormatError& e) {
      data_error(e.what());
    } catch (const SimulationDiverged& e) {
      simulation_error(e.what());
    } catch (const IoError& e) {
      output_error(e.what());
    }
  });

  py::class_<Config>(m, "Config",
                     "A config: the defaults of every key overlaid with a dict, a YAML file "
                     "and dotted overrides (\"bond.strength_factor=50\", values with units as "
                     "in YAML: \"indentation.speed=0.5 m/s\").")
      .def(py::init(&make_config), py::arg("source") = py::none(),
           py::arg("overrides") = std::vector<std::string>{})
      .def("__getitem__", &get_value, py::arg("key"),
           "The value of a dotted key, in SI units (a number, a bool, a string or an (x, y, z) "
           "tuple).")
      .def(
          "__setitem__",
          [](Config& c, const std::string& key, const py::object& value) {
            c.apply_override(key + "=" + yaml_of(value), "aggfit.Config");
          },
          py::arg("key"), py::arg("value"),
          "Sets a dotted key: a number (SI), or a string with a unit (\"400 nm\").")
      .def(
          "set",
          [](Config& c, const std::string& assignment) {
            c.apply_override(assignment, "aggfit.Config.set");
          },
          py::arg("assignment"), "Applies \"dotted.key=value\".")
      .def("copy", [](const Config& c) { return c; })
      .def("to_yaml", &Config::to_yaml, "Every key with its SI value and unit, as YAML.")
      .def_property_readonly("origin", &Config::origin)
      .def("__repr__", [](const Config& c) { return "<aggfit.Config from " + c.origin() + ">"; });

  py::class_<Aggregate>(m, "Aggregate", "Primary particles: positions (m) and radii (m).")
      .def_property_readonly("positions", &positions_of, "(N, 3) array, m")
      .def_property_readonly(
          "radii", [](const Aggregate& a) { return array_of(a.radius); }, "(N,) array, m")
      .def_readonly("structure", &Aggregate::structure)
      .def_readonly("seed", &Aggregate::seed)
      .def("__len__", &Aggregate::size)
      .def("__repr__", [](const Aggregate& a) {
        return "<aggfit.Aggregate " + a.structure + ", " + std::to_string(a.size()) + " particles>";
      });

  m.def(
      "generate",
      [](const Config& c) {
        py::gil_scoped_release released;
        return build_aggregate(c);
      },
      py::arg("config"),
      "Builds the aggregate the config describes (aggregate.*), bit for bit reproducible.");
  m.def("load_aggregate", &load_aggregate, py::arg("path"),
        "An aggregate.h5 of aggfit generate, or a particle table (x, y, z, radius).");

  py::class_<Indentation>(m, "Indentation",
                          "A flat-punch indentation (MODEL.md §9): its record and features.")
      .def_property_readonly("curve", &Indentation::curve,
                             "The record as arrays: time (s), h (m), force (N), "
                             "substrate_force (N), kinetic_energy (J), work (J), intact_bonds, "
                             "unloading (bool).")
      .def_property_readonly(
          "loading",
          [](const Indentation& i) {
            return py::make_tuple(array_of(i.result.loading.h), array_of(i.result.loading.f));
          },
          "(h, F) of the loading branch, m and N.")
      .def_property_readonly(
          "unloading",
          [](const Indentation& i) {
            return py::make_tuple(array_of(i.result.unloading.h), array_of(i.result.unloading.f));
          },
          "(h, F) of the unloading branch, m and N.")
      .def_property_readonly(
          "normalized_curve",
          [](const Indentation& i) { return array_of(normalized_curve(i.result)); },
          "F / F_max on 201 points of h / h_max, loading then unloading (402 values).")
      .def_readonly("features", &Indentation::summary,
                    "What aggfit indent writes in summary.json (F_max, E_el, E_pl, "
                    "Ep_over_Eel, breakage_force (None: no breakage), ...).");

  m.def(
      "indent",
      [](const Config& c, std::optional<Aggregate> aggregate, const py::object& progress) {
        Indentation out;
        std::optional<py::error_already_set> error;
        const auto t0 = std::chrono::steady_clock::now();
        try {
          py::gil_scoped_release released;
          const Aggregate a = aggregate ? *aggregate : build_aggregate(c);
          auto last = std::chrono::steady_clock::now() - std::chrono::seconds(1);
          out.result = run_indentation(c, a, [&](double f, const IndentationResult& so_far) {
            if (progress.is_none()) return;
            const auto now = std::chrono::steady_clock::now();
            if (now - last < std::chrono::milliseconds(500)) return;
            last = now;
            py::gil_scoped_acquire gil;
            try {
              progress(f, so_far.steps);
            } catch (py::error_already_set& e) {
              error.emplace(std::move(e));
              throw aggfit::cli::StopRequested("stopped by the progress callback");
            }
          });
        } catch (const aggfit::cli::StopRequested&) {
          if (error) throw std::move(*error);
          throw;
        }
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        out.summary = json_value(cli::indentation_summary(out.result, c, wall).dump());
        return out;
      },
      py::arg("config"), py::arg("aggregate") = py::none(), py::arg("progress") = py::none(),
      "Runs the indentation of MODEL.md §9 on `aggregate` (default: generated from the config). "
      "progress(fraction, steps) is called about twice a second.");

  m.def(
      "import_curves",
      [](const std::vector<std::string>& files, const std::string& output,
         const std::optional<Config>& config, const std::vector<std::string>& exclude,
         const std::string& format) {
        cli::ImportCommandOptions o;
        o.files = files;
        o.output = output;
        o.exclude = exclude;
        o.format = format;
        if (config) {
          o.config = config->origin();
          o.config_text = config->to_yaml();
        }
        {
          const QuietSummaries quiet;
          py::gil_scoped_release released;
          cli::run_import(o);
        }
        return read_summary(output);
      },
      py::arg("files"), py::arg("output"), py::arg("config") = py::none(),
      py::arg("exclude") = std::vector<std::string>{}, py::arg("format") = "",
      "Imports measured curves into output/data.h5 (as aggfit import); returns its summary.");

  m.def(
      "calibrate",
      [](const Config& c, const std::string& output, int threads, const py::object& progress) {
        return run_command(c, output, threads, progress,
                           [](const cli::CommonOptions& o) { return cli::run_calibrate(o); });
      },
      py::arg("config"), py::arg("output"), py::arg("threads") = 0,
      py::arg("progress") = py::none(),
      "Runs the calibration of the config's calibration: block into `output` (journal.h5, "
      "summary.json, report.html, ...; a rerun resumes) and returns the summary. "
      "progress(what, done, total, extra) is called about twice a second.");
  m.def(
      "sweep",
      [](const Config& c, const std::string& output, int threads, const py::object& progress) {
        return run_command(c, output, threads, progress,
                           [](const cli::CommonOptions& o) { return cli::run_sweep(o); });
      },
      py::arg("config"), py::arg("output"), py::arg("threads") = 0,
      py::arg("progress") = py::none(),
      "Runs the config's sweep: study into `output` and returns the summary.");
}
