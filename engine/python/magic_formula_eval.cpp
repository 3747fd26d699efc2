#include "engine/python/magic_formula_eval.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>

#include <pybind11/numpy.h>

#include "magicformula/mf_diagnose.h"
#include "magicformula/mf_input_grid.h"

namespace bt::python {
namespace {

constexpr std::size_t kNumInputs = mf::kMfGridColumns;
constexpr std::size_t kNumOutputs = mf::kMfOutputColumns;
// mf-eval's finiteness check covers the first 8 outputs: forces, moments, radii.
constexpr std::size_t kCheckedOutputs = 8;
// Points per call of the batch path: a multiple of its 8 lanes, and small enough that
// the chunk's inputs and outputs stay in the core's cache.
constexpr std::size_t kChunkPoints = 512;

std::string type_name(const py::handle& v) {
  return py::str(v.get_type().attr("__name__")).cast<std::string>();
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// The inputs broadcast to one shape, read in place: a scalar (or size-1 array) is one
// value read with stride 0, an array of the full shape is read contiguously (copied
// only when its layout or dtype is not already C-contiguous float64).
struct BroadcastInputs {
  std::vector<py::ssize_t> shape;
  std::size_t n = 0;
  std::vector<py::array_t<double>> arrays;  // keeps what src points into alive
  std::vector<py::object> views;            // the inputs as broadcast views
  const double* src[kNumInputs] = {};
  std::size_t stride[kNumInputs] = {};

  double at(std::size_t k, std::size_t r) const { return src[k][r * stride[k]]; }
  mf::MfInput point(std::size_t r) const {
    mf::MfInput p;
    p.Fz_N = at(0, r);
    p.kappa = at(1, r);
    p.alpha_rad = at(2, r);
    p.gamma_rad = at(3, r);
    p.phit_1pm = at(4, r);
    p.Vx_mps = at(5, r);
    p.p_Pa = at(6, r);
    p.omega_radps = at(7, r);
    return p;
  }
};

BroadcastInputs broadcast(const std::vector<py::object>& in) {
  py::module_ np = py::module_::import("numpy");
  BroadcastInputs b;
  py::list as_arrays;
  for (const py::object& a : in) as_arrays.append(np.attr("asarray")(a, "float64"));
  const py::tuple shape = np.attr("broadcast")(*as_arrays).attr("shape");  // ValueError
  for (const py::handle d : shape) b.shape.push_back(d.cast<py::ssize_t>());
  b.n = 1;
  for (const py::ssize_t d : b.shape) b.n *= static_cast<std::size_t>(d);
  for (std::size_t k = 0; k < kNumInputs; ++k) {
    const py::object a = as_arrays[k];
    b.views.push_back(np.attr("broadcast_to")(a, shape));
    const bool scalar = a.attr("size").cast<std::size_t>() == 1;
    const py::object full = scalar ? a.attr("reshape")(1) : b.views.back();
    b.arrays.push_back(np.attr("ascontiguousarray")(full).cast<py::array_t<double>>());
    b.src[k] = b.arrays.back().data();
    b.stride[k] = scalar ? 0 : 1;
  }
  return b;
}

// Finite everywhere; Fz and p also >= 0.
void check_inputs(const BroadcastInputs& b) {
  for (std::size_t k = 0; k < kNumInputs; ++k) {
    const bool non_negative = k == 0 || k == 6;  // Fz_N, p_Pa
    const std::size_t count = b.stride[k] == 0 ? std::min<std::size_t>(b.n, 1) : b.n;
    for (std::size_t r = 0; r < count; ++r) {
      const double v = b.at(k, r);
      if (std::isfinite(v) && !(non_negative && v < 0.0)) continue;
      throw py::value_error(std::string(mf::kMfGridColumnNames[k]) + "[" + std::to_string(r) +
                            "]: expected a finite number" + (non_negative ? " >= 0" : "") +
                            ", got " + std::to_string(v) + " (flat index after broadcasting)");
    }
  }
}

struct NonFinite {
  long point = -1;  // flat index, -1: none
  std::size_t channel = 0;
};

// Evaluates every point, writing output column c (an index into the 22 outputs) of
// point r to dst[c][r] where dst[c] is set. Stops at the first non-finite result.
NonFinite evaluate_points(const mf::MfPropertyFile& file, const mf::MfModel& model,
                          const mf::MfOptions& opt, bool batch, const BroadcastInputs& b,
                          double* const* dst) {
  std::vector<mf::MfInput> in(kChunkPoints);
  std::vector<mf::MfOutput> out(kChunkPoints);
  std::vector<std::size_t> wanted;
  for (std::size_t c = 0; c < kNumOutputs; ++c) {
    if (dst[c] != nullptr) wanted.push_back(c);
  }
  double v[kNumOutputs];
  for (std::size_t start = 0; start < b.n; start += kChunkPoints) {
    const std::size_t m = std::min(kChunkPoints, b.n - start);
    for (std::size_t i = 0; i < m; ++i) in[i] = b.point(start + i);
    if (batch) {
      model.evaluate_batch(in.data(), m, out.data(), opt);
    } else {
      for (std::size_t i = 0; i < m; ++i) out[i] = model.evaluate(in[i], opt);
    }
    for (std::size_t i = 0; i < m; ++i) {
      mf::MfOutput& r = out[i];
      // As mf-eval: for a .tire file M_y is the file's own rolling-resistance law.
      r.My_Nm =
          file.rolling_resistance_Nm(in[i].Fz_N, r.Fx_N, r.Re_m * r.omega_used_radps, r.My_Nm);
      mf::output_values(r, v);
      for (std::size_t c = 0; c < kCheckedOutputs; ++c) {
        if (!std::isfinite(v[c])) return {static_cast<long>(start + i), c};
      }
      for (const std::size_t c : wanted) dst[c][start + i] = v[c];
    }
  }
  return {};
}

}  // namespace

std::vector<std::string> mf_columns() {
  std::vector<std::string> c(std::begin(mf::kMfGridColumnNames), std::end(mf::kMfGridColumnNames));
  c.insert(c.end(), std::begin(mf::kMfOutputColumnNames), std::end(mf::kMfOutputColumnNames));
  return c;
}

std::vector<int> selected_mf_columns(const py::object& outputs) {
  const std::vector<std::string> all = mf_columns();
  std::vector<int> sel;
  if (outputs.is_none()) {
    sel.resize(all.size());
    std::iota(sel.begin(), sel.end(), 0);
    return sel;
  }
  if (py::isinstance<py::str>(outputs) || !py::isinstance<py::iterable>(outputs)) {
    throw py::type_error("outputs: expected a list of mf-eval column names, got a " +
                         type_name(outputs));
  }
  for (const py::handle item : outputs) {
    if (!py::isinstance<py::str>(item)) {
      throw py::type_error("outputs: expected column names (str), got a " + type_name(item));
    }
    const std::string name = item.cast<std::string>();
    const auto it = std::find(all.begin(), all.end(), name);
    if (it == all.end()) {
      throw py::value_error("outputs: unknown column '" + name + "' (valid: " + joined(all) + ")");
    }
    const int c = static_cast<int>(it - all.begin());
    if (std::find(sel.begin(), sel.end(), c) == sel.end()) sel.push_back(c);
  }
  if (sel.empty()) throw py::value_error("outputs: expected at least one column name");
  return sel;
}

py::dict evaluate_mf(const mf::MfPropertyFile& file, const mf::MfModel& model,
                     const MfEvalRequest& req) {
  const BroadcastInputs b = broadcast(req.inputs);
  check_inputs(b);
  // Only the chosen output columns get an array; the rest are computed and dropped.
  std::vector<py::array_t<double>> out_arrays(kNumOutputs);
  double* dst[kNumOutputs] = {};
  bool any_output = false;
  for (const int c : req.columns) {
    if (c < static_cast<int>(kNumInputs)) continue;
    const auto k = static_cast<std::size_t>(c) - kNumInputs;
    out_arrays[k] = py::array_t<double>(b.shape);
    dst[k] = out_arrays[k].mutable_data();
    any_output = true;
  }
  NonFinite bad;
  if (any_output) {
    py::gil_scoped_release nogil;
    bad = evaluate_points(file, model, req.options, req.batch, b, dst);
  }
  if (bad.point >= 0) {
    const mf::MfInput p = b.point(static_cast<std::size_t>(bad.point));
    throw py::value_error(
        file.path + ": non-finite result at point " + std::to_string(bad.point) +
        " (flat index after broadcasting): " + mf::kMfOutputColumnNames[bad.channel] + "; " +
        mf::explain_non_finite(model, p, req.options));
  }
  py::module_ np = py::module_::import("numpy");
  const std::vector<std::string> names = mf_columns();
  py::dict d;
  for (const int c : req.columns) {
    const auto k = static_cast<std::size_t>(c);
    d[py::str(names[k])] = k < kNumInputs ? np.attr("array")(b.views[k])  // a copy
                                          : py::object(out_arrays[k - kNumInputs]);
  }
  return d;
}

}  // namespace bt::python
