// MagicFormula.evaluate's work: NumPy inputs broadcast against each other, the points
// evaluated in chunks through the batch path (MfModel::evaluate_batch, as mf-eval does)
// with the GIL released, and only the chosen mf-eval columns filled and returned.
#pragma once

#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "magicformula/mf_model.h"
#include "magicformula/mf_property_file.h"

namespace bt::python {

namespace py = pybind11;

// The mf-eval columns: the 8 inputs then the 22 outputs (magicformula/mf_input_grid.h).
std::vector<std::string> mf_columns();

// Indices into mf_columns() of `outputs` (None: all, in mf-eval's order; else a list or
// tuple of column names, kept in the order given, repeats dropped). Unknown names
// raise ValueError listing the valid ones.
std::vector<int> selected_mf_columns(const py::object& outputs);

struct MfEvalRequest {
  std::vector<py::object> inputs;  // 8 scalars or arrays, in mf-eval's input order
  mf::MfOptions options;
  std::vector<int> columns;  // selected_mf_columns()
  bool batch = true;         // false: one point at a time (MfModel::evaluate)
};

// A dict column name -> array of the broadcast shape, for the selected columns. Bad
// inputs and non-finite results (forces, moments, radii: mf-eval's check) raise
// ValueError naming the input or channel and the flat index after broadcasting.
py::dict evaluate_mf(const mf::MfPropertyFile& file, const mf::MfModel& model,
                     const MfEvalRequest& request);

}  // namespace bt::python
