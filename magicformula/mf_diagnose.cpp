#include "magicformula/mf_diagnose.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include "magicformula/mf_eval_state.h"

namespace bt::mf {
namespace {

using State = stages::EvalState<1>;
using Field = double (State::*)[1];

struct Named {
  const char* name;
  Field field;
};

// The quantities each stage writes, in stage order.
struct StageFields {
  const char* stage;
  std::vector<Named> fields;
};

const std::vector<StageFields>& stage_fields() {
  static const std::vector<StageFields> k = {
      {"inputs and limits",
       {{"Fz", &State::Fz},
        {"kappa", &State::kappa},
        {"alpha", &State::alpha},
        {"gamma", &State::gamma},
        {"phit", &State::phit},
        {"p", &State::press},
        {"dfz", &State::dfz},
        {"dpi", &State::dpi},
        {"tan(alpha)", &State::tan_alpha},
        {"Vc", &State::Vc},
        {"lambda_mux*", &State::lmux_s},
        {"lambda_muy*", &State::lmuy_s},
        {"Cz", &State::Cz_p}}},
      {"spin and rolling radius",
       {{"omega", &State::omega}, {"R_omega", &State::Romega}, {"Re", &State::Re}}},
      {"turn slip", {{"phi", &State::phi}, {"eps_gamma", &State::eps_g}}},
      {"pure Fx0",
       {{"mux", &State::mux},
        {"Dx", &State::Dx},
        {"Kxk", &State::Kxk},
        {"Bx", &State::Bx},
        {"SHx", &State::SHx},
        {"SVx", &State::SVx},
        {"Ex", &State::Ex},
        {"Fx0", &State::Fx0}}},
      {"pure Fy0",
       {{"Kya", &State::Kya},
        {"Kyg0", &State::Kyg0},
        {"SHy", &State::SHy},
        {"SVy", &State::SVy},
        {"muy", &State::muy},
        {"Dy", &State::Dy},
        {"Ey", &State::Ey},
        {"By", &State::By},
        {"Fy0", &State::Fy0}}},
      {"combined slip",
       {{"Gxa", &State::Gxa},
        {"Gyk", &State::Gyk},
        {"SVyk", &State::SVyk},
        {"Fx", &State::Fx},
        {"Fy", &State::Fy}}},
      {"aligning moment",
       {{"Br", &State::Br},
        {"Dr", &State::Dr},
        {"t", &State::t},
        {"Mzr", &State::Mzr},
        {"Mz", &State::Mz}}},
      {"overturning and rolling moments", {{"Mx", &State::Mx}, {"My", &State::My}}},
      {"vertical force and geometry",
       {{"rho", &State::rho},
        {"Rl", &State::Rl},
        {"Cz", &State::Cz},
        {"a", &State::a},
        {"b", &State::b}}},
      {"carcass and relaxation",
       {{"Cx", &State::Cxs},
        {"Cy", &State::Cys},
        {"sigma_x", &State::sigx},
        {"sigma_y", &State::sigy}}},
  };
  return k;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

bool finite_result(const MfModel& m, const MfInput& in, const MfOptions& opt) {
  const MfOutput r = m.evaluate(in, opt);
  for (double v : {r.Fx_N, r.Fy_N, r.Mx_Nm, r.My_Nm, r.Mz_Nm, r.Re_m, r.rho_m, r.Rl_m}) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// The first stage whose quantities hold a non-finite value ("" when none does).
std::string first_non_finite_stage(const MfModel& m, const MfInput& in, const MfOptions& opt) {
  const MfParams& p = m.params();
  const stages::EvalConfig c = stages::make_config(p, opt);
  State s{};
  using Run = void (*)(const MfModel&, const stages::EvalConfig&, const MfInput&, State&);
  const Run runs[] = {
      [](const MfModel& mm, const stages::EvalConfig& cc, const MfInput& x, State& ss) {
        stages::inputs_and_limits<1>(mm.params(), cc, &x, ss);
      },
      [](const MfModel& mm, const stages::EvalConfig& cc, const MfInput&, State& ss) {
        stages::spin_and_rolling_radius<1>(mm, cc, ss);
      },
      [](const MfModel& mm, const stages::EvalConfig& cc, const MfInput&, State& ss) {
        stages::turn_slip<1>(mm.params(), cc, ss);
      },
      [](const MfModel& mm, const stages::EvalConfig& cc, const MfInput&, State& ss) {
        stages::pure_fx0<1>(mm.params(), cc, ss);
      },
      [](const MfModel& mm, const stages::EvalConfig& cc, const MfInput&, State& ss) {
        stages::pure_fy0<1>(mm.params(), cc, ss);
      },
      [](const MfModel& mm, const stages::EvalConfig& cc, const MfInput&, State& ss) {
        stages::combined_slip<1>(mm.params(), cc, ss);
      },
      [](const MfModel& mm, const stages::EvalConfig& cc, const MfInput&, State& ss) {
        stages::aligning_moment<1>(mm.params(), cc, ss);
      },
      [](const MfModel& mm, const stages::EvalConfig& cc, const MfInput&, State& ss) {
        stages::overturning_and_rolling_moments<1>(mm.params(), cc, ss);
      },
      [](const MfModel& mm, const stages::EvalConfig& cc, const MfInput&, State& ss) {
        stages::vertical_geometry<1>(mm, cc, ss);
      },
      [](const MfModel& mm, const stages::EvalConfig& cc, const MfInput&, State& ss) {
        stages::carcass_and_relaxation<1>(mm.params(), cc, ss);
      },
  };
  const auto& table = stage_fields();
  for (std::size_t k = 0; k < table.size(); ++k) {
    runs[k](m, c, in, s);
    for (const Named& f : table[k].fields) {
      const double v = (s.*(f.field))[0];
      if (!std::isfinite(v)) {
        return std::string("stage '") + table[k].stage + "' gave " + f.name + " = " + num(v);
      }
    }
  }
  return "";
}

}  // namespace

std::string explain_non_finite(const MfModel& m, const MfInput& in, const MfOptions& opt) {
  std::string text = first_non_finite_stage(m, in, opt);
  std::vector<std::string> causes;
  // Inputs: each replaced by a neutral value.
  const MfParams& p = m.params();
  struct InputProbe {
    const char* name;
    double MfInput::*field;
    double neutral;
  };
  const InputProbe inputs[] = {
      {"Fz_N", &MfInput::Fz_N, p.FNOMIN},      {"kappa", &MfInput::kappa, 0.0},
      {"alpha_rad", &MfInput::alpha_rad, 0.0}, {"gamma_rad", &MfInput::gamma_rad, 0.0},
      {"phit_1pm", &MfInput::phit_1pm, 0.0},   {"Vx_mps", &MfInput::Vx_mps, p.LONGVL},
      {"p_Pa", &MfInput::p_Pa, 0.0},           {"omega_radps", &MfInput::omega_radps, 0.0}};
  for (const InputProbe& q : inputs) {
    if (in.*(q.field) == q.neutral) continue;
    MfInput x = in;
    x.*(q.field) = q.neutral;
    if (finite_result(m, x, opt)) {
      causes.push_back(std::string("input ") + q.name + " = " + num(in.*(q.field)) +
                       " (finite at " + num(q.neutral) + ")");
    }
  }
  // Coefficients: each set back to its default.
  for (const MfFieldInfo& f : MfParams::fields()) {
    const double v = p.*(f.field);
    if (v == f.default_value || (std::isnan(v) && std::isnan(f.default_value))) continue;
    MfParams q = p;
    q.*(f.field) = f.default_value;
    if (finite_result(MfModel(q), in, opt)) {
      causes.push_back(std::string("[") + f.section + "] " + f.name + " = " + num(v) +
                       " (finite at its default " + num(f.default_value) + ")");
    }
  }
  if (causes.empty()) {
    text += text.empty() ? "" : "; ";
    text += "no single input or coefficient explains it";
  } else {
    text += text.empty() ? "caused by " : "; caused by ";
    for (std::size_t i = 0; i < causes.size(); ++i) text += (i ? ", " : "") + causes[i];
  }
  return text;
}

}  // namespace bt::mf
