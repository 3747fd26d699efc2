// The input grid of `beamtire mf-eval`: CSV with a header naming the eight input
// columns (any order, all required), one operating point per row; `#` lines and blank
// lines are skipped. Every error names file, line and (where there is one) column:
// "grid.csv:3:3: column 'alpha_rad': expected a finite number, got 'x'".
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "magicformula/mf_model.h"

namespace bt::mf {

// Input columns, in the order of the established MF evaluators.
constexpr int kMfGridColumns = 8;
inline constexpr const char* kMfGridColumnNames[kMfGridColumns] = {
    "Fz_N", "kappa", "alpha_rad", "gamma_rad", "phit_1pm", "Vx_mps", "p_Pa", "omega_radps"};

// Output columns of mf-eval (and of the Python module's MagicFormula.evaluate), in order.
constexpr int kMfOutputColumns = 22;
inline constexpr const char* kMfOutputColumnNames[kMfOutputColumns] = {
    "Fx_N",     "Fy_N",
    "Mx_Nm",    "My_Nm",
    "Mz_Nm",    "Re_m",
    "rho_m",    "Rl_m",
    "a_m",      "b_m",
    "t_m",      "Mzr_Nm",
    "mux",      "muy",
    "Kxk_N",    "Kya_Nprad",
    "Cx_Npm",   "Cy_Npm",
    "Cz_Npm",   "sigmax_m",
    "sigmay_m", "omega_radps_used"};
// One result's values in kMfOutputColumnNames order.
void output_values(const MfOutput& r, double* v);

struct MfInputGrid {
  std::vector<double> rows;  // kMfGridColumns values per row, in kMfGridColumnNames order
  std::size_t size() const { return rows.size() / kMfGridColumns; }
  MfInput input(std::size_t i) const;
};

// The operating point of one row (kMfGridColumns values in column order).
MfInput input_of_row(const double* v);

// Throws std::runtime_error for unreadable files and malformed grids.
MfInputGrid parse_input_grid_text(const std::string& text, const std::string& file_name);
MfInputGrid read_input_grid(const std::string& path);

}  // namespace bt::mf
