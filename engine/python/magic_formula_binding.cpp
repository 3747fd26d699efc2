// beamtire.MagicFormula: the steady-state Magic Formula of a .tir (or the thesis's
// .tire) file, evaluated over NumPy arrays in one call. Each point is evaluated as
// `beamtire mf-eval` evaluates a grid row (MfModel::evaluate; for a .tire file M_y is
// the file's own rolling-resistance law), in a C++ loop with the GIL released.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "engine/python/bindings.h"
#include "magicformula/mf_input_grid.h"
#include "magicformula/mf_model.h"
#include "magicformula/mf_property_file.h"

namespace bt::python {
namespace {

// mf-eval's input and output columns (magicformula/mf_input_grid.h), in its order.
constexpr const auto& kInputs = mf::kMfGridColumnNames;
constexpr std::size_t kNumInputs = mf::kMfGridColumns;
constexpr const auto& kOutputs = mf::kMfOutputColumnNames;
constexpr std::size_t kNumOutputs = mf::kMfOutputColumns;

// The side the tyre is mounted on, as mf-eval's --side.
mf::MfOptions options_of(bool turn_slip, bool limits, bool book_slip, const std::string& side) {
  mf::MfOptions o;
  o.turn_slip = turn_slip;
  o.limits = limits;
  o.book_slip = book_slip;
  if (side == "left") {
    o.mount = mf::MfOptions::Mount::left;
  } else if (side == "right") {
    o.mount = mf::MfOptions::Mount::right;
  } else if (side != "file") {
    throw py::value_error("side: expected 'file', 'left' or 'right', got '" + side + "'");
  }
  return o;
}

class MagicFormulaHandle {
 public:
  explicit MagicFormulaHandle(const std::string& path)
      : path_(path), file_(mf::load_property_file(path)), model_(file_.params) {}

  py::dict evaluate(const std::vector<py::object>& in, const mf::MfOptions& opt) const;

  const std::string& path() const { return path_; }
  std::string format_name() const { return file_.format_name(); }
  const mf::MfModel& model() const { return model_; }

