#include "magicformula/mf_input_grid.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace bt::mf {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

std::string column_list() {
  std::string s;
  for (int k = 0; k < kMfGridColumns; ++k) {
    if (k > 0) s += ',';
    s += kMfGridColumnNames[k];
  }
  return s;
}

// The header: which cell holds which input (col_of), all eight required.
std::size_t read_header(const std::vector<std::string>& cells, const std::string& path, int line_no,
                        int* col_of) {
  for (int k = 0; k < kMfGridColumns; ++k) col_of[k] = -1;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    int k = 0;
    while (k < kMfGridColumns && cells[c] != kMfGridColumnNames[k]) ++k;
    if (k == kMfGridColumns) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ":" + std::to_string(c + 1) +
                               ": unknown column '" + cells[c] + "' (expected " + column_list() +
                               ")");
    }
    if (col_of[k] >= 0) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ":" + std::to_string(c + 1) +
                               ": duplicate column '" + cells[c] + "'");
    }
    col_of[k] = static_cast<int>(c);
  }
  for (int k = 0; k < kMfGridColumns; ++k) {
    if (col_of[k] < 0) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": missing column '" +
                               kMfGridColumnNames[k] + "'");
    }
  }
  return cells.size();
}

}  // namespace

MfInputGrid parse_input_grid_text(const std::string& text, const std::string& path) {
  std::istringstream f(text);
  std::string line;
  int line_no = 0;
  int col_of[kMfGridColumns];
  bool have_header = false;
  std::size_t ncols = 0;
  MfInputGrid g;
  while (std::getline(f, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    const auto cells = split_csv(t);
    if (!have_header) {
      ncols = read_header(cells, path, line_no, col_of);
      have_header = true;
      continue;
    }
    if (cells.size() != ncols) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": expected " +
                               std::to_string(ncols) + " columns, found " +
                               std::to_string(cells.size()));
    }
    for (int k = 0; k < kMfGridColumns; ++k) {
      const std::string& cell = cells[static_cast<std::size_t>(col_of[k])];
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(v)) {
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ":" +
                                 std::to_string(col_of[k] + 1) + ": column '" +
                                 kMfGridColumnNames[k] + "': expected a finite number, got '" +
                                 cell + "'");
      }
      if (k == 0 && v < 0.0) {
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ":" +
                                 std::to_string(col_of[k] + 1) +
                                 ": column 'Fz_N': must be >= 0, got '" + cell + "'");
      }
      if (k == 6 && v < 0.0) {
        throw std::runtime_error(
            path + ":" + std::to_string(line_no) + ":" + std::to_string(col_of[k] + 1) +
            ": column 'p_Pa': must be >= 0 (0 = file's INFLPRES), got '" + cell + "'");
      }
      g.rows.push_back(v);
    }
  }
  if (!have_header) throw std::runtime_error(path + ": empty input grid (no header line)");
  return g;
}

MfInput input_of_row(const double* v) {
  MfInput in;
  in.Fz_N = v[0];
  in.kappa = v[1];
  in.alpha_rad = v[2];
  in.gamma_rad = v[3];
  in.phit_1pm = v[4];
  in.Vx_mps = v[5];
  in.p_Pa = v[6];
  in.omega_radps = v[7];
  return in;
}

MfInput MfInputGrid::input(std::size_t i) const {
  return input_of_row(&rows[i * kMfGridColumns]);
}

MfInputGrid read_input_grid(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open input grid");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_input_grid_text(ss.str(), path);
}

void output_values(const MfOutput& r, double* v) {
  const double vals[kMfOutputColumns] = {r.Fx_N,     r.Fy_N,
                                         r.Mx_Nm,    r.My_Nm,
                                         r.Mz_Nm,    r.Re_m,
                                         r.rho_m,    r.Rl_m,
                                         r.a_m,      r.b_m,
                                         r.t_m,      r.Mzr_Nm,
                                         r.mux,      r.muy,
                                         r.Kxk_N,    r.Kya_Nprad,
                                         r.Cx_Npm,   r.Cy_Npm,
                                         r.Cz_Npm,   r.sigmax_m,
                                         r.sigmay_m, r.omega_used_radps};
  for (int k = 0; k < kMfOutputColumns; ++k) v[k] = vals[k];
}

}  // namespace bt::mf
