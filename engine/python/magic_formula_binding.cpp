// beamtire.MagicFormula: the steady-state Magic Formula of a .tir (or the thesis's
// .tire) file, evaluated over NumPy arrays in one call, as `beamtire mf-eval`
// evaluates its grid (magic_formula_eval.h).
#include <string>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "engine/python/bindings.h"
#include "engine/python/magic_formula_eval.h"
#include "magicformula/mf_model.h"
#include "magicformula/mf_property_file.h"

namespace bt::python {
namespace {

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

  py::dict evaluate(const MfEvalRequest& r) const { return evaluate_mf(file_, model_, r); }

  const std::string& path() const { return path_; }
  std::string format_name() const { return file_.format_name(); }
  const mf::MfModel& model() const { return model_; }

 private:
  std::string path_;
  mf::MfPropertyFile file_;
  mf::MfModel model_;
};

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
             bool limits, bool book_slip, const std::string& side, const py::object& outputs,
             bool batch) {
            MfEvalRequest r;
            r.inputs = {Fz, kappa, alpha, gamma, phit, Vx, p, omega};
            r.options = options_of(turn_slip, limits, book_slip, side);
            r.columns = selected_mf_columns(outputs);
            r.batch = batch;
            return h.evaluate(r);
          },
          py::kw_only(), py::arg("Fz"), py::arg("kappa") = 0.0, py::arg("alpha") = 0.0,
          py::arg("gamma") = 0.0, py::arg("Vx"), py::arg("p") = 0.0, py::arg("phit") = 0.0,
          py::arg("omega") = 0.0, py::arg("turn_slip") = false, py::arg("limits") = true,
          py::arg("book_slip") = false, py::arg("side") = "file", py::arg("outputs") = py::none(),
          py::arg("batch") = true,
          "Combined-slip steady state at every point, as `beamtire mf-eval` (one call, the\n"
          "loop in C++ with the GIL released). Inputs are scalars or arrays broadcast\n"
          "against each other:\n"
          "  Fz (N) vertical load >= 0; kappa (-) longitudinal slip; alpha (rad) slip\n"
          "  angle; gamma (rad) inclination; Vx (m/s) forward speed; p (Pa) inflation\n"
          "  pressure, 0 = the file's INFLPRES; phit (1/m) turn slip (with turn_slip);\n"
          "  omega (rad/s) spin, 0 = estimated from Vx, kappa and Re.\n"
          "Options as mf-eval's flags: turn_slip, limits (False = --no-limits),\n"
          "book_slip, side ('file', 'left', 'right').\n"
          "outputs: the mf-eval columns to return (default: all of MagicFormula.columns):\n"
          "the inputs Fz_N, kappa, alpha_rad, gamma_rad, phit_1pm, Vx_mps, p_Pa, omega_radps,\n"
          "then Fx_N, Fy_N, Mx_Nm, My_Nm, Mz_Nm (ISO-W), Re_m, rho_m, Rl_m, a_m, b_m, t_m,\n"
          "Mzr_Nm, mux, muy, Kxk_N, Kya_Nprad, Cx_Npm, Cy_Npm, Cz_Npm, sigmax_m, sigmay_m,\n"
          "omega_radps_used. Returns a dict of those arrays (the broadcast shape).\n"
          "batch: True evaluates blocks of points with vector functions (mf-eval's path);\n"
          "False one point at a time (the rig's path), slower, equal to rounding.")
      .def_property_readonly("path", &MagicFormulaHandle::path, "the file read")
      .def_property_readonly(
          "nominal_load_N",
          [](const MagicFormulaHandle& h) { return h.model().params().nominal_load_N(); },
          "(N) nominal load F'_z0 = LFZO FNOMIN of the file")
      .def_property_readonly("format", &MagicFormulaHandle::format_name,
                             "the file's formulation, e.g. 'MF 6.1'")
      .def_property_readonly_static(
          "columns", [](const py::object&) { return mf_columns(); },
          "the keys of evaluate()'s result, in mf-eval's column order")
      .def("__repr__", [](const MagicFormulaHandle& h) {
        return "<beamtire.MagicFormula " + h.path() + " (" + h.format_name() + ")>";
      });
}

}  // namespace bt::python