 private:
  std::string path_;
  mf::MfPropertyFile file_;
  mf::MfModel model_;
};

// Inputs broadcast against each other (NumPy rules); every output has their shape.
py::dict MagicFormulaHandle::evaluate(const std::vector<py::object>& in,
                                      const mf::MfOptions& opt) const {
  py::module_ np = py::module_::import("numpy");
  py::list as_arrays;
  for (const py::object& a : in) as_arrays.append(np.attr("asarray")(a, "float64"));
  const py::tuple b = np.attr("broadcast_arrays")(*as_arrays);
  const py::object shape = b[0].attr("shape");
  std::vector<py::array_t<double>> flat;
  for (const py::handle a : b) {
    flat.push_back(np.attr("ascontiguousarray")(a).attr("ravel")().cast<py::array_t<double>>());
  }
  const auto n = static_cast<std::size_t>(flat[0].size());
  for (std::size_t k = 0; k < kNumInputs; ++k) {
    const double* v = flat[k].data();
    for (std::size_t r = 0; r < n; ++r) {
      const bool negative = (k == 0 || k == 6) && v[r] < 0.0;  // Fz, p
      if (!std::isfinite(v[r]) || negative) {
        throw py::value_error(std::string(kInputs[k]) + "[" + std::to_string(r) +
                              "]: expected a finite number" + (k == 0 || k == 6 ? " >= 0" : "") +
                              ", got " + std::to_string(v[r]) + " (flat index after broadcasting)");
      }
    }
  }
  std::vector<py::array_t<double>> out;
  std::vector<double*> dst;
  for (std::size_t k = 0; k < kNumOutputs; ++k) {
    out.emplace_back(py::array_t<double>(n));
    dst.push_back(out.back().mutable_data());
  }
  std::vector<const double*> src;
  for (const auto& a : flat) src.push_back(a.data());
  long bad = -1;
  {
    py::gil_scoped_release nogil;
    double v[kNumOutputs];
    for (std::size_t r = 0; r < n && bad < 0; ++r) {
      mf::MfInput p;
      p.Fz_N = src[0][r];
      p.kappa = src[1][r];
      p.alpha_rad = src[2][r];
      p.gamma_rad = src[3][r];
      p.phit_1pm = src[4][r];
      p.Vx_mps = src[5][r];
      p.p_Pa = src[6][r];
      p.omega_radps = src[7][r];
      mf::MfOutput res = model_.evaluate(p, opt);
      res.My_Nm =
          file_.rolling_resistance_Nm(p.Fz_N, res.Fx_N, res.Re_m * res.omega_used_radps, res.My_Nm);
      mf::output_values(res, v);
      for (std::size_t k = 0; k < kNumOutputs; ++k) dst[k][r] = v[k];
      for (std::size_t k = 0; k < 8; ++k) {  // mf-eval's check: forces, moments, radii
        if (!std::isfinite(v[k])) bad = static_cast<long>(r);
      }
    }
  }
  if (bad >= 0) {
    throw py::value_error(path_ + ": non-finite result at point " + std::to_string(bad) +
                          " (flat index after broadcasting)");
  }
  py::dict d;
  for (std::size_t k = 0; k < kNumInputs; ++k) d[kInputs[k]] = b[k].attr("copy")();
  for (std::size_t k = 0; k < kNumOutputs; ++k) d[kOutputs[k]] = out[k].attr("reshape")(shape);
  return d;
}

}  // namespace

void bind_magic_formula(py::module_& m) {
  py::class_<MagicFormulaHandle>(
      m, "MagicFormula",
      "Steady-state Magic Formula (MF 5.2 / PAC2002, 6.1, 6.2; TNO conventions, ISO-W\n"
      "axes, SI units) of a tyre property file. docs/magic-formula.md has the model.")
      .def_static(
          "load", [](const std::filesystem::path& p) { return MagicFormulaHandle(p.string()); },
          py::arg("path"),
          "Reads a .tir (TeimOrbit: PAC2002, MF 5.2, 6.1, 6.2) or the thesis's .tire file.\n"
          "Bad files raise TyreFileError (file, line, key).")
      .def(
          "evaluate",
          [](const MagicFormulaHandle& h, const py::object& Fz, const py::object& kappa,
             const py::object& alpha, const py::object& gamma, const py::object& Vx,
             const py::object& p, const py::object& phit, const py::object& omega, bool turn_slip,
             bool limits, bool book_slip, const std::string& side) {
            return h.evaluate({Fz, kappa, alpha, gamma, phit, Vx, p, omega},
                              options_of(turn_slip, limits, book_slip, side));
          },
          py::kw_only(), py::arg("Fz"), py::arg("kappa") = 0.0, py::arg("alpha") = 0.0,
          py::arg("gamma") = 0.0, py::arg("Vx"), py::arg("p") = 0.0, py::arg("phit") = 0.0,
          py::arg("omega") = 0.0, py::arg("turn_slip") = false, py::arg("limits") = true,
          py::arg("book_slip") = false, py::arg("side") = "file",
          "Combined-slip steady state at every point, as `beamtire mf-eval` (one call, the\n"
          "loop in C++). Inputs are scalars or arrays broadcast against each other:\n"
          "  Fz (N) vertical load >= 0; kappa (-) longitudinal slip; alpha (rad) slip\n"
          "  angle; gamma (rad) inclination; Vx (m/s) forward speed; p (Pa) inflation\n"
          "  pressure, 0 = the file's INFLPRES; phit (1/m) turn slip (with turn_slip);\n"
          "  omega (rad/s) spin, 0 = estimated from Vx, kappa and Re.\n"
          "Options as mf-eval's flags: turn_slip, limits (False = --no-limits),\n"
          "book_slip, side ('file', 'left', 'right').\n"
          "Returns a dict of arrays (the broadcast shape) with the mf-eval columns: the\n"
          "inputs Fz_N, kappa, alpha_rad, gamma_rad, phit_1pm, Vx_mps, p_Pa, omega_radps,\n"
          "then Fx_N, Fy_N, Mx_Nm, My_Nm, Mz_Nm (ISO-W), Re_m, rho_m, Rl_m, a_m, b_m, t_m,\n"
          "Mzr_Nm, mux, muy, Kxk_N, Kya_Nprad, Cx_Npm, Cy_Npm, Cz_Npm, sigmax_m, sigmay_m,\n"
          "omega_radps_used.")
      .def_property_readonly("path", &MagicFormulaHandle::path, "the file read")
      .def_property_readonly(
          "nominal_load_N",
          [](const MagicFormulaHandle& h) { return h.model().params().nominal_load_N(); },
          "(N) nominal load F'_z0 = LFZO FNOMIN of the file")
      .def_property_readonly("format", &MagicFormulaHandle::format_name,
                             "the file's formulation, e.g. 'MF 6.1'")
      .def_property_readonly_static(
          "columns",
          [](const py::object&) {
            std::vector<std::string> c(std::begin(kInputs), std::end(kInputs));
            c.insert(c.end(), std::begin(kOutputs), std::end(kOutputs));
            return c;
          },
          "the keys of evaluate()'s result, in mf-eval's column order")
      .def("__repr__", [](const MagicFormulaHandle& h) {
        return "<beamtire.MagicFormula " + h.path() + " (" + h.format_name() + ")>";
      });
}

}  // namespace bt::python
